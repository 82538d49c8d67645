"""docs/evaluation.md: pass rates per category on the NL cases (scored by their own check.py) and per
family on LLM_Routing (scored against its oracle), from one run of the harness at a given time limit, and
the paper's ablation (app/eval/ablation.py) in a delimited section of its own.

    python -m app.eval.report --cases ../shared/nl-cases/dev.jsonl --llm-routing ../shared/peer-data/LLM_Routing \
        --out docs/evaluation.md [--time-limit 2] [--ablation]

Without --ablation an ablation section already in the file is kept as it is, so regenerating the pass rates
does not drop it; `python -m app eval CASES --ablation` rewrites that section alone. --ablation also runs
the study of issue 17 (app/eval/study/) on its set file and writes its section and figures; without it, a
study section already in the file is kept too (`python -m app eval --study` rewrites it alone).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from app.eval import ablation
from app.eval.ablation import (
    Ablation,
    Arm,
    CaseRecord,
    Measures,
    by_category,
    by_template,
    first_answer_costs,
    grouped,
    measure,
)
from app.eval.harness import run_cases
from app.eval.llm_routing import FAMILIES, convert, score
from app.eval.study import section as study_section
from app.eval.study.reference import SET_FILE
from app.eval.study.run import Study, run_study
from app.eval.study.run import write_records as write_study_records
from app.solve.exact import MAX_MULTI, MAX_SINGLE

ABLATION_START = "<!-- ablation:start (written by `python -m app eval CASES --ablation`; edits here are lost) -->"
ABLATION_END = "<!-- ablation:end -->"
# The paper's Table 1 (GPT-4-Turbo): problem type, cost without and with iteration, reduction, success rate.
PAPER_TABLE = [
    ("1 (TSP; our tsp)", "287.87", "272.66", "5.28%", "62%"),
    ("2 (multi-day, one depot; multi_day_one_depot)", "589.45", "537.52", "8.81%", "78%"),
    ("3 (multi-day, a depot per day; multi_day_depot_per_day)", "328.13", "299.31", "8.78%", "50%"),
    ("4 (other constraints, self-formulated)", "460.21", "428.23", "6.95%", "66%"),
]


def nl_section(cases: Path, time_limit_s: float, work: Path) -> list[str]:
    """Run the harness on the NL cases and score them with the check.py next to them."""
    answers = work / "nl_answers.jsonl"
    started = time.monotonic()
    count = run_cases(cases, answers, time_limit_s)
    elapsed = time.monotonic() - started
    checker = cases.parent / "check.py"
    title = f"## Natural-language cases ({cases.name}, {count} cases, {elapsed:.0f} s at --time-limit {time_limit_s:g})"
    lines = [title, ""]
    if not checker.exists():
        return [*lines, f"No check.py next to {cases}; answers are in {answers}.", ""]
    result = subprocess.run(
        [sys.executable, str(checker), str(cases), str(answers)], capture_output=True, text=True, check=False
    )
    lines += ["| category | passed | rate |", "|---|---|---|"]
    failures = []
    total = ""
    for row in result.stdout.splitlines():
        if match := re.match(r"^(\S+)\s+(\d+)/(\d+)\s+([\d.]+)%$", row.strip()):
            lines.append(f"| {match.group(1)} | {match.group(2)}/{match.group(3)} | {match.group(4)}% |")
        elif " FAIL " in row:
            failures.append(f"- `{row.split()[0]}`: {row.split('FAIL', 1)[1].strip()}")
        elif row.endswith("failed"):
            total = row
    lines += ["", f"**{total}**", ""]
    if failures:
        lines += ["Failures:", "", *failures, ""]
    return lines


HELDOUT = Path(__file__).parent / "heldout"


def heldout_first_runs() -> list[tuple[str, str, int, int, int, int]]:
    """Each set's first run, before any reader was changed for it: (set, what it holds, cases, right, asked,
    wrong), from app/eval/heldout/first_runs.json (a new set adds its row there, written once)."""
    rows = json.loads((HELDOUT / "first_runs.json").read_text())
    return [(r["set"], r["holds"], r["cases"], r["right"], r["asked"], r["wrong"]) for r in rows]


def score_answers(cases: Path, answers: Path, checker: Path) -> tuple[int, int, int, int, list[str]]:
    """(cases, right, asked, wrong, failure lines) by check.py's rule; wrong = solved but failing."""
    result = subprocess.run(
        [sys.executable, str(checker), str(cases), str(answers), "-v"], capture_output=True, text=True, check=False
    )
    rows = [row for row in result.stdout.splitlines() if re.match(r"^\S+\s+(?:PASS|FAIL)\s", row)]
    failures = [row for row in rows if " FAIL " in row]
    asked = sum(1 for row in failures if re.search(r"outcome '(?:clarify|error)', expected solved", row))
    wrong = len(failures) - asked
    return len(rows), len(rows) - len(failures), asked, wrong, failures


