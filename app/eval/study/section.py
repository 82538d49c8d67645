"""The study's section of docs/evaluation.md (between its own markers) and its two figures beside the doc.

The paper's Table 1 with one row per generator, problem type and size, then validity against size and gap
against size (SVG files next to the document, app/eval/study/figures.py, with their numbers in tables).
"""

from __future__ import annotations

from pathlib import Path

from app.eval.study.figures import Series, line_chart
from app.eval.study.problems import TYPE_NAMES
from app.eval.study.run import GENERATOR_NAMES, GENERATORS, Measures, Study, by_size, cells, measure

START = "<!-- study:start (written by `python -m app eval --study`; edits here are lost) -->"
END = "<!-- study:end -->"
VALIDITY_SVG, GAP_SVG = "study-validity.svg", "study-gap.svg"
COLOURS = {
    "construction": "#d62728",
    "portfolio_no_dp": "#1f77b4",
    "portfolio": "#2ca02c",
    "llm": "#9467bd",
    "llm_population": "#ff7f0e",
    "llm_hybrid": "#8c564b",
}


def _share(part: int, whole: int) -> str:
    return f"{part}/{whole} ({100.0 * part / whole:.0f}%)" if whole else "-"


def _cost(value: float | None) -> str:
    return f"{value:.2f}" if value is not None else "-"


def _pct(value: float | None) -> str:
    if value is None:
        return "-"
    text = f"{100.0 * value:.2f}%"
    return "0.00%" if text == "-0.00%" else text  # a rounding's sign, not a gap below the best known


def _row(generator: str, kind: str, stops: int, m: Measures, status: str, one_shot: bool) -> str:
    head = f"| {GENERATOR_NAMES[generator]} | {TYPE_NAMES[kind]} | {stops} |"
    if m.runs == 0:
        return f"{head} {status} | | | | | | | |"
    reduction = "- (one shot)" if one_shot else _pct(m.reduction)
    success = "- (one shot)" if one_shot else _share(m.improved, m.costed)
    return (
        f"{head} {m.runs} | {_share(m.valid_first, m.runs)} | {_share(m.valid_verified, m.runs)} | "
        f"{_cost(m.cost_first_feasible)} | {_cost(m.cost_final)} | {reduction} | {success} | {_pct(m.gap)} |"
    )


