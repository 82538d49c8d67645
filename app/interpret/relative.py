"""Places given by where they are from another place: "Biscuit is 400m due east of my flat", "Luna lives
300 m north of Biscuit", "Florist - 5 km west of the community centre and 1 km north", "Low Farm: 4.2 km N,
1.5 km E" under "Positions from the practice", "Dotty is exactly halfway between Otis and Biscuit".

Each statement names a place, its offsets (east/west, north/south, each with a distance and a unit) and the
place they are measured from. The one place everything is measured from and that no statement places (the
flat, the practice) is put at (0, 0); the others follow, in any order, through chains. A statement is used
only when every part of it is read; a place whose chain never reaches the origin is left for the question
about places without a position, never guessed.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass

from app.interpret.labels import clean
from app.interpret.scale import unit_km

_UNIT = r"(?:km|kms|kilomet(?:er|re)s?|k|m|metres?|meters?|mi|miles?)"
_DIR = r"(?:north|south|east|west|n|s|e|w)"
OFFSET = re.compile(
    rf"(?<![\w.])(?P<n>\d+(?:\.\d+)?)\s*(?:(?P<unit>{_UNIT})\b\.?)?\s*(?:(?:due|dead|directly|straight|further|more|"
    rf"exactly|roughly|about)\s+)*(?P<dir>{_DIR})\b(?!['’]\w)",
    re.IGNORECASE,
)  # "400m due east", "4.2 km N", "2 km further north"
_FROM = re.compile(
    r"\b(?:of|from)\s+(?P<ref>(?:the\s+|my\s+|our\s+|his\s+|her\s+)?[\w'’&.-]+(?:\s+(?!and\b|then\b|but\b)[\w'’&.-]+){0,3}?)"
    r"(?=\s*(?:[,.;:!?)(+&]|\band\b|\bbut\b|\bthen\b|$))",
    re.IGNORECASE,
)
_HALFWAY = re.compile(
    r"\b(?:(?:exactly\s+|right\s+)?(?:halfway|half\s*way|midway|in\s+the\s+middle)\s+|(?:exactly|right)\s+)between\s+"
    r"(?P<a>[\w'’&. -]{1,40}?)\s+and\s+(?P<b>[\w'’&. -]{1,40}?)(?=\s*(?:[,.;:!?)(]|$))",
    re.IGNORECASE,
)  # "Dotty is exactly halfway between Otis and Biscuit", "the bar is right between X and Y (halfway)"
_SUBJECT = re.compile(
    r"^\s*(?:[-*•]\s*|\d{1,3}[.)]\s*)?(?P<name>[^:–—\n]{1,60}?)\s*(?::|\s[-–—]\s|\s+(?:is|are|sits|lies|lives|live)\s|['’]s\s|"
    r",\s+(?=\d)|\s+(?=\d+(?:\.\d+)?\s*(?:km|m|mi|miles?|metres?)?\s+(?:due\s+)?(?:north|south|east|west)\b))"
)
_LEGEND = re.compile(
    r"\b(?:positions?|coordinates|distances?|offsets?|everything|all|where\s+(?:things|stuff|they)\s+are)\b[^.\n]{0,30}?"
    r"\b(?:from|of)\s+(?:the\s+|my\s+|our\s+)?(?P<origin>[a-z][\w'’ ]{1,30}?)\s*(?:[,:).(]|\s+(?:in|E/N|N/E)\b|$)|"
    r"\(\s*(?:km|miles|mi|m|metres|meters)\s+from\s+(?:the\s+|my\s+)?(?P<origin2>[a-z][\w'’ ]{1,30}?)\s*[,)]",
    re.IGNORECASE | re.MULTILINE,
)  # "Positions from the practice:", "Farms (km from practice, E/N):"
_PRONOUN = {"me", "us", "here", "home", "mine"}
_TO_M = {"km": 1000.0, "m": 1.0, "mi": 1609.344}
_DECLARED = re.compile(r"\b(km|kilomet(?:er|re)s|miles|metres|meters)\b", re.IGNORECASE)
_SPLIT = re.compile(
    r"(?<=[.!?])\s+|\n|;|(?:,\s+(?:and\s+|oh\s+and\s+|then\s+)?|\s+(?:and|then)\s+)(?=(?:the\s+|my\s+|our\s+)?"
    r"[A-Za-z][\w'’&]*(?:\s+[A-Za-z][\w'’&]*)?\s+(?:is|are|lives|sits|lies)\s+(?:about\s+|roughly\s+|exactly\s+|"
    r"another\s+)?\d)"
)  # sentences, and clauses with a subject of their own: "Bramble lives at the church, the church is 700m north"
_AT = re.compile(
    r"\b(?:lives|is|are|sits|stays)\s+(?:at|in)\s+(?P<ref>(?:the\s+|my\s+)?[\w'’&-]+(?:\s+[\w'’&-]+)?)\s*(?:[,.;]|$)",
    re.I,
)


@dataclass
class _Statement:
    name: str
    moves: list[tuple[float, str, str]]  # (distance, unit or "", direction letter)
    ref: str | None
    halfway: tuple[str, str] | None = None

    def offset(self, unit: str) -> tuple[float, float]:
        """East and north in `unit`; a distance said without a unit is in it."""
        east = north = 0.0
        for distance, said, direction in self.moves:
            value = distance * _TO_M[said or unit] / _TO_M[unit]
            east += value if direction == "e" else -value if direction == "w" else 0.0
            north += value if direction == "n" else -value if direction == "s" else 0.0
        return east, north


def _unit(word: str | None) -> str:
    low = (word or "").lower().rstrip("s.")
    if low.startswith("kilomet") or low in ("km", "k"):
        return "km"
    if low.startswith("mi"):
        return "mi"
    return "m" if low.startswith("m") else ""


def _key(name: str) -> str:
    name = re.sub(r"['’]s$", "", clean(name)).strip()
    return re.sub(r"^(?:the|my|our|his|her)\s+", "", name, flags=re.IGNORECASE).casefold()


_UNREAD = "\x00unread"  # a statement measured from two places at once: never placed, always asked about
_PRONOUN_SUBJECT = re.compile(r"^(?:she|he|they|it|this\s+one|that\s+one)$", re.IGNORECASE)


@dataclass
class Row:
    """A statement's place as read: its name and the text of its line (what else the row says)."""

    name: str
    line: str