def heldout_section(checker: Path, time_limit_s: float, work: Path) -> list[str]:
    """The sets in app/eval/heldout: requests written by people who never saw the readers, scored by check.py."""
    lines = [
        "## Requests written by other people (app/eval/heldout)",
        "",
        "Each set was written by a helper who was shown only the case format and the scorer, never the readers,",
        "with the exact optimum from a solver of its own and checked by check.py (app/eval/heldout/README.md).",
        "*Asked*: a question or an error where the truth is an answer; *wrong*: an answer (outcome solved) that",
        "check.py fails, the failure that matters most.",
        "",
        "| set | holds | cases | right | asked | wrong answers |",
        "|---|---|---|---|---|---|",
    ]
    failures: list[str] = []
    for name, holds, *_ in heldout_first_runs():
        cases = HELDOUT / f"{name}.jsonl"
        if not cases.exists():
            continue
        answers = work / f"{name}_answers.jsonl"
        run_cases(cases, answers, time_limit_s)
        total, right, asked, wrong, failed = score_answers(cases, answers, checker)
        lines.append(f"| {name} | {holds} | {total} | {right} ({100 * right / total:.1f} %) | {asked} | {wrong} |")
        failures += [f"- `{row.split()[0]}`: {row.split('FAIL', 1)[1].strip()}" for row in failed]
    lines += [
        "",
        "Their first runs, before any reader was changed for them (the honest measure; they count as tuned since):",
        "",
        "| first run of | cases | right | asked | wrong answers |",
        "|---|---|---|---|---|",
    ]
    for name, _, total, right, asked, wrong in heldout_first_runs():
        lines.append(f"| {name} | {total} | {right} ({100 * right / total:.1f} %) | {asked} | {wrong} |")
    lines.append("")
    if failures:
        lines += ["Not right now:", "", *failures, ""]
    return lines


def llm_section(root: Path, time_limit_s: float, work: Path) -> list[str]:
    """Run the harness on the 85 LLM_Routing tasks and score them against the oracle."""
    tasks, answers = work / "llm_tasks.jsonl", work / "llm_answers.jsonl"
    convert(root, tasks)
    started = time.monotonic()
    run_cases(tasks, answers, time_limit_s)
    elapsed = time.monotonic() - started
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        passed, total, per = score(root, answers)
    lines = [
        f"## LLM_Routing ({total} tasks, {elapsed:.0f} s at --time-limit {time_limit_s:g})",
        "",
        "| family | passed | rate |",
        "|---|---|---|",
    ]
    for family in FAMILIES:
        if family in per:
            p, t = per[family]
            lines.append(f"| {family} | {p}/{t} | {100.0 * p / t:.1f}% |")
    lines += ["", f"**{passed} passed, {total - passed} failed ({100.0 * passed / total:.1f}%)**", ""]
    failures = [
        f"- `{row.split()[0]}`: {row.split('FAIL', 1)[1].strip()}"
        for row in printed.getvalue().splitlines()
        if " FAIL " in row
    ]
    if failures:
        lines += ["Failures:", "", *failures, ""]
    return lines


# first runs of each fresh choice set, before any reader was fixed on it (commit messages give the detail)
FIRST_RUNS = [
    ("first fresh set", 200, 145, 13, 42),
    ("second fresh set", 200, 39, 62, 99),
    ("third fresh set", 200, 112, 68, 20),
    ("fourth fresh set (with order rules, days and balance)", 200, 117, 40, 43),
    ("fifth fresh set (written after every fix)", 200, 39, 145, 16),
]