def table(study: Study) -> list[str]:
    """The paper's Table 1, one row per generator x problem type x size."""
    lines = [
        "| generator | problem type | stops | runs | valid without verification | valid with verification | "
        "cost of first feasible (without iteration) | cost of final (with iteration) | average cost reduction | "
        "refinement success rate | gap to best known |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for (generator, kind, stops), pairs in cells(study).items():
        status = next((a.status for a, _ in pairs if a.status != "run"), "not measured")
        if status == "not measured":
            status = "not measured (no model configured)"
        lines.append(_row(generator, kind, stops, measure(pairs), status, generator == "construction"))
    return lines


def _measured(study: Study) -> list[str]:
    return [g for g in GENERATORS if any(r.attempts[g].status == "run" for r in study.records)]


def figures(study: Study, folder: Path) -> list[str]:
    """Write the two SVG figures into `folder`; the markdown that shows them, with their numbers."""
    sizes = sorted({r.stops for r in study.records})
    measured = _measured(study)
    per = {g: by_size(study, g) for g in measured}
    validity: list[Series] = []
    gap: list[Series] = []
    for g in measured:
        name, colour = GENERATOR_NAMES[g], COLOURS[g]
        m = [per[g].get(s) for s in sizes]
        if g == "construction":  # one shot: its first answer is its final one
            validity.append(
                Series(f"{name} (one shot)", colour, [_rate(x.valid_first, x.runs) if x else None for x in m])
            )
        else:
            validity.append(
                Series(f"{name}, verified", colour, [_rate(x.valid_verified, x.runs) if x else None for x in m])
            )
            validity.append(
                Series(f"{name}, first answer", colour, [_rate(x.valid_first, x.runs) if x else None for x in m], True)
            )
        gap.append(Series(f"{name}, final", colour, [100.0 * x.gap if x and x.gap is not None else None for x in m]))
        if g != "construction":
            firsts = [100.0 * x.gap_first if x and x.gap_first is not None else None for x in m]
            gap.append(Series(f"{name}, first feasible", colour, firsts, True))
    folder.mkdir(parents=True, exist_ok=True)
    (folder / VALIDITY_SVG).write_text(
        line_chart("Valid answers against size (every problem type)", "stops", "valid (%)", sizes, validity, 100.0),
        encoding="utf-8",
    )
    (folder / GAP_SVG).write_text(
        line_chart("Gap to the best known (every problem type)", "stops", "gap (%)", sizes, gap), encoding="utf-8"
    )
    lines = [
        f"![valid answers against size]({VALIDITY_SVG}) ![gap to the best known against size]({GAP_SVG})",
        "",
        "Their numbers, over the four problem types together (solid lines: *valid with verification* and the "
        "final answer's gap; dashed: *valid without verification*, the first answer only judged, and the first "
        "feasible answer's gap):",
        "",
        "| generator | "
        + " | ".join(f"{s} stops: valid first / verified; gap first feasible / final" for s in sizes)
        + " |",
        "|---|" + "---|" * len(sizes),
    ]
    for g in measured:
        row = [
            f"{_share(m.valid_first, m.runs)} / {_share(m.valid_verified, m.runs)}; {_pct(m.gap_first)} / {_pct(m.gap)}"
            for m in (per[g][s] for s in sizes)
        ]
        lines.append(f"| {GENERATOR_NAMES[g]} | " + " | ".join(row) + " |")
    return lines


def _rate(part: int, whole: int) -> float | None:
    return 100.0 * part / whole if whole else None


def _headline(study: Study) -> list[str]:
    """The facts the issue asks the table to show, computed, not written by hand."""
    lines = []
    for g in _measured(study):
        pairs = [(r.attempts[g], r.best_cost) for r in study.records if r.stops >= 30]
        small = [(r.attempts[g], r.best_cost) for r in study.records if r.stops < 30]
        big, little = measure(pairs), measure(small)
        text = (
            f"- **{GENERATOR_NAMES[g]}**: valid without verification {_share(little.valid_first, little.runs)} "
            f"under 30 stops and {_share(big.valid_first, big.runs)} at 30 and more; with verification "
            f"{_share(little.valid_verified, little.runs)} and {_share(big.valid_verified, big.runs)}; "
        )
        if g == "construction":
            text += f"gap to the best known {_pct(little.gap)} and {_pct(big.gap)} (one shot, no iteration)."
        else:
            text += (
                f"at 30 stops and more, iteration lowered the average cost by {_pct(big.reduction)} "
                f"({_cost(big.cost_first_feasible)} to {_cost(big.cost_final)}), improved "
                f"{_share(big.improved, big.costed)} runs, and ended {_pct(big.gap)} above the best known "
                f"(under 30: {_pct(little.reduction)}, {_share(little.improved, little.costed)}, {_pct(little.gap)})."
            )
        lines.append(text)
    if study.model is None:
        lines.append(
            "- **LLM route generator**, **LLM population refinement** and the **hybrid** (the portfolio, then the "
            "population from its incumbent): not measured (no model is configured here)."
        )
    else:
        hybrid = [r.attempts["llm_hybrid"].model_improved for r in study.records]
        asked = [h for h in hybrid if h is not None]
        lines.append(
            f"- **hybrid**: a model's candidate beat the solvers' best in {sum(asked)} of the {len(asked)} runs "
            "where the model was asked after the solvers (elsewhere the solvers' proof ended the run first)."
        )
    return lines


def _references(study: Study) -> list[str]:
    refs = study.references
    proven = [r for r in refs if r.proven]
    lines = [
        f"Best known answers ({study.set_file}, made by `python -m app eval --study-set`): {len(proven)} of "
        f"{len(refs)} proven optimal (by the portfolio's DP or MILP, the MILP on the depot copied once per day, or "
        "the depot-each-day MILP of app/eval/study/depots_milp.py), the rest the best of long portfolio runs, "
        "stated per request below with a lower bound where a MILP or app/solve/bounds.py has one. Each line keeps "
        "the routes, verified again when the study reads it.",
        "",
        "| request | best known | how | lower bound | gap of the study's best run to it |",
        "|---|---|---|---|---|",
    ]
    for ref, record in zip(refs, study.records, strict=True):
        finals = [a.final.cost for a in record.attempts.values() if a.final is not None and a.final.cost is not None]
        best_run = min(finals, default=None)
        gap = _pct((best_run - ref.best_cost) / ref.best_cost) if best_run is not None else "-"
        lower = "=" if ref.proven else (_cost(ref.lower_bound) if ref.lower_bound is not None else "-")
        lines.append(f"| {ref.id} | {ref.best_cost:.2f} | {ref.how} | {lower} | {gap} |")
    return lines


def _dp_part(study: Study) -> str:
    """Where the two portfolio rows can differ at all: the requests whose shipped choice includes the DP."""
    own = [
        r.id for r in study.records if r.attempts["portfolio"].status == "run" and not r.attempts["portfolio"].shared
    ]
    if not own:
        return "Here the exact DP took part in none of the requests, so the two portfolio rows are one run."
    return (
        f"Here the exact DP took part in {len(own)} of {len(study.records)} requests ({', '.join(own)}); "
        "every other row of the two portfolios is one shared run."
    )


def _how(study: Study) -> list[str]:
    p = study.population
    llm = (
        f"the LLM route generator alone ({study.model}, {study.rounds[0]} repair and {study.rounds[1]} "
        f"self-comparison rounds); the LLM population refinement alone (`app/llm/population.py`: "
        f"{p.population} members, {p.rounds} rounds, the best {p.shown} shown, temperature {p.temperature:g}); "
        "and the hybrid, the portfolio as shipped followed by that population bred from the solvers' "
        "incumbent, each with a client and budget of its own per run"
        if study.model is not None and study.rounds is not None and p is not None
        else "the LLM route generator, the LLM population refinement (`app/llm/population.py`) and the hybrid "
        "(the portfolio, then the population bred from its incumbent): **not measured**, as no model is "
        "configured (a scripted model in the tests only proves the plumbing; its numbers are never shown as "
        "a model's)"
    )
    return [
        "The generators, each run once per request with the time limit, its stream of verified candidates "
        "watched: the **construction heuristic** of the local search alone (`app/solve/local_search/"
        "construct.py`, one shot: its answer is its first, first feasible and final one); the **portfolio "
        "without the exact DP** (the registry's default choice less `exact`); the **portfolio as shipped** (its "
        "default choice; where the exact DP takes no part, as from 18 stops on one route and 14 on several, it "
        "is the very same choice, so its run is shared with the row above and not repeated); and " + llm + ". "
        "*Valid without verification*: the run's first candidate, only judged by the verifier (nothing the "
        "verifier says has reached the generator yet). *Valid with verification*: the final answer. *First "
        "feasible* is the paper's *without iteration*, *final* its *with iteration*. The *gap to best known* is "
        "the mean of (final - best known) / best known. " + _dp_part(study),
    ]


def section(study: Study, folder: Path) -> list[str]:
    """The study's section, markers included; writes its figures into `folder`."""
    total = len(study.records)
    kinds = len({r.kind for r in study.records})
    sizes = sorted({r.stops for r in study.records})
    seeds = len({r.seed for r in study.records})
    return [
        START,
        "## The study: verification and iteration where they can matter (issue 17)",
        "",
        f"Produced by `python -m app eval --study --time-limit {study.time_limit_s:g}` (and by `make eval`); "
        f"{total} requests ({kinds} problem types x {len(sizes)} sizes ({', '.join(map(str, sizes))} stops) x "
        f"{seeds} seeds, app/eval/study/problems.py), {study.elapsed_s:.0f} s, {study.time_limit_s:g} s per run. "
        "The ablation above runs on cases the exact DP proves at once, so its iteration shows 0.00%; these "
        "requests are beyond the DP (except the 15-stop tours), where a search's first feasible answer is not "
        "yet its best.",
        "",
        *_headline(study),
        "",
        *_how(study),
        "",
        *figures(study, folder),
        "",
        "### Table 1 per generator, problem type and size",
        "",
        *table(study),
        "",
        *_references(study),
        "",
        END,
    ]


def splice(text: str, block: list[str]) -> str:
    """`text` with its study section replaced by `block`, or `block` appended when it has none."""
    joined = "\n".join(block)
    start, end = text.find(START), text.find(END)
    if start >= 0 and end > start:
        return text[:start] + joined + text[end + len(END) :]
    head = text.rstrip() if text.strip() else "# Evaluation"
    return f"{head}\n\n{joined}\n"


def existing(path: Path) -> list[str]:
    """The study section already in `path` (markers included), or none."""
    text = path.read_text(encoding="utf-8") if path.exists() else ""
    start, end = text.find(START), text.find(END)
    return text[start : end + len(END)].splitlines() if start >= 0 and end > start else []
