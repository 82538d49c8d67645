"""The verifier and what it proves before any search.

`verify` alone decides feasibility and cost (app/verify/verifier.py); `rules_of` and `fleet_of` fold a spec's
constraints into the numbers solvers and the prover read (app/verify/rules.py); the prover names a clash no
answer can escape before anyone searches (app/verify/prover.py), for the interpreter and the portfolio alike.
"""

from app.verify.prover import find_conflict, infeasibility_reasons
from app.verify.verifier import (
    Compiled,
    Indexed,
    Verdict,
    compile_spec,
    index_spec,
    objective_value,
    travel_times,
    verify,
)

__all__ = [
    "Compiled",
    "Indexed",
    "Verdict",
    "compile_spec",
    "find_conflict",
    "index_spec",
    "infeasibility_reasons",
    "objective_value",
    "travel_times",
    "verify",
]
