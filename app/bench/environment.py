"""Where and with what the numbers were measured: machine, load, versions, licences, the command.

A benchmark table without its machine and versions cannot be compared with anything, so the report
header is built from here.
"""

from __future__ import annotations

import datetime as dt
import os
import platform
import shlex
import subprocess
import tomllib
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

OURS = "routewright"
PACKAGES = (OURS, "pyvrp", "ortools", "pyvroom", "elkai", "numpy", "highspy")
REPO_ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Environment:
    date: str
    nproc: int
    cpu: str
    load: str
    python: str
    platform: str
    git: str
    versions: dict[str, str]
    licences: dict[str, str]
    command: str


def capture(argv: list[str], repo: Path) -> Environment:
    """Read the machine and package facts now (load average at the start of the run)."""
    return Environment(
        date=dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        nproc=os.cpu_count() or 0,
        cpu=_cpu_model(),
        load=" / ".join(f"{v:.2f}" for v in os.getloadavg()),
        python=platform.python_version(),
        platform=platform.platform(),
        git=_git(repo),
        versions={p: _version(p) for p in PACKAGES},
        licences={p: licence(p) for p in PACKAGES},
        command="python -m app bench " + shlex.join(argv),
    )


def licence(package: str) -> str:
    """The licence a distribution declares (License-Expression, License, or its classifier), and a warning
    when its description says non-commercial use only. Our own is what we declare (see `own_licence`)."""
    if package == OURS:
        return own_licence()
    try:
        md = metadata.metadata(package)
    except metadata.PackageNotFoundError:
        return "not installed"
    declared = "unstated"
    for key in ("License-Expression", "License"):
        value = (md.get_all(key) or [None])[0]
        if value and len(value) < 80:
            declared = value.strip()
            break
    else:
        for classifier in md.get_all("Classifier") or []:
            if classifier.startswith("License ::"):
                declared = classifier.split("::")[-1].strip()
                break
    description = md.get_payload() or ""  # type: ignore[attr-defined]
    if "non-commercial" in description.lower():
        declared += " (its description: non-commercial use only)"
    return declared


def own_licence(repo: Path = REPO_ROOT) -> str:
    """Routewright's licence: pyproject.toml's license field, else a LICENSE file's first line, else the
    installed metadata's field. Never our description: the README names other packages' licences (LKH's
    non-commercial terms), which are not ours."""
    try:
        declared = tomllib.loads((repo / "pyproject.toml").read_text(encoding="utf-8"))["project"]["license"]
    except (OSError, tomllib.TOMLDecodeError, KeyError, TypeError):
        declared = None
    if isinstance(declared, dict):  # the older table form: {text = "..."} or {file = "..."}
        declared = declared.get("text")
    if isinstance(declared, str) and declared.strip():
        return declared.strip()
    for name in ("LICENSE", "LICENSE.txt", "LICENSE.md", "COPYING"):
        try:
            first = (repo / name).read_text(encoding="utf-8").strip().splitlines()
        except OSError:
            continue
        if first:
            return first[0].strip()
    try:
        md = metadata.metadata(OURS)
    except metadata.PackageNotFoundError:
        return "unstated"
    for key in ("License-Expression", "License"):
        value = (md.get_all(key) or [None])[0]
        if value and len(value) < 80:
            return str(value).strip()
    return "unstated"


def _version(package: str) -> str:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _git(repo: Path) -> str:
    """HEAD and whether the tree has uncommitted changes (the numbers are for what was on disk)."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=repo, capture_output=True, text=True, check=True, timeout=10
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain"], cwd=repo, capture_output=True, text=True, check=True, timeout=10
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + (" (uncommitted changes)" if dirty else "")
