"""`python -m app`: the command line."""

from app.cli import main

if __name__ == "__main__":  # not when multiprocessing's forkserver imports the main module
    raise SystemExit(main())