def generated_section(count: int) -> list[str]:
    """Generated requests with ground truth: right, asked and wrong per choice set (app/eval/generalisation.py)."""
    from app.eval import generalisation

    results = generalisation.run(count)
    lines = [
        f"## Generated requests ({count} per choice set)",
        "",
        "Requests composed from independent choices with known ground truth (app/eval/generated.py: layouts of",
        "places, label styles, depot, end, count and limit phrasings, greetings and irrelevant numbers), read by",
        "the built-in interpreter. *Right*: the spec states exactly the truth. *Asked*: a question or a refusal.",
        "*Wrong*: an answer to another problem, the failure that matters most.",
        "",
        generalisation.table(results),
        "",
        "Each fresh set was written in one go after the sets before it had been fixed on, and run once before",
        "any reader was changed for it; that first run is its honest measure of generalisation:",
        "",
        "| first run of | requests | right | asked | wrong answers |",
        "|---|---|---|---|---|",
    ]
    for name, total, right, asked, wrong in FIRST_RUNS:
        lines.append(f"| {name} | {total} | {right} ({100 * right / total:.1f} %) | {asked} | {wrong} |")
    lines += [
        "",
        "Since then the classes those runs showed were fixed at their cause, so every fresh set now counts as",
        "tuned; a new set is needed to measure generalisation again.",
        "",
    ]
    return lines


# --- the ablation section -------------------------------------------------------------------------------


def _share(part: int, whole: int) -> str:
    return f"{part}/{whole} ({100.0 * part / whole:.1f}%)" if whole else "-"


def _cost(value: float | None) -> str:
    return f"{value:.2f}" if value is not None else "-"


def _row(name: str, m: Measures) -> str:
    reduction = f"{100.0 * m.reduction:.2f}%" if m.reduction is not None else "-"
    return (
        f"| {name} | {m.runs} | {_share(m.valid_first, m.runs)} | {_share(m.valid_verified, m.runs)} | "
        f"{_cost(m.cost_without)} | {_cost(m.cost_with)} | {reduction} | {_share(m.improved, m.costed)} |"
    )


def ablation_table(records: list[CaseRecord], key: str, groups: dict[str, Measures]) -> list[str]:
    """One row per group and one for all runs: Table 1's columns and the two validity rates."""
    return [
        f"| {key} | runs | valid without verification | valid with verification | cost without iteration | "
        "cost with iteration | average cost reduction | refinement success rate |",
        "|---|---|---|---|---|---|---|---|",
        *(_row(name, m) for name, m in groups.items()),
        _row("**all**", measure(records)),
    ]


def _arm_cell(arm: Arm | None) -> str:
    if arm is None:
        return "-"
    if arm.feasible:
        return f"{arm.cost:.2f} ({arm.generator})"
    return f"infeasible: {arm.violations[0] if arm.violations else 'no answer'}"


def _case_rows(records: list[CaseRecord]) -> list[str]:
    rows = ["| case | read as | without verification | without iteration | with iteration |", "|---|---|---|---|---|"]
    for r in records:
        if r.status == "run":
            arms = " | ".join(_arm_cell(a) for a in (r.first, r.verified, r.refined))
            read = f"{by_template(r)}" + (f" (near {r.template})" if r.pathway == "formulated" and r.template else "")
            rows.append(f"| {r.id} | {read}, {r.interpreter} | {arms} |")
    return rows


def _how(study: Ablation) -> list[str]:
    """What each arm was, in this configuration: the honest reading of the numbers."""
    if study.rounds is None:
        return [
            "No model is configured, so this measures the built-in interpreter and the classical portfolio, not "
            "an LLM. *Without verification* is the construction heuristic of the local search "
            "(`app/solve/local_search/construct.py`: nearest neighbour for a plain tour of more than 8 stops, else "
            "seeded cheapest insertion) taken as it is and only judged by the verifier: there is no model to send the "
            "violations back to, so the gap to *with verification* is how often a one-shot constructive answer "
            "breaks a rule that the portfolio's verified search then satisfies. *With verification* is the "
            "portfolio's answer (`app/solve/portfolio.py`), where every candidate is verified and only a "
            "verified-feasible one is accepted. *Without iteration* is the same portfolio stopped at its first "
            "verified-feasible candidate; *with iteration* is the portfolio run to its end; each arm is a separate "
            "run. Two results follow from the design rather than from a measurement: validity with verification is "
            "100% whenever the portfolio finds any feasible answer in the time (it never calls an unverified one "
            "feasible), and the first feasible candidate of a small instance is the exact DP's proven optimum (it "
            f"runs first: up to {MAX_SINGLE} stops on one route, {MAX_MULTI} split among routes), so on such cases "
            "iteration has nothing left to improve and the reduction is 0.",
        ]
    repairs, improves = study.rounds
    return [
        f"The interpreter is the configured model ({study.interpreter}), with the built-in reading as "
        "cross-check and fallback (the *read as* column says which one answered). The generator is the LLM route "
        "generator alone (`app/llm/route_generator.py`), not followed by the classical solvers the product runs "
        "after it, so the figures are the model's own. *Without verification*: its first answer only (one "
        "round: no violations sent back, no self-comparison), judged by the verifier. *With verification*: "
        f"the verifier's violations go back in words for up to {repairs} rounds. *Without iteration*: that run "
        f"stopped at its first verified-feasible answer. *With iteration*: after up to {improves} further "
        "self-comparison rounds (and any repair rounds left), the best verified answer. Each arm is a separate "
        "run with its own model client and LLM budget.",
    ]


