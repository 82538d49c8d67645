"""What every instance reader shares: the error type, strict number parsing and the spec builder.

Readers raise InstanceError, never IndexError/KeyError/ValidationError, so the API can answer 422 with the
offending line instead of a 500.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from app.problem.magnitudes import MAX_COORDINATE
from app.problem.spec import ProblemSpec

MAX_LOCATIONS = 100_000  # ProblemSpec.locations max_length
MAX_ROUTES = 10_000  # RoutesSpec count / max_count upper bound

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_INTEGER = re.compile(r"[+-]?\d+")

M = TypeVar("M", bound=BaseModel)


class InstanceError(ValueError):
    """Text that cannot be read as an instance; `line` is the 1-based line at fault, when one is."""

    def __init__(self, message: str, line: int | None = None) -> None:
        self.line = line
        self.reason = message
        super().__init__(f"line {line}: {message}" if line is not None else message)


def split_lines(text: str) -> list[str]:
    """Lines as an editor numbers them: split at \\n, \\r\\n or \\r only (str.splitlines also splits at
    form feeds and other separators, which would shift every line number after them)."""
    lines = re.split(r"\r\n|\r|\n", text)
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def shown(text: str, limit: int = 60) -> str:
    """A line as quoted in an error: stripped, and cut short so one bad megabyte line stays readable."""
    text = text.strip()
    return text if len(text) <= limit else text[: limit - 3] + "..."


def number(token: str) -> float | None:
    """The finite number `token` spells, or None; stricter than float() ('nan', 'inf', '1_0' are not numbers)."""
    if not _NUMBER.fullmatch(token):
        return None
    value = float(token)
    return value if math.isfinite(value) else None


def integer(token: str) -> int | None:
    """The whole number `token` spells ('7', '-1'; also '7.0' as written by some generators), or None."""
    if _INTEGER.fullmatch(token):
        return int(token)
    value = number(token)
    if value is not None and value.is_integer() and abs(value) < 2**53:
        return int(value)
    return None


def label_of(node: int) -> str:
    """The location label of a node number, as written in the file."""
    return str(node)


def check_coordinate(value: float, line: int, what: str) -> float:
    """Reject coordinates so large that squared distances overflow."""
    if abs(value) > MAX_COORDINATE:
        raise InstanceError(f"{what} {value:g} is too large (at most {MAX_COORDINATE:g} in size)", line)
    return value


def build_spec(**fields: Any) -> ProblemSpec:
    """ProblemSpec(**fields), with a validation failure turned into an InstanceError."""
    return checked(ProblemSpec, **fields)


def checked(model: type[M], line: int | None = None, **fields: Any) -> M:
    """model(**fields) (a Location, a constraint, ...), with a validation failure as an InstanceError."""
    try:
        return model(**fields)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(part) for part in first.get("loc", ()))
        detail = str(first.get("msg", "invalid value")).removeprefix("Value error, ")
        raise InstanceError(
            f"the instance is not a valid problem: {where + ': ' if where else ''}{detail}", line
        ) from exc


def guarded(parse: Callable[[str], ProblemSpec], text: str) -> ProblemSpec:
    """Run a reader; an unexpected low-level failure still surfaces as an InstanceError, not a 500."""
    try:
        return parse(text)
    except InstanceError:
        raise
    except (ArithmeticError, IndexError, KeyError, TypeError, ValueError) as exc:  # pragma: no cover - a bug
        raise InstanceError(f"the instance could not be read ({type(exc).__name__}: {exc})") from exc
