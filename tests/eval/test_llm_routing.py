"""The LLM_Routing converter and scorer: task data read from the text, each family's rules, the oracle.
Synthetic tasks keep the tests independent of ../shared; the real benchmark is checked when present."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from app.eval.llm_routing import check, convert, load_oracle, parse_task, score

ROOT = Path(__file__).resolve().parents[3] / "shared" / "peer-data" / "LLM_Routing"
CITIES = "Depot city 0: (0, 0)\nCity 1: (3, 0)\nCity 2: (3, 4)\nCity 3: (0, 4)\n"


def test_parse_reads_the_data_each_family_needs() -> None:
    text = (
        CITIES + "Demand list:\nCity 0: 0\nCity 1: 5\nCity 2: 6\nCity 3: 7\n\n- Number of robots: 2.\n"
        "- The capacity of each robot: 12\nGroup 0: [1, 2]\nGroup 1: [3]\n"
        "visit exactly 3 cities, including the depot city"
    )
    task = parse_task("t", "CVRP", text)
    assert task.depots == [0] and task.cities == [1, 2, 3] and task.robots == 2
    assert task.capacity == 12 and task.demand[3] == 7 and task.groups == [[1, 2], [3]] and task.k == 3


def test_tsp_rules_and_cost() -> None:
    task = parse_task("t", "TSP", CITIES)
    assert check(task, [[0, 1, 2, 3, 0]]) == (True, 14.0, "ok")
    assert not check(task, [[0, 1, 2, 0]])[0]
    assert not check(task, [[1, 2, 3, 1]])[0]


def test_bottleneck_and_minmax_objectives() -> None:
    assert check(parse_task("t", "BTSP", CITIES), [[0, 1, 2, 3, 0]])[1] == 4.0
    minmax = parse_task("t", "mTSP_MinMax", CITIES + "Number of robots: 2")
    assert check(minmax, [[0, 1, 0], [0, 2, 3, 0]])[1] == 12.0
    assert not check(minmax, [[0, 1, 2, 3, 0], [0, 0]])[0]  # every robot visits a city


def test_multi_depot_free_end() -> None:
    task = parse_task(
        "t",
        "mTSPMD_non_fix",
        "Depot city 0: (0, 0)\nDepot city 1: (9, 9)\nCity 2: (1, 0)\nCity 3: (9, 8)\nNumber of robots: 2",
    )
    assert check(task, [[0, 2], [1, 3]]) == (True, 2.0, "ok")
    assert not check(task, [[0, 2, 1], [1, 3]])[0]  # a depot inside a route


def test_group_and_k_rules() -> None:
    gtsp = parse_task("t", "GTSP", CITIES + "Group 0: [1, 2]\nGroup 1: [3]")
    assert check(gtsp, [[0, 1, 3, 0]])[0] and not check(gtsp, [[0, 1, 2, 3, 0]])[0]
    ktsp = parse_task("t", "KTSP", CITIES + "visit exactly 3 cities, including the depot city")
    assert check(ktsp, [[0, 1, 2, 0]])[0] and not check(ktsp, [[0, 1, 0]])[0]


def test_real_benchmark_convert_and_oracle(tmp_path: Path) -> None:
    if not ROOT.exists():
        pytest.skip("../shared/peer-data/LLM_Routing is not here (the shared folder is optional)")
    out = tmp_path / "tasks.jsonl"
    assert convert(ROOT, out) == 85
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert all(set(r) == {"id", "text"} for r in rows)
    refs = load_oracle(ROOT)
    assert len(refs) == 83 and all(
        r["id"] in refs for r in rows if "mTSPMD/P-n16" not in r["id"] and "mTSPMD/P-n23" not in r["id"]
    )
    answers = tmp_path / "answers.jsonl"
    answers.write_text(json.dumps({"id": rows[0]["id"], "outcome": "error"}) + "\n")
    passed, total, _ = score(ROOT, answers)
    assert (passed, total) == (0, 85)
