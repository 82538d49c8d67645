"""The exact engine: subset dynamic programming over route tables, optimal with a proof on small problems.

dp.py holds the generator and the split of stops among routes; routes.py the table of best single routes
(Held-Karp, and labels where time windows make a route's cost depend on its schedule).
"""

from app.solve.exact.dp import MAX_MULTI, MAX_SINGLE, ExactGenerator, plan, solve_exact

__all__ = ["MAX_MULTI", "MAX_SINGLE", "ExactGenerator", "plan", "solve_exact"]
