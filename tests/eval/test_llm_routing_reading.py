"""LLM_Routing's 85 tasks are read into the problem they state (the solved check is `make eval`'s): every
city with its number as label and its coordinates, the depots, and no extra place (groups list members)."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.eval.llm_routing import load_tasks
from app.interpret.builtin import interpret

ROOT = Path(__file__).resolve().parents[3] / "shared" / "peer-data" / "LLM_Routing"
TASKS = load_tasks(ROOT) if ROOT.is_dir() else []


@pytest.mark.skipif(not TASKS, reason="../shared/peer-data/LLM_Routing is not here")
def test_every_task_reads_its_cities_exactly() -> None:
    misread = []
    for task in TASKS:
        reading = interpret([task.text])
        if reading.spec is None:
            misread.append(f"{task.id}: {reading.question or reading.error}")
            continue
        found = {loc.label: (loc.x, loc.y) for loc in reading.spec.locations}
        wanted = {str(i): xy for i, xy in task.coords.items()}
        if found != wanted:
            misread.append(f"{task.id}: {sorted(set(found) ^ set(wanted))[:6]}")
        elif sorted(reading.spec.depot_labels()) != sorted(str(d) for d in task.depots or [0]):
            misread.append(f"{task.id}: depots {reading.spec.depot_labels()}")
    assert len(TASKS) == 85
    assert misread == [], misread[:5]
