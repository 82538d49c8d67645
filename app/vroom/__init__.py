"""VROOM's JSON format: its documented input read into a fleet ProblemSpec (input.py), and routes written
back as VROOM's output (output.py), so services that call VROOM can call us instead."""
