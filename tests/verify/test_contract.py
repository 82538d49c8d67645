"""The vocabulary stays whole: every constraint kind has a check, a sentence and a place in the schema.

Adding a kind to CONSTRAINT_KINDS without an example here fails the first test, on purpose: the example
is what the other tests run.
"""

from __future__ import annotations

import json
from typing import get_args

import pytest

from app.problem.constraints import CONSTRAINT_KINDS, FLEET_ONLY_KINDS, Constraint
from app.problem.spec import ProblemSpec
from app.problem.view import Violation
from app.verify import verify
from tests.verify import reference
from tests.verify.problems import line, two_days


def _kind(cls: type) -> str:
    return cls.model_fields["kind"].default  # type: ignore[attr-defined]


EXAMPLES: dict[str, dict[str, object]] = {
    "max_route_length": {"limit": 10},
    "max_stops_per_route": {"limit": 3},
    "capacity": {"capacity": 10},
    "time_windows": {"speed": 1, "end_by": 100},
    "precedence": {"before": "A", "after": "C"},
    "assignment": {"stop": "C", "route": 2},
    "visit_exactly": {"k": 3},
    "one_per_group": {"groups": [["A"], ["B"]]},
    "pickup_delivery": {"pickup": "A", "delivery": "B"},
}
FLEET_ONLY = {_kind(cls) for cls in FLEET_ONLY_KINDS}  # kinds a spec may carry only with routes.vehicles


def _spec_with(kind: str, constraints: list[dict[str, object]]) -> ProblemSpec:
    """`two_days`, or for a fleet-only kind the same line driven by two vehicles from D."""
    if kind in FLEET_ONLY:
        ends = {"start": "D", "end": "D"}
        return line(routes={"vehicles": [ends, ends]}, constraints=constraints)
    return two_days(constraints=constraints)


KINDS = [_kind(cls) for cls in CONSTRAINT_KINDS]


def test_every_kind_has_an_example() -> None:
    """Each kind in the vocabulary, and only those, has an example instance in this file."""
    assert sorted(EXAMPLES) == sorted(KINDS)


def test_vocabulary_matches_the_union() -> None:
    """CONSTRAINT_KINDS and the Constraint union list the same classes, so none is unreachable."""
    union = get_args(get_args(Constraint)[0])
    assert set(union) == set(CONSTRAINT_KINDS)
    assert len(set(KINDS)) == len(KINDS)


@pytest.mark.parametrize("cls", CONSTRAINT_KINDS, ids=KINDS)
def test_kind_has_check_and_sentence(cls: type) -> None:
    """check() returns Violations (none for a compliant answer) and sentence() is one sentence in words."""
    constraint = cls.model_validate(EXAMPLES[_kind(cls)])
    sentence = constraint.sentence()
    assert isinstance(sentence, str) and sentence.strip() and sentence.endswith(".")
    assert "{" not in sentence.replace("{A}", "").replace("{B}", "")  # no unformatted placeholders
    spec = _spec_with(_kind(cls), [constraint.model_dump()])
    verdict = verify(spec, [["A", "B"], ["C"]])
    assert verdict.feasible, verdict.messages()
    assert reference.reference_check(spec, [["A", "B"], ["C"]])[0]
    assert all(isinstance(v, Violation) for v in verify(spec, [["C"], ["B", "A"]]).violations)


@pytest.mark.parametrize("kind", KINDS)
def test_kind_is_in_the_spec_schema(kind: str) -> None:
    """The ProblemSpec JSON schema (what the API and the LLM prompt show) names every kind."""
    schema = ProblemSpec.model_json_schema()
    constraint_defs = [d for d in schema["$defs"].values() if "kind" in d.get("properties", {})]
    names = {d["properties"]["kind"].get("const", d["properties"]["kind"].get("default")) for d in constraint_defs}
    assert kind in names
    mapping = schema["properties"]["constraints"]["items"]["discriminator"]["mapping"]
    assert kind in mapping


def test_spec_round_trips_through_json() -> None:
    """A spec holding every kind survives JSON, as it must between the interpreter and the worker."""
    for fleet in (False, True):
        constraints = [{"kind": kind, **params} for kind, params in EXAMPLES.items() if (kind in FLEET_ONLY) == fleet]
        spec = _spec_with(next(iter(FLEET_ONLY)) if fleet else "capacity", constraints)
        again = ProblemSpec.model_validate_json(json.dumps(spec.model_dump(mode="json")))
        assert again == spec