def _supplement(records: list[CaseRecord]) -> list[str]:
    """Two facts that explain the table: which generator gave the first feasible answer, and what the whole
    verified search adds to a one-shot first answer that was already feasible."""
    sources = Counter(r.verified.generator for r in records if r.status == "run" and r.verified and r.verified.feasible)
    lines = []
    if sources:
        named = ", ".join(f"{name} {count}" for name, count in sources.most_common())
        lines += [f"The first verified-feasible answer (*without iteration*) came from: {named}.", ""]
    count, first, final = first_answer_costs(records)
    if count and first is not None and final is not None:
        lower = f" ({100.0 * (first - final) / first:.2f}% lower)" if first else ""
        lines += [
            f"Not in the paper's table: on the {count} runs whose first answer (*without verification*) was already "
            f"feasible, it cost {first:.2f} on average and the final answer {final:.2f}{lower}.",
            "",
        ]
    return lines


def ablation_section(study: Ablation) -> list[str]:
    """The ablation section, between its markers."""
    records = study.records
    total = measure(records)
    skipped = [r for r in records if r.status != "run"]
    calls = sum(a.model_calls for r in records for a in (r.first, r.verified, r.refined) if a is not None)
    lines = [
        ABLATION_START,
        "## Ablation: verification and iteration (the paper's Table 1)",
        "",
        f"Produced by `python -m app eval {study.cases} --ablation --time-limit {study.time_limit_s:g}` (or "
        f"`make eval`; {len(records)} cases, {total.runs} runs, {study.elapsed_s:.1f} s; the time limit is per arm). "
        f"Interpreter: {study.interpreter}. Generator: {study.generator}; without verification: "
        f"{study.first_generator}." + (f" {calls} model calls in the arms." if study.rounds is not None else ""),
        "",
        f"**Valid solutions: {_share(total.valid_first, total.runs)} without verification, "
        f"{_share(total.valid_verified, total.runs)} with verification** (the paper, 800 GPT-4-Turbo runs: "
        "85.63% and 95.38%).",
        "",
        f"**Iteration: average cost {_cost(total.cost_without)} without, {_cost(total.cost_with)} with "
        + (f"({100.0 * total.reduction:.2f}% lower)" if total.reduction is not None else "")
        + f"; iteration improved {_share(total.improved, total.costed)} runs** (the paper: 64%).",
        "",
        *_how(study),
        "",
        *_supplement(records),
        "### Per category (the cases' own labels)",
        "",
        *ablation_table(records, "category", grouped(records, by_category)),
        "",
        "### Per template (as read; the paper's problem types)",
        "",
        *ablation_table(records, "template", grouped(records, by_template)),
        "",
        "The paper's Table 1, for comparison (its costs are on its own cases, not these):",
        "",
        "| problem type | without iteration | with iteration | average cost reduction | refinement success rate |",
        "|---|---|---|---|---|",
        *(f"| {' | '.join(row)} |" for row in PAPER_TABLE),
        "",
        "How each measure is defined (over the *runs*: cases read into a ProblemSpec that is not proven "
        "infeasible before any search and that the generator takes):",
        "",
        "- *valid without verification*: runs whose `first` answer the verifier finds feasible;",
        "- *valid with verification*: runs whose final answer (`with iteration`) the verifier finds feasible;",
        "- *cost without / with iteration*: the mean verified cost of the first feasible answer and of the "
        "final best, over the runs that have a feasible answer in both arms;",
        "- *average cost reduction*: (without - with) / without of those two means, which is how the paper's "
        "column follows from its averages (287.87 to 272.66 is its 5.28%);",
        "- *refinement success rate*: the share of those runs whose final cost is lower than the first feasible one's.",
        "",
    ]
    if skipped:
        lines += ["Cases that are not runs:", ""]
        lines += [f"- `{r.id}`: {r.status}" + (f" ({_brief(r.message)})" if r.message else "") for r in skipped]
        lines.append("")
    lines += ["Every run, arm by arm (cost and the generator of the answer):", "", *_case_rows(records), ""]
    return [*lines, ABLATION_END]


def _brief(text: str, most: int = 160) -> str:
    text = " ".join(text.split())
    return text if len(text) <= most else text[: most - 3] + "..."


