"""Generated requests with known ground truth (app/eval/generated.py): the reading generalises across layouts
and phrasings, and a request it misreads is a question, never an answer."""

from __future__ import annotations

from collections import Counter

import pytest

from app.eval.generalisation import score
from app.eval.generated import FRESH, FRESH_2, FRESH_3, FRESH_4, FRESH_5, LAYOUTS, TUNED, Choices, _num, generate
from app.interpret.builtin import interpret

SHARES = {
    "tuned": (TUNED, 0.97),
    "first fresh": (FRESH, 0.97),
    "second fresh": (FRESH_2, 0.65),
    "third fresh": (FRESH_3, 0.97),
    "fourth fresh": (FRESH_4, 0.97),
    "fifth fresh": (FRESH_5, 0.5),  # one of its layouts is not read at all ('Stop X: coordinates a and b')
}


@pytest.mark.parametrize("name", list(SHARES))
def test_no_generated_request_is_answered_wrongly(name: str) -> None:
    """The bar for the second set is below what it measured after its classes were fixed (70.5 % of 200);
    the first run of each fresh set is recorded in docs/evaluation.md."""
    share, bar = SHARES[name]
    scored = [score(case) for case in generate(150, seed=11, share=share)]
    counts = Counter(s.verdict for s in scored)
    wrong = [f"{s.why}\n{s.case.text}" for s in scored if s.verdict == "wrong"]
    assert wrong == [], wrong[:3]
    assert counts["right"] >= bar * len(scored), counts


def _normalised(spec: object) -> object:
    assert spec is not None
    dump = spec.model_dump(mode="json")  # type: ignore[attr-defined]
    dump["locations"] = sorted(dump["locations"], key=lambda loc: loc["label"])
    dump.pop("name", None)
    return dump


def test_the_same_request_in_every_layout_reads_the_same() -> None:
    places = [("Bakery", 3.0, 4.0), ("Old Mill", 10.0, 2.0), ("Shop 7", 6.0, 9.0), ("Mrs Patel", 1.0, 8.0)]
    demands = [2.0, 1.0, 3.0, 2.0]
    head = "We set off from the Depot, located at (0, 0)."
    tail = "Return to the Depot afterwards.\nUse as many vans as you need.\nEach van carries at most 5 boxes."
    specs = {}
    layouts = [*LAYOUTS, *FRESH.layouts]
    for layout in layouts:
        reading = interpret([f"{head}\n{layout(places, demands, 'boxes')}\n{tail}"])
        assert reading.spec is not None, (layout.__name__, reading.question)
        specs[layout.__name__] = _normalised(reading.spec)
    first = next(iter(specs.values()))
    differing = [name for name, spec in specs.items() if spec != first]
    assert differing == [], differing
    assert {loc["label"]: loc["demand"] for loc in first["locations"]}["Old Mill"] == 1.0  # type: ignore[index]


def test_choice_sets_are_disjoint_in_their_layouts() -> None:
    """A fresh set measures generalisation only if it is not the tuned one again."""
    tuned = {layout.__name__ for layout in TUNED.layouts}
    for share in (FRESH, FRESH_2, FRESH_3, FRESH_4, FRESH_5):
        assert isinstance(share, Choices)
        assert tuned.isdisjoint(layout.__name__ for layout in share.layouts)
    assert _num(3.0) == "3" and _num(2.5) == "2.5"
