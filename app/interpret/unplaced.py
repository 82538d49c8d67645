"""Places a request names but gives no position for: a line of a place list that holds a name and no
coordinates ("Mrs. Fernández – (sorry, I don't have her grid reference yet)"), and a place the prose
sends the route to that no list holds ("I also have to drop a parcel at the Post Office").

Dropping either would plan a different round from the one asked for, so the interpreter asks for them.
Only a name-like text counts: a line of the list that is a remark, or a preposition before a depot, a
known place, a weekday or a person signing off, is not a place.
"""

from __future__ import annotations

import re

from app.interpret.labels import clean
from app.interpret.places import PlaceBook
from app.interpret.realplaces import COMMON

_NAME = re.compile(
    r"(?:[A-Z][\w'’.&-]*|Mrs?\.?|Ms\.?|Dr\.?)(?:\s+(?:[A-Z0-9][\w'’.&-]*|of|on|upon|de|la|le|van|der))*$"
)
_HEAD = re.compile(
    r"^\s*(?:[-*•]\s*|\d{1,3}[.)]\s*)?(?P<head>[^:=(\[\d–—|;]{2,60}?)\s*(?:[:=(\[–—|;]|\s-\s|$|"
    r"(?=[^\w\n]*[-+]?\d+(?:[.,]\d+)?\s*[,;/ ]\s*[-+]?\d))"
)  # a row's name: before its separator, or before a pair after marks no reader knows ("Bell Antiques ~ 14, 8")
_REMARK = re.compile(
    r"^(?:note|notes|ps|p\.s|thanks?|thank\s+you|cheers|regards|kind\s+regards|best|hi|hello|dear|sorry|"
    r"please|total|sum|all|each|every|the\s+\w+\s+is|we|i|our|my|it|this|that|there|here|places|stops|customers|"
    r"clients|sites|jobs|deliveries|addresses|locations|cities|towns|shops|stores|visits|points|nodes)\b",
    re.IGNORECASE,
)
_VISIT = re.compile(
    r"\b(?:drop(?:ping)?|deliver(?:ing)?|visit(?:ing)?|stop(?:ping)?|go(?:ing)?|call(?:ing)?|pick(?:ing)?\s+up|"
    r"collect(?:ing)?|see(?:ing)?|pass(?:ing)?|swing|pop(?:ping)?|head(?:ing)?|bring(?:ing)?|take|taking)\b"
    r"[^.!?\n]{0,40}?\b(?:at|to|by|in\s+at)\s+(?:the\s+)?(?P<name>[A-Z][\w'’.&-]*(?:\s+(?:[A-Z0-9][\w'’.&-]*|of|"
    r"upon))*)"
)
_NOT_PLACE_WORDS = re.compile(
    r"(?:monday|tuesday|wednesday|thursday|friday|saturday|sunday|january|february|march|april|may|june|july|"
    r"august|september|october|november|december|i|me|you|us|them|it|all|once|least|most|first|last|end|home|"
    r"noon|midday|midnight)$",
    re.IGNORECASE,
)


def _known(book: PlaceBook, name: str) -> bool:
    """A name the book holds, or one that holds a known name or is held by one ("the Depot", "Depot 2")."""
    low = name.casefold()
    for place in book:
        for known in (place.label, *place.aliases):
            k = known.casefold()
            if k == low or k in low or low in k:
                return True
    return False


def unplaced_in_list(lines: list[str], record_lines: list[int], book: PlaceBook) -> list[str]:
    """Names on lines inside a block of place lines (between its first and last record) without a position."""
    if not record_lines:
        return []
    found: list[str] = []
    first, last = min(record_lines), max(record_lines)
    if len(record_lines) == 1:  # one row read: the lines right after it are rows too
        last = min(len(lines), first + 30)
    records = set(record_lines)
    for number in range(first + 1, last):
        line = lines[number]
        if number in records or not line.strip():
            continue
        head = _HEAD.match(line)
        name = clean(re.sub(r"[^\w'’.)]+$", "", head.group("head"))) if head else ""  # "Bell Antiques ~ 14, 8"
        rest = line[head.end() :].strip(" :;,.-–—") if head else ""
        if not rest or line.rstrip().endswith(":"):
            continue  # "Stops:", "Places (x, y):": a heading over the rows, not a row
        unsure = _UNSURE.search(rest) is not None and name[:1].isupper() and len(name.split()) <= 5
        if not name or _REMARK.match(name) or not (_NAME.match(name) or unsure) or _known(book, name):
            continue
        found.append(name)
    return found


_UNSURE = re.compile(
    r"\b(?:not\s+sure|unsure|unknown|don'?t\s+know|no\s+idea|tb[cad]|not\s+known|to\s+be\s+confirmed|"
    r"will\s+(?:find\s+out|check|confirm)|i'?ll\s+(?:ring|call|check|confirm|find\s+out)|somewhere)\b",
    re.IGNORECASE,
)  # "Wetherby's new place - not sure exactly, he's moved": a stop without a position yet


def unplaced_in_prose(text: str, book: PlaceBook) -> list[str]:
    """Places the prose sends the route to ('drop a parcel at the Post Office') that no list holds."""
    found: list[str] = []
    for match in _VISIT.finditer(text):
        name = clean(match.group("name"))
        if not name or _NOT_PLACE_WORDS.match(name) or _known(book, name):
            continue
        if name.isupper() and all(w.lower() in COMMON for w in name.split()):
            continue  # "the visit has to START inside the window": a word said loudly, not a place
        if re.search(r"\d", name):
            continue  # "at 8:00", "to 12 stops" are no places
        found.append(name)
    return list(dict.fromkeys(found))
