"""`python -m app eval` with a model configured answers through the whole pipeline, so its pass rates are
the configured interpreter's: here a competent scripted model on a few dev cases."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

from app.eval.harness import run_cases
from tests.llm.cases import load_cases, score
from tests.llm.dev_models import competent_for
from tests.llm.scripted import ScriptedServer, purpose_of

PICKED = ("dev-tsp-01", "dev-md1-01", "dev-bad-02")


def test_eval_uses_the_configured_model(model_at: Callable[..., None], tmp_path: Path) -> None:
    cases = [c for c in load_cases() if c["id"] in PICKED]
    assert len(cases) == len(PICKED)
    source = tmp_path / "cases.jsonl"
    source.write_text("".join(json.dumps(c) + "\n" for c in cases))
    answers = tmp_path / "answers.jsonl"
    with ScriptedServer(competent_for(cases)) as server:
        model_at(server.url)
        assert run_cases(source, answers, time_limit_s=1.0) == len(cases)
        purposes = [purpose_of(r.body) for r in server.requests]
    lines = {line["id"]: line for line in map(json.loads, answers.read_text().splitlines())}
    assert {line["interpreter"] for line in lines.values()} == {"llm"}
    assert purposes.count("match") == len(cases)  # the template choice, once per case
    for case in cases:
        ok, why = score(case, lines[case["id"]])
        assert ok, (case["id"], why, lines[case["id"]])
    assert lines["dev-bad-02"]["outcome"] == "clarify"
