"""The local search: our own iterated local search, which takes every kind of constraint (by penalties).

search.py holds the generator and the run; model.py the problem as the search sees it (penalty weights),
state.py a solution and its incremental costs, construct.py the first answer, insertion.py and moves.py
the moves.
"""

from app.solve.local_search.search import LocalSearchGenerator

__all__ = ["LocalSearchGenerator"]
