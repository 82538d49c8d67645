"""A message's sign-off and signature ("Grazie,\\nGiulia Romano - Fiera Logistica srl - Via Tortona 31,
20144 Milano") hold a name, a company and an address that are no places to visit; and a one-way rental's
"drop it off in Naples at the end" is where the route ends. Both from set_l's first run."""

from __future__ import annotations

import pytest

from tests.interpret.reading import labels_of, spec_of

_CITIES = "Bologna; Florence; Perugia; Ancona; Rome"


@pytest.mark.parametrize(
    "signature",
    [
        "Grazie,\nGiulia Romano - Fiera Logistica srl - Via Tortona 31, 20144 Milano - +39 02 5555 0190",
        "Thanks,\nDana Whitfield\nRegional Sales | 1600 Glenarm Pl, Suite 300 | (303) 555-0147",
        "Merci !\nClaire Dubois\nRépublique Transports",
        "Kind regards,\nRob Atherton, Area Manager\nThorp Arch Estate",
        "--\nsent from my phone",
    ],
)
def test_a_signature_names_no_stops(signature: str) -> None:
    text = f"Round trip from Milan, Italy, visiting each of these Italian cities once:\n\n{_CITIES}\n\n{signature}\n"
    spec = spec_of(text)
    assert labels_of(spec) == {"Milan", "Bologna", "Florence", "Perugia", "Ancona", "Rome"}


@pytest.mark.parametrize(
    "said",
    [
        "pick up the van in Milan, drop it off in Naples at the end (no return to Milan)",
        "collect the car in Milan and leave the car at Naples at the end, no return to Milan",
        "start in Milan; we drop the rental off in Naples",
    ],
)
def test_a_drop_off_is_the_end(said: str) -> None:
    spec = spec_of(f"One-way trip in Italy: {said}. On the way, stop once in each of: {_CITIES}.")
    assert spec.routes.start == "Milan" and spec.routes.end == "Naples"