def _statements(text: str) -> tuple[list[_Statement], str | None, dict[str, Row]]:
    legend = _LEGEND.search(text)
    origin = _key(legend.group("origin") or legend.group("origin2")) if legend else None
    origin = None if origin in _PRONOUN else origin  # "2 km north of me" is no legend
    found: list[_Statement] = []
    rows: dict[str, Row] = {}
    for line in text.splitlines():
        line_subject = _SUBJECT.match(line)
        for piece in _SPLIT.split(line):
            offsets = list(OFFSET.finditer(piece))
            halfway = _HALFWAY.search(piece)
            living = _AT.search(piece) if not offsets and not halfway else None
            if not offsets and not halfway and not living:
                continue
            subject = _SUBJECT.match(piece)
            if subject is None:
                continue
            name = re.sub(  # "oh and also add the Co-op, 2 km north of the bakery": the Co-op
                r"^(?:(?:oh|and|then|also|plus|please|pls|(?:can\s+you\s+|could\s+you\s+)?(?:add|include)|"
                r"(?:there'?s\s+)?(?:a\s+)?new\s+(?:stop|drop|one|place))\b[,:]?\s+)+",
                "",
                subject.group("name"),
                flags=re.IGNORECASE,
            )
            name = re.split(r"\.*\s*\b(?:i\s+mean|sorry|i\s+meant)\b[,:]?\s*", name, flags=re.IGNORECASE)[
                -1
            ]  # "Brick Lane.. I mean Brick Row"
            name = clean(re.sub(r"\s*\([^)]*(?:\)|$)", "", name))  # "Max & Ruby (same house, 2 dogs) are ..."
            name = re.sub(r"\s*,\s*(?:he|she|they|it|who|which)\b.*$", "", name, flags=re.IGNORECASE)  # "Rex, he's"
            name = re.sub(r"\s+(?:too|as\s+well|also)$", "", name, flags=re.IGNORECASE)  # "add Rex too, he's 200 m"
            name = re.sub(r"^the\s+(?=\S)", "", name, flags=re.IGNORECASE)  # "The well is 200 m east": the well
            if _PRONOUN_SUBJECT.match(name) and line_subject is not None:
                name = clean(line_subject.group("name"))  # "Mrs Okoro: 45 min ... She's 6 km east of me"
            if not name or len(name.split()) > 5 or _PRONOUN_SUBJECT.match(name):
                continue
            rows.setdefault(_key(name), Row(name, line))
            if halfway:
                found.append(_Statement(name, [], None, (_key(halfway.group("a")), _key(halfway.group("b")))))
                continue
            if living is not None:  # "Bramble lives at the church": where the church is placed
                found.append(_Statement(name, [], _key(living.group("ref"))))
                continue
            moves = [(float(m.group("n")), _unit(m.group("unit")), m.group("dir").lower()[0]) for m in offsets]
            refs = [m for m in _FROM.finditer(piece, offsets[0].start()) if m.start() >= offsets[0].end()]
            if len({_key(r.group("ref")) for r in refs}) > 1:
                found.append(_Statement(name, [], _UNREAD))  # two places measured from: left to the question
                continue
            ref = _key(refs[0].group("ref")) if refs else None
            if ref is None and re.search(r"\b(?:another|further)\b", piece, re.IGNORECASE) and found:
                ref = _key(found[-1].name)  # "Pepper is another 600m further north": from the last one placed
            found.append(_Statement(name, moves, ref if ref is not None else origin))
    return found, origin, rows


