"""Every built-in template is usable as the paper's library entry: it loads, its example is a valid spec
with a feasible answer, its request carries the example's data, and it is matched back to itself."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.library.loader import BUILTIN_DIR, Template, get_template, load_template_file, load_templates
from app.library.match import match_template, template_signature
from app.problem.spec import ProblemSpec
from app.verify import verify

REQUIRED = {
    "tsp",
    "multi_day_one_depot",
    "multi_day_depot_per_day",
    "capacitated",
    "time_windows",
    "max_route_length",
    "open_path",
    "balanced_days",
    "prize_collecting",
    "precedence",
}

# a feasible answer to each example (the optimum, found by enumeration), so the examples stay solvable
ANSWERS: dict[str, tuple[list[list[str]], float]] = {
    "balanced_days": ([["S1", "S2", "S3", "S4"], ["S5", "S6", "S7"]], 33.121309653),
    "capacitated": ([["C1", "C7"], ["C2", "C3", "C4"], ["C5", "C6"]], 353.154261819),
    "max_route_length": ([["V1", "V7", "V6"], ["V2", "V3", "V4"], ["V5"]], 93.676098551),
    "multi_day_depot_per_day": (
        [["Prato", "Pistoia", "Empoli", "Volterra", "San Gimignano"], ["Montepulciano"]],
        235.965202832,
    ),
    "multi_day_one_depot": (
        [["Market", "Museum", "Cathedral", "Tower", "Harbour"], ["Park"], ["Castle"]],
        79.112095562,
    ),
    "open_end": ([["Bakery", "Library", "School", "Pool", "Clinic"]], 24.365571195),
    "open_path": ([["P1", "P2", "P4", "P3", "P5"]], 41.775665756),
    "precedence": ([["P1", "D1", "P2", "X", "D2"]], 36.013950427),
    "prize_collecting": ([["K", "B", "A", "E"]], 38.839250231),
    "time_windows": ([["A", "B", "C"], ["E"], ["G", "F"]], 104.188014487),
    "tsp": ([["A", "F", "E", "C", "G", "B"]], 32.368337139),
}

FILES = sorted(BUILTIN_DIR.glob("*.json"))
BUILTIN = [load_template_file(path) for path in FILES]  # not load_templates(): collection ignores the env
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


@pytest.fixture(autouse=True)
def _builtin_only(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROUTEWRIGHT_TEMPLATE_DIR", raising=False)


def test_library_has_the_required_templates() -> None:
    """The problem types the design names are all there, sorted by id."""
    ids = [t.id for t in load_templates()]
    assert REQUIRED <= set(ids)
    assert ids == sorted(ids)


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_file_loads(path: Path) -> None:
    """Each file is one valid template whose id is its file name, and its example is a valid spec."""
    template = load_template_file(path)
    assert isinstance(template, Template) and template.id == path.stem
    assert ProblemSpec.model_validate(template.example_spec.model_dump(mode="json")) == template.example_spec
    assert template.title.strip() and len(template.description) > 60 and "Route" in template.output_format


@pytest.mark.parametrize("template", BUILTIN, ids=lambda t: t.id)
def test_example_is_matched_to_its_template(template: Template) -> None:
    """The paper's matched pathway: a template's own example is matched back to that very template."""
    assert match_template(template.example_spec) == template


def test_no_two_templates_share_a_signature() -> None:
    """Otherwise a spec could match two templates and the library would be ambiguous."""
    signatures = {t.id: template_signature(t.example_spec) for t in load_templates()}
    assert len(set(signatures.values())) == len(signatures), signatures


@pytest.mark.parametrize("template", BUILTIN, ids=lambda t: t.id)
def test_example_has_a_feasible_answer(template: Template) -> None:
    """The example is solvable: a known answer is feasible and costs what enumeration found."""
    assert template.id in ANSWERS, f"add a feasible answer for {template.id!r} to ANSWERS"
    routes, cost = ANSWERS[template.id]
    verdict = verify(template.example_spec, routes)
    assert verdict.feasible, verdict.messages()
    assert verdict.cost == pytest.approx(cost, abs=1e-6)


@pytest.mark.parametrize("template", BUILTIN, ids=lambda t: t.id)
def test_request_carries_the_example_data(template: Template) -> None:
    """Every label and coordinate of the example is written in the request, so the request alone is
    enough to rebuild the spec (as an interpreter must)."""
    spec = template.example_spec
    request = template.example_request
    numbers = {float(n) for n in NUMBER.findall(request)}
    for loc in spec.locations:
        assert loc.label.lower() in request.lower(), f"{loc.label!r} is not in the request"
        for value in (loc.x, loc.y, loc.lat, loc.lon, loc.prize, *(loc.window or ())):
            assert value is None or value in numbers, f"{loc.label}: {value} is not in the request"
        assert loc.demand == 0 or loc.demand in numbers
    for constraint in spec.constraints:
        for name in ("limit", "capacity", "end_by"):
            value = getattr(constraint, name, None)
            assert value is None or value in numbers, f"{constraint.kind}.{name} = {value} is not in the request"


def test_get_template() -> None:
    """get_template finds by id; an unknown id is a KeyError naming the ids there are."""
    assert get_template("tsp").title.startswith("Round trip")
    with pytest.raises(KeyError, match="capacitated"):
        get_template("teleportation")
