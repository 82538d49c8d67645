"""The TSP engine: our own tour improver for one plain route, closed or a path.

engine.py holds the generator and the Python search; tour_native.py the bridge to its inner loop in C,
app/solve/_tourc.c (built by setup.py as app.solve._tourc; it stays beside the package because the
Makefile names that path).
"""

from app.solve.tsp.engine import TSPGenerator, why_not

__all__ = ["TSPGenerator", "why_not"]