def _reached(named: dict[str, _Statement], root: str) -> set[str]:
    """The statements whose chain of references ends at `root`."""
    reached = {root}
    grew = True
    while grew:
        grew = False
        for key, statement in named.items():
            refs = statement.halfway or ((statement.ref,) if statement.ref else ())
            if key not in reached and refs and all(r in reached for r in refs):
                reached.add(key)
                grew = True
    return reached - {root}


def frame_metres(history: str) -> float | None:
    """Metres per coordinate unit of a problem read from `history` (the earlier messages): the unit its
    relative statements were placed in, or the scale it states ("positions in km"); None when unsaid."""
    _, _, _, unit = relative_places(history)
    if unit:
        return _TO_M[unit]
    per_km = unit_km(history)
    return per_km * 1000.0 if per_km is not None else None


def placed_from_known(
    text: str, known: dict[str, tuple[float, float]], metres: float | None
) -> tuple[dict[str, tuple[float, float]], dict[str, Row], list[str]]:
    """A follow-up's new places said by where they are from places the problem already has ("add the Co-op,
    2 km north of the bakery"): ({label: (x, y)} in the problem's units, their rows, names left unplaced). An
    offset with a unit is placed only when the problem's unit is known (`metres` per unit); one without a
    unit is in the problem's units."""
    statements, _, rows = _statements(text)
    anchors = {_key(label): point for label, point in known.items()}
    placed: dict[str, tuple[float, float]] = {}
    unplaced: list[str] = []
    for statement in statements:
        key = _key(statement.name)
        if key in anchors:
            continue  # a sentence about a place the problem has: a move, for the correction readers
        if statement.halfway:
            a, b = statement.halfway
            if a in anchors and b in anchors:
                placed[statement.name] = ((anchors[a][0] + anchors[b][0]) / 2, (anchors[a][1] + anchors[b][1]) / 2)
            else:
                unplaced.append(statement.name)
            continue
        said = {u for _, u, _ in statement.moves if u}
        if statement.ref not in anchors or not statement.moves or (said and metres is None):
            unplaced.append(statement.name)
            continue
        east = north = 0.0
        for distance, unit, direction in statement.moves:
            value = distance * _TO_M[unit] / metres if unit and metres else distance
            east += value if direction == "e" else -value if direction == "w" else 0.0
            north += value if direction == "n" else -value if direction == "s" else 0.0
        x, y = anchors[statement.ref]
        placed[statement.name] = (round(x + east, 6), round(y + north, 6))
    return placed, {n: rows[_key(n)] for n in placed if _key(n) in rows}, unplaced


