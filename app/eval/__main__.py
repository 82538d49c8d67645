"""`python -m app.eval CASES.jsonl --out ANSWERS.jsonl`: the same as `python -m app eval`."""

import sys

from app.eval.harness import main

raise SystemExit(main(sys.argv[1:]))
