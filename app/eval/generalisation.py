"""Score the built-in interpreter on generated requests (app/eval/generated.py): right, asked, or wrong.

"Right" is a spec that states exactly the truth: the places with their coordinates, the depot, where routes
end, how many there are, and the one constraint with its value (and the demands). "Asked" is a question or a
refusal. "Wrong" is a spec that states anything else: an answer to a problem the text did not state, the
failure that matters most. The tuned and the fresh choices (app/eval/generated.py) are reported apart.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Literal

from app.eval.generated import FRESH, FRESH_2, FRESH_3, FRESH_4, FRESH_5, TUNED, Generated, Truth, generate
from app.problem.constraints import Assignment, Capacity, MaxRouteLength, MaxStopsPerRoute, Precedence
from app.problem.spec import ProblemSpec

Verdict = Literal["right", "asked", "wrong"]


def _key(label: str) -> str:
    text = " ".join(label.split()).casefold()
    return text[4:] if text.startswith("the ") else text


@dataclass(frozen=True)
class Scored:
    case: Generated
    verdict: Verdict
    why: str


def mismatch(spec: ProblemSpec, truth: Truth) -> str | None:
    """Why `spec` is not the truth, or None when it states exactly that."""
    depots = spec.depot_labels()
    if len(depots) != 1:
        return f"depots {depots}"
    depot = spec.location(depots[0])
    if _key(depot.label) != _key(truth.depot[0]) or (depot.x, depot.y) != truth.depot[1:]:
        return f"depot {depot.label} ({depot.x}, {depot.y})"
    stops = {_key(loc.label): (loc.x, loc.y) for loc in spec.locations if loc.label not in depots}
    wanted = {_key(name): (x, y) for name, x, y in truth.places}
    if stops != wanted:
        return f"stops {sorted(stops.items())} != {sorted(wanted.items())}"
    ends = spec.routes.ends(0)
    if (ends.end is not None) != truth.returns or (ends.end is not None and ends.end != depots[0]):
        return f"route end {ends.end!r}"
    if truth.routes is None:
        if spec.routes.count is not None and spec.routes.count > 1:
            return f"{spec.routes.count} routes, the text left the count free"
    elif spec.routes.count != truth.routes:
        return f"{spec.routes.count} routes, not {truth.routes}"
    if spec.objective.value != truth.objective:
        return f"objective {spec.objective.value}, not {truth.objective}"
    kinds = {MaxRouteLength: "max_route_length", Capacity: "capacity", MaxStopsPerRoute: "max_stops_per_route"}
    found = [(kinds.get(type(c), c.kind), c) for c in spec.constraints]
    if truth.constraint is None:
        return f"constraints {[k for k, _ in found]}, none stated" if found else None
    kind, value = truth.constraint
    if [k for k, _ in found] != [kind]:
        return f"constraints {[k for k, _ in found]}, not [{kind}]"
    constraint = found[0][1]
    if isinstance(constraint, Precedence):
        order = (_key(constraint.before), _key(constraint.after))
        return None if order == (_key(value[0]), _key(value[1])) else f"precedence {order}, not {value}"
    if isinstance(constraint, Assignment):
        placed = (_key(constraint.stop), constraint.route)
        return None if placed == (_key(value[0]), value[1]) else f"assignment {placed}, not {value}"
    read = getattr(constraint, "limit", None) if kind != "capacity" else getattr(constraint, "capacity", None)
    if read is None or float(read) != value:
        return f"{kind} {read}, not {value}"
    if truth.demands is not None:
        by_label = {_key(loc.label): loc.demand for loc in spec.locations}
        demands = tuple(by_label.get(_key(name)) for name, _, _ in truth.places)
        if demands != truth.demands:
            return f"demands {demands}, not {truth.demands}"
    return None


def score(case: Generated) -> Scored:
    from app.interpret.builtin import interpret

    reading = interpret([case.text])
    if reading.error is not None or reading.question is not None or reading.spec is None:
        return Scored(case, "asked", (reading.error or reading.question or "no spec")[:200])
    why = mismatch(reading.spec, case.truth)
    return Scored(case, "wrong" if why else "right", why or "")


def run(count: int, seed: int = 0) -> dict[str, list[Scored]]:
    """`count` requests from the tuned choices and `count` from the fresh ones, scored."""
    return {
        "tuned": [score(c) for c in generate(count, seed, TUNED)],
        "first fresh set (tuned on since)": [score(c) for c in generate(count, seed + 1, FRESH)],
        "second fresh set (tuned on since)": [score(c) for c in generate(count, seed + 2, FRESH_2)],
        "third fresh set (tuned on since)": [score(c) for c in generate(count, seed + 3, FRESH_3)],
        "fourth fresh set (tuned on since)": [score(c) for c in generate(count, seed + 4, FRESH_4)],
        "fifth fresh set (tuned on since)": [score(c) for c in generate(count, seed + 5, FRESH_5)],
    }


def table(results: dict[str, list[Scored]]) -> str:
    """The markdown table docs/evaluation.md shows."""
    lines = ["| choices | requests | right | asked | wrong answers |", "|---|---|---|---|---|"]
    for share, scored in results.items():
        counts = Counter(s.verdict for s in scored)
        total = len(scored)
        lines.append(
            f"| {share} | {total} | {counts['right']} ({100 * counts['right'] / max(total, 1):.1f} %) | "
            f"{counts['asked']} | {counts['wrong']} |"
        )
    return "\n".join(lines)


def main() -> None:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    results = run(args.count, args.seed)
    print(table(results))
    if args.verbose:
        for share, scored in results.items():
            for s in scored:
                if s.verdict != "right":
                    print(f"\n[{share}] {s.verdict}: {s.why}\n{s.case.choices}\n{s.case.text}")


if __name__ == "__main__":
    main()