def rows_placed_as_said(text: str, points: dict[str, tuple[float, float]]) -> list[Row]:
    """The rows of statements measured from another place ("the Co-op, 2 km north of the bakery") whose two
    places sit in `points` as the statement says, up to one scale (the problem's unit): their offsets were
    read, whatever unit the coordinates are in."""
    at = {_key(label): point for label, point in points.items()}
    statements, _, rows = _statements(text)
    found: list[Row] = []
    for statement in statements:
        key, ref = _key(statement.name), statement.ref
        if key not in at or ref not in at or not statement.moves or key not in rows:
            continue
        east, north = statement.offset("m")
        dx, dy = at[key][0] - at[ref][0], at[key][1] - at[ref][1]
        scales = [d / o for d, o in ((dx, east), (dy, north)) if abs(o) > 1e-9]
        flat = all(abs(d) < 1e-6 for d, o in ((dx, east), (dy, north)) if abs(o) <= 1e-9)
        if flat and scales and min(scales) > 0 and max(scales) - min(scales) <= 1e-6 * max(scales):
            found.append(rows[key])
    return found


def relative_places(text: str) -> tuple[dict[str, tuple[float, float]], dict[str, Row], list[str], str]:
    """({label: (x, y)}, {label: its row}, labels that could not be placed, the unit of x and y) for the text's
    relative statements; the origin is among the placed labels, at (0, 0). Empty for fewer than two."""
    statements, legend_origin, rows = _statements(text)
    if len(statements) < 2:
        return {}, {}, [], ""
    named = {_key(s.name): s for s in statements}
    loose = {s.ref for s in statements if s.ref not in (None, _UNREAD) and s.ref not in named and s.ref not in _PRONOUN}
    mine = any(s.ref in _PRONOUN for s in statements)  # "of me": the writer's own place is an origin too
    if len(loose) + mine > 1:  # "300m north of the market" beside "of Yellow Door": the street food market
        for statement in statements:
            ends = [k for k in named if statement.ref and k.endswith(" " + statement.ref)]
            if statement.ref in loose and len(ends) == 1:
                statement.ref = ends[0]
    roots = {s.ref for s in statements if s.ref not in (None, _UNREAD) and s.ref not in named and s.ref not in _PRONOUN}
    if legend_origin is not None and legend_origin not in named:
        roots = {legend_origin}
    if not roots and any(s.ref in _PRONOUN for s in statements) and re.search(r"\bhome\b", text, re.IGNORECASE):
        roots = {"home"}  # "6 km east of me" from someone who "leaves home at 9"
    if len(roots) > 1:  # the place most statements are measured from; the rest are asked about, not guessed
        reach = sorted(((len(_reached(named, root)), root) for root in roots), reverse=True)
        roots = {reach[0][1]} if reach[0][0] > reach[1][0] else roots
    if len(roots) != 1:
        return {}, {}, [s.name for s in statements], ""
    origin = next(iter(roots))
    counts = Counter(u for s in statements for _, u, _ in s.moves if u)
    declared = _DECLARED.search(text)  # "Straight line miles, rough positions:" for numbers without a unit
    unit = counts.most_common(1)[0][0] if counts else _unit(declared.group(1)) if declared else "m"
    placed: dict[str, tuple[float, float]] = {origin: (0.0, 0.0)}
    changed = True
    while changed:
        changed = False
        for key, statement in named.items():
            if key in placed:
                continue
            if statement.halfway:
                a, b = statement.halfway
                if a in placed and b in placed:
                    placed[key] = ((placed[a][0] + placed[b][0]) / 2, (placed[a][1] + placed[b][1]) / 2)
                    changed = True
                continue
            ref = origin if statement.ref is None or statement.ref in _PRONOUN else statement.ref
            if ref in placed:
                east, north = statement.offset(unit)
                placed[key] = (placed[ref][0] + east, placed[ref][1] + north)
                changed = True
    for key, statement in named.items():  # "Bramble lives at the church": the church is Bramble's place, no stop
        if not statement.moves and not statement.halfway and statement.ref in named and key in placed:
            placed.pop(statement.ref, None)
    written = [m.group(0) for m in re.finditer(rf"\b{re.escape(origin)}(?:[ \t]+(?-i:[A-Z])[a-z]+)?\b", text, re.I)]
    labels = {key: s.name for key, s in named.items()} | {origin: max(written, key=len) if written else origin}
    homes = {s.ref for k, s in named.items() if not s.moves and not s.halfway and s.ref in named and k in placed}
    unplaced = [labels[k] for k in named if k not in placed and k not in homes]
    return (
        {labels[k]: (round(x, 6), round(y, 6)) for k, (x, y) in placed.items()},
        {labels[k]: rows[k] for k in placed if k in rows},
        unplaced,
        unit,
    )
