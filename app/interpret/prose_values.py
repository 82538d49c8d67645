"""Per-place values written in sentences about a place named elsewhere: "A needs 3 pallets", "B takes 20
minutes", "C is open 9:00-10:00", "deliver to D by 10:30", "E can't be visited before 14:00".

They fill only what a table or list did not already say.
"""

from __future__ import annotations

import functools
import re

from app.interpret.columns import parse_window
from app.interpret.depots import STRONG_DEPOT_WORDS
from app.interpret.facts import Facts, PlaceValues, Prose
from app.interpret.mentions import find_mentions
from app.interpret.places import Place
from app.interpret.units import CLOCK, DURATION, clock_minutes, duration_minutes

_ROW_NOTE = r"(?:[-–—:]\s*[a-z][\w '-]{0,30}?,\s*)?"  # "Mr Kowalski - insulin, needs to be seen before 10:00"
_DEMAND = re.compile(
    r"^\s*(?:\([^)]*\)\s*)?(?:['’]s\s+(?:order|demand|load|delivery|drop|amount)\s+(?:is\s+)?(?:now\s+)?(?:is\s+)?|"
    r"(?:is|are)\s+(?:now\s+|only\s+|actually\s+)*(?=\d+(?:\.\d+)?\s*(?:boxes|crates|pallets?|parcels?|bags?|cases?|"
    r"items?|units?|kg|litres?|liters?)\b)|"
    r"needs|wants|requires|orders|ordered|gets|receives|takes\s+delivery\s+of|has\s+a\s+demand"
    r"\s+of|has\s+demand|demands?|demand\s+(?:is|of|=|:))\s*(?P<n>\d+(?:\.\d+)?)\s*(?!\s*(?:min|minutes|hours?|h)\b)",
    re.IGNORECASE,
)
_SERVICE = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?(?:takes|needs|requires|has\s+a\s+service\s+time\s+of|service\s+(?:is|"
    rf"of|=|:|takes))\s*(?P<d>{DURATION})",
    re.IGNORECASE,
)
_OPEN = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?(?:is\s+)?(?:only\s+)?(?:open|available|accepts\s+deliveries|receives|"
    rf"can\s+be\s+visited|must\s+be\s+visited|has\s+a\s+window|window)\s*(?:from|between|:)?\s*"
    rf"(?P<w>(?:{CLOCK})\s*(?:-|–|—|to|until|and)\s*(?:{CLOCK}))",
    re.IGNORECASE,
)
_BY = re.compile(r"\b(?:deliver(?:y|ed)?\s+to|reach|visit|be\s+at|arrive\s+at|get\s+to|serve)\s+$", re.IGNORECASE)
_BY_AFTER = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?{_ROW_NOTE}(?:(?:must|needs?\s+to|has\s+to|should)\s+be\s+(?:visited|served|reached|seen|"
    rf"there)\s+|only\s+)?"
    rf"(?:by|before|no\s+later\s+than)\s+(?P<t>{CLOCK})",
    re.IGNORECASE,
)
_NOT_BEFORE = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?{_ROW_NOTE}(?:can'?t|cannot|can\s+not|must\s+not|mustn'?t|shouldn'?t)\s+be\s+"
    rf"(?:visited|served|reached)\s+(?:before|until)\s+(?P<t>{CLOCK})|^\s*{_ROW_NOTE}(?:only\s+)?"
    rf"(?:after|not\s+before|from)\s+(?P<u>{CLOCK})\b(?!\s*(?:-|–|to|until))",
    re.IGNORECASE,
)
_ANY_WINDOW = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?{_ROW_NOTE}(?:[:=\-–]\s*|(?:['’]s)?\s*(?:(?:time|visit|delivery|new)\s+)?(?:window|slot)\s*"
    rf"(?:is|:|=|has\s+(?:changed|moved)\s+to)?\s*(?:now\s+|changed\s+to\s+|moved\s+to\s+)?|is\s+(?:only\s+)?open\s+|"
    rf"open\s+|available\s+)?(?P<w>(?:from\s+|between\s+|after\s+)?(?:{CLOCK}|\d{{1,2}})\s*(?:-|–|—|to|until|and|"
    rf",?\s*(?:but\s+)?(?:till|until|before))\s*"
    rf"(?:{CLOCK}|\d{{1,2}}(?:\s*[ap]\.?m\.?)?))",
    re.IGNORECASE,
)
_SAID_BETWEEN = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?(?:[a-z][a-z']*\s+){{1,6}}?(?:between|from)\s+"
    rf"(?P<w>(?:{CLOCK}|\d{{1,2}})\s*(?:-|–|—|to|until|till|and)\s*(?:{CLOCK}|\d{{1,2}}(?:\s*[ap]\.?m\.?)?))"
)  # "the bank only lets me in between 9 and 9:45", "the pharmacy pickup is between 10:30 and 11:15am"
_CLOSES = re.compile(
    rf"^\s*(?:\([^)]*\)\s*)?(?:[a-z][a-z']*\s+){{0,3}}?(?:closes|shuts|closing\s+time\s+is|is\s+closed\s+from)"
    rf"\s+(?:at\s+)?(?P<t>{CLOCK})",
    re.IGNORECASE,
)  # "the post office counter closes at 10am": arrive by then
_ELLIPTIC_DEMAND = re.compile(
    r"^\s*(?:\([^)]*\)\s*)?(?:only\s+|just\s+)?(?P<n>\d+(?:\.\d+)?)\b(?!\s*(?:min|minutes|hours?|h|am|pm|[:.]\d))"
)
FAR = float("inf")


_EXCEPT_SERVICE = re.compile(
    rf"\bexcept\s+(?:for\s+)?(?:the\s+)?(?:(?P<k>two|three|four|five|\d+)\s+)?(?P<word>[a-z][a-z-]+)\s+"
    rf"(?:ones|visits|stops|jobs|calls|patients|customers)\s*,?\s*(?:which|that|who)?\s*(?:are|take|last|need)\s+"
    rf"(?:only\s+)?(?P<d>{DURATION})",
    re.IGNORECASE,
)
_COUNT = {"two": 2, "three": 3, "four": 4, "five": 5}


def _service_exceptions(text: str, prose: Prose) -> dict[str, float]:
    """'each visit 25 min, except the two insulin ones which are 15 min': the places whose own line says
    'insulin' take 15 minutes; nothing when the lines do not hold as many as the text counts."""
    found: dict[str, float] = {}
    for match in _EXCEPT_SERVICE.finditer(text):
        word, minutes = match.group("word").lower(), duration_minutes(match.group("d"))
        if minutes is None:
            continue
        word_said = re.compile(rf"\b{re.escape(word)}\b", re.IGNORECASE)
        lines = [line for line in text.splitlines() if word_said.search(line)]
        rule_line = next((line for line in lines if match.group(0) in line), "")
        in_rule = bool(find_mentions(rule_line, prose.book))  # a place the rule's own line names is no exception
        named = dict.fromkeys(m.place.label for line in lines for m in find_mentions(line, prose.book))
        labels = [n for n in named if not word_said.search(n) and not (in_rule and n in rule_line)]
        said = match.group("k")
        wanted = (int(said) if said.isdigit() else _COUNT[said.lower()]) if said else None
        if labels and (wanted is None or wanted == len(labels)):
            found.update({label: minutes for label in labels})
    return found


def _unset(place: Place, said: dict[str, object], revising: bool, name: str) -> bool:
    """Neither the table nor an earlier sentence gave the place this value: a later sentence may (in a
    follow-up, what the previous plan held is no obstacle: "Ozturk's order is 6 boxes now")."""
    return (revising or getattr(place, name) is None) and name not in said


def read_prose_values(prose: Prose) -> Facts:
    """Demand, service and window of places from sentences about them, where the book has none yet."""
    text, book = prose.text, prose.book
    found: dict[str, dict[str, object]] = {}
    listing_from: int | None = None  # where the last "A wants 3 crates" ended, while its sentence goes on
    for m in find_mentions(text, book):
        place = m.place
        said = found.setdefault(place.label, {})
        unset = functools.partial(_unset, place, said, prose.revising)
        after = text[m.end : m.end + 80]
        if listing_from is not None and re.search(r"[.;!?\n]", text[listing_from : m.start]):
            listing_from = None
        if unset("demand") and (d := _DEMAND.match(after)):
            said["demand"] = float(d.group("n"))
            listing_from = m.end + d.end()
        elif unset("demand") and listing_from is not None and (e := _ELLIPTIC_DEMAND.match(after)):
            said["demand"] = float(e.group("n"))  # "Mrs Ode wants 3 crates, Mr Falk 5, the Deli 4"
            listing_from = m.end + e.end()
        if unset("service") and (s := _SERVICE.match(after)):
            said["service"] = duration_minutes(s.group("d"))
        if unset("window") and (w := _OPEN.match(after) or _ANY_WINDOW.match(after)):
            window = parse_window(w.group("w"))
            clockish = re.search(r"\d[:h.]\d\d|[ap]\.?m|noon", w.group("w"), re.IGNORECASE)
            if window is not None and (clockish or re.search(r"window|open|available", w.group(0), re.I)):
                said["window"] = window
        if (
            unset("window")
            and (w := _SAID_BETWEEN.match(after))
            and re.search(r"\d[:h.]\d\d|[ap]\.?m|noon", w.group("w"), re.IGNORECASE)
        ):
            if (between := parse_window(w.group("w"))) is not None:
                said["window"] = between
        if (
            unset("window")
            and place.role != "depot"
            and not STRONG_DEPOT_WORDS.search(place.label)  # "the depot closes at 14:00" ends every route
            and (c := _CLOSES.match(after))
            and (late := clock_minutes(c.group("t"))) is not None
        ):
            said["window"] = (0.0, late)
        if unset("window") and (b := _BY_AFTER.match(after)):
            late = clock_minutes(b.group("t"))
            if late is not None and (_BY.search(text[max(0, m.start - 30) : m.start]) or b.group(0).strip()):
                said["window"] = (0.0, late)
        if unset("window") and (n := _NOT_BEFORE.match(after)):
            early = clock_minutes(n.group("t") or n.group("u"))
            if early is not None:
                said["window"] = (early, FAR)
    for label, minutes in _service_exceptions(text, prose).items():
        found.setdefault(label, {})["service"] = minutes
    values = {label: PlaceValues(**said) for label, said in found.items() if said}  # type: ignore[arg-type]
    return Facts(place_values=values)
