"""An attached file, read into what POST /api/v1/runs takes: an instance's format, or a ProblemSpec from a CSV.

A CSV has a header row naming its columns (label, x, y or lat, lon, and optionally demand, service time,
window start and end, prize, depot). The first row is the depot unless a `depot` column marks another.
"""

from __future__ import annotations

import csv
import io
from typing import Any

from pydantic import ValidationError

from app.problem.instances import InstanceError, guess_format, parse_instance
from app.problem.spec import ProblemSpec

ALIASES = {
    "label": ("label", "name", "id", "stop", "location", "city", "place"),
    "x": ("x", "x_coord", "xcoord"),
    "y": ("y", "y_coord", "ycoord"),
    "lat": ("lat", "latitude"),
    "lon": ("lon", "lng", "long", "longitude"),
    "demand": ("demand", "load", "quantity", "qty"),
    "service_time": ("service_time", "service", "service time", "duration"),
    "early": ("ready", "ready_time", "earliest", "window_start", "tw_start", "open", "from"),
    "late": ("due", "due_date", "due_time", "latest", "window_end", "tw_end", "close", "to"),
    "prize": ("prize", "penalty"),
    "depot": ("depot", "is_depot"),
}
TRUE = {"1", "true", "yes", "y", "depot", "x"}


class UploadError(ValueError):
    """The file cannot be read; the message says which line or column, for the person who attached it."""


def read_upload(filename: str, text: str) -> dict[str, Any]:
    """{"kind": "instance", "format"} for TSPLIB/VRPLIB/Solomon text, or {"kind": "problem", "problem"}."""
    name = filename.lower()
    if not name.endswith((".csv", ".tsv")):
        try:
            fmt = {".tsp": "tsplib", ".vrp": "vrplib"}.get(name[name.rfind(".") :]) or guess_format(text)
            parse_instance(fmt, text)  # type: ignore[arg-type]
        except InstanceError as exc:
            if not _looks_like_csv(text):
                raise UploadError(f"{filename}: {exc}") from exc
        else:
            return {"kind": "instance", "format": fmt}
    spec = read_csv(text, filename)
    return {"kind": "problem", "problem": spec.model_dump(mode="json", exclude_none=True)}


def _looks_like_csv(text: str) -> bool:
    first = text.lstrip().split("\n", 1)[0]
    return any(sep in first for sep in ",;\t")


def _columns(header: list[str]) -> dict[str, int]:
    names = [h.strip().lower().replace("-", "_") for h in header]
    found: dict[str, int] = {}
    for role, aliases in ALIASES.items():
        for i, name in enumerate(names):
            if name in aliases or name.replace("_", " ") in aliases:
                found.setdefault(role, i)
    return found


def read_csv(text: str, filename: str = "the file") -> ProblemSpec:
    """A one-route tour from the first (or the marked) depot through every row."""
    try:
        dialect = csv.Sniffer().sniff(text[:4096], delimiters=",;\t")
    except csv.Error:
        dialect = csv.excel
    rows = [r for r in csv.reader(io.StringIO(text), dialect) if any(cell.strip() for cell in r)]
    if len(rows) < 2:
        raise UploadError(f"{filename}: a header row and at least one location are needed")
    cols = _columns(rows[0])
    planar, geo = {"x", "y"} <= cols.keys(), {"lat", "lon"} <= cols.keys()
    if not (planar or geo):
        raise UploadError(f"{filename}: the header must name x and y, or lat and lon (it has {', '.join(rows[0])})")
    locations, depot = [], None
    for number, row in enumerate(rows[1:], start=2):
        location = _location(row, cols, number, filename, geo and not planar)
        locations.append(location)
        if depot is None and "depot" in cols and _cell(row, cols["depot"]).lower() in TRUE:
            depot = location["label"]
    depot = depot or locations[0]["label"]
    try:
        return ProblemSpec.model_validate(
            {
                "name": filename,
                "locations": locations,
                "metric": "haversine_km" if geo and not planar else "euclidean",
                "routes": {"count": 1, "start": depot},
            }
        )
    except ValidationError as exc:
        raise UploadError(f"{filename}: {exc.errors()[0]['msg']}") from exc


def _cell(row: list[str], index: int) -> str:
    return row[index].strip() if index < len(row) else ""


def _location(row: list[str], cols: dict[str, int], line: int, filename: str, geo: bool) -> dict[str, Any]:
    label = _cell(row, cols["label"]) if "label" in cols else ""
    out: dict[str, Any] = {"label": label or str(line - 1)}
    for role in ("lat", "lon") if geo else ("x", "y"):
        out[role] = _number(row, cols[role], line, role, filename)
    for role in ("demand", "service_time", "prize"):
        if role in cols and _cell(row, cols[role]):
            out[role] = _number(row, cols[role], line, role, filename)
    if "early" in cols and "late" in cols and _cell(row, cols["early"]) and _cell(row, cols["late"]):
        out["window"] = [
            _number(row, cols["early"], line, "window start", filename),
            _number(row, cols["late"], line, "window end", filename),
        ]
    return out


def _number(row: list[str], index: int, line: int, what: str, filename: str) -> float:
    cell = _cell(row, index)
    try:
        return float(cell.replace(",", ".")) if cell.count(",") == 1 and "." not in cell else float(cell)
    except ValueError:
        raise UploadError(f"{filename}, line {line}: {what} {cell!r} is not a number") from None
