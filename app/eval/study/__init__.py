"""The study of issue 17: the paper's four problem types at 15 to 100 stops, where refinement can matter.

`problems.py` makes the requests from seeds, `reference.py` their best known answers (kept in `set.jsonl`),
`run.py` measures each generator on them, `figures.py` draws the figures and `section.py` writes the
study's part of docs/evaluation.md.
"""
