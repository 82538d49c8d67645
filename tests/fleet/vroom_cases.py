"""Generated VROOM inputs and pyvroom as the reference: the benchmark's own (app/bench/fleet.py)."""

from app.bench.fleet import generated, pyvroom_solution

__all__ = ["generated", "pyvroom_solution"]
