"""The report header's licences: ours as we declare it, the peers' from their installed metadata."""

from __future__ import annotations

from pathlib import Path

from app.bench.environment import OURS, licence, own_licence


def test_our_licence_is_the_declared_one() -> None:
    """The README mentions LKH's non-commercial terms; that is not our licence."""
    assert licence(OURS) == "MIT"
    assert "non-commercial" not in licence(OURS)


def test_own_licence_from_pyproject(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\nlicense = "Apache-2.0"\n')
    (tmp_path / "README.md").write_text("LKH: academic, non-commercial use only.\n")
    assert own_licence(tmp_path) == "Apache-2.0"


def test_own_licence_from_a_licence_file(tmp_path: Path) -> None:
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\n')
    (tmp_path / "LICENSE").write_text("MIT License\n\nCopyright ...\n")
    assert own_licence(tmp_path) == "MIT License"


def test_a_missing_package_is_said_so() -> None:
    assert licence("no-such-package-routewright-test") == "not installed"


def test_the_report_lists_our_licence_as_we_declare_it() -> None:
    """The benchmark document's package table, from a real capture of this checkout."""
    from app.bench.environment import REPO_ROOT, capture
    from app.bench.report import render

    document = render(capture(["solvers"], REPO_ROOT), [], [], [1.0], [1], [], [], [])
    rows = [line for line in document.splitlines() if line.startswith(f"| {OURS} |")]
    assert len(rows) == 1 and rows[0].endswith("| MIT |"), rows
    assert "licence (ours from pyproject.toml" in document
