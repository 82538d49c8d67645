"""Several windows at one stop: "the bakery is open 9-12 and 14-17", "B (3, 4) open 8:00-10:00, 15:00-18:00",
"C accepts deliveries from 9 to 11 or from 13 to 15".

One window is the place readers' (app/interpret/prose_values.py); two or more make a fleet problem's
`windows` (service starts inside one of them). Bare hours are hours of the day; times are minutes.
"""

from __future__ import annotations

import re

from app.interpret.facts import Facts, Prose
from app.interpret.mentions import find_mentions
from app.interpret.shifts import TIME, minutes

_ONE = rf"(?:from\s+|between\s+)?(?P<a{{i}}>{TIME})\s*(?:-|–|—|to|until|till|and)\s*(?P<b{{i}}>{TIME})"
_JOIN = (
    r"\s*(?:,\s*(?:and\s+|or\s+|then\s+)?|and\s+(?:again\s+)?|or\s+|&\s*|then\s+(?:again\s+)?|/\s*|\+\s*)(?:again\s+)?"
)
_OPEN = re.compile(
    r"\s*(?:\([^)]*\)\s*)?(?:[:,-]\s*)?(?:(?:is|are)\s+)?(?:only\s+)?(?:open(?:s)?|available|accepts?\s+deliveries|"
    r"receives?\s+(?:deliveries|visitors)?|can\s+be\s+(?:visited|served)|has\s+(?:time\s+)?windows?|windows?|"
    r"opening\s+hours)\s*(?:[:=]|from|between)?\s*(?=\S)",
    re.IGNORECASE,
)
_WINDOWS = re.compile(
    _ONE.format(i=1) + "(?:" + _JOIN + _ONE.format(i=2) + ")(?:" + _JOIN + _ONE.format(i=3) + ")?", re.IGNORECASE
)


def _window(match: re.Match[str], i: int) -> tuple[float, float] | None:
    a, b = match.group(f"a{i}"), match.group(f"b{i}")
    if a is None or b is None:
        return None
    early, late = minutes(a), minutes(b)
    if early is None or late is None:
        return None
    if late < early and late < 720:  # "9-12 and 2-5": the afternoon
        late += 720
    return (early, late)


def read_stop_windows(prose: Prose) -> Facts:
    """Each stop said to be open in two or more windows, its windows in time order."""
    text, facts = prose.text, Facts()
    for mention in find_mentions(text, prose.book):
        opened = _OPEN.match(text, mention.end)
        if opened is None:
            continue
        match = _WINDOWS.match(text, opened.end())
        if match is None:
            continue
        windows = [w for i in (1, 2, 3) if (w := _window(match, i)) is not None]
        if len(windows) < 2:
            continue
        if any(b < a for a, b in windows):
            continue  # not a window as written: the accounting asks about the times
        facts.stop_windows[mention.place.label] = sorted(windows)
    return facts
