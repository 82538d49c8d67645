"""The local search's construction moved into its package (app/solve/local_search/construct.py); this name
stays for app/eval's import."""

from app.solve.local_search.construct import first_answer

__all__ = ["first_answer"]