def splice(text: str, section: list[str]) -> str:
    """`text` with its ablation section replaced by `section`, or `section` appended when it has none."""
    block = "\n".join(section)
    start, end = text.find(ABLATION_START), text.find(ABLATION_END)
    if start >= 0 and end > start:
        return text[:start] + block + text[end + len(ABLATION_END) :]
    head = text.rstrip() if text.strip() else "# Evaluation"
    return f"{head}\n\n{block}\n"


def existing_section(path: Path) -> list[str]:
    """The ablation section already in `path` (markers included), or none."""
    text = path.read_text(encoding="utf-8") if path.exists() else ""
    start, end = text.find(ABLATION_START), text.find(ABLATION_END)
    return text[start : end + len(ABLATION_END)].splitlines() if start >= 0 and end > start else []


def write_ablation(cases: Path, doc: Path, time_limit_s: float, records_out: Path | None = None) -> Ablation:
    """Run the ablation on `cases` and rewrite its section of `doc` (creating the file if need be)."""
    study = ablation.run_ablation(cases, time_limit_s)
    doc.parent.mkdir(parents=True, exist_ok=True)
    current = doc.read_text(encoding="utf-8") if doc.exists() else ""
    doc.write_text(splice(current, ablation_section(study)), encoding="utf-8")
    if records_out is not None:
        ablation.write_records(study.records, records_out)
    total = measure(study.records)
    print(
        f"ablation of {study.cases}: {total.runs} runs; valid {_share(total.valid_first, total.runs)} without "
        f"verification, {_share(total.valid_verified, total.runs)} with; cost {_cost(total.cost_without)} -> "
        f"{_cost(total.cost_with)}, improved {_share(total.improved, total.costed)}; wrote {doc}",
        file=sys.stderr,
    )
    return study


def write_study(set_file: Path, doc: Path, time_limit_s: float, records_out: Path | None = None) -> Study:
    """Run the study (app/eval/study/) on `set_file` and rewrite its section of `doc` and its figures."""
    study = run_study(set_file, time_limit_s)
    doc.parent.mkdir(parents=True, exist_ok=True)
    current = doc.read_text(encoding="utf-8") if doc.exists() else ""
    doc.write_text(study_section.splice(current, study_section.section(study, doc.parent)), encoding="utf-8")
    if records_out is not None:
        write_study_records(study, records_out)
    print(
        f"study of {set_file.name}: {len(study.records)} requests in {study.elapsed_s:.0f} s; wrote {doc}",
        file=sys.stderr,
    )
    return study


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python -m app.eval.report", description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=Path, default=None)
    parser.add_argument("--llm-routing", type=Path, default=None, dest="llm_routing")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--time-limit", type=float, default=2.0, dest="time_limit")
    parser.add_argument("--ablation", action="store_true", help="also run the ablation on --cases")
    parser.add_argument("--generated", type=int, default=0, help="score this many generated requests per choice set")
    parser.add_argument("--heldout", action="store_true", help="score app/eval/heldout's sets with --cases' check.py")
    parser.add_argument(
        "--study-file", type=Path, default=SET_FILE, dest="study_file", help="with --ablation: the study's set file"
    )
    args = parser.parse_args(argv)
    lines = [
        "# Evaluation",
        "",
        "Produced by `python -m app.eval.report`; the built-in (offline) interpreter and the "
        "solver portfolio, in process (the ablation section says what it measured).",
        "",
    ]
    kept = existing_section(args.out)
    kept_study = study_section.existing(args.out)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        if args.cases is not None and args.cases.exists():
            lines += nl_section(args.cases, args.time_limit, work)
        if args.llm_routing is not None and args.llm_routing.exists():
            lines += llm_section(args.llm_routing, args.time_limit, work)
        checker = args.cases.parent / "check.py" if args.cases is not None else None
        if args.heldout and checker is not None and checker.exists():
            lines += heldout_section(checker, args.time_limit, work)
    if args.generated > 0:
        lines += generated_section(args.generated)
    if args.ablation and args.cases is not None and args.cases.exists():
        kept = ablation_section(ablation.run_ablation(args.cases, args.time_limit))
    if args.ablation and args.study_file.exists():  # the study goes with the ablation, so `make eval` runs it
        kept_study = study_section.section(run_study(args.study_file, args.time_limit), args.out.parent)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    text = "\n".join(lines).rstrip() + "\n"
    text = splice(text, kept) if kept else text
    args.out.write_text(study_section.splice(text, kept_study) if kept_study else text, encoding="utf-8")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
