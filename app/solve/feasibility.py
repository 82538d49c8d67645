"""The prover moved beside the verifier (app/verify/prover.py); this name stays for app/eval's import."""

from app.verify.prover import infeasibility_reasons

__all__ = ["infeasibility_reasons"]
