"""Sentences that restate what every plan already guarantees: "every client one time only", "each day at
least one visit", "an order can't be split", "if I arrive early I wait", "service may not start after the
window ends".

They carry cue words ("at least", "can't", "after") but state nothing to add to the spec: each stop is
visited exactly once, a fixed number of routes each visits at least one stop unless the text allows an
empty one, a stop's amount travels on one vehicle, and a vehicle early at a window waits for it. The
unread-sentence check treats such a clause as read only when nothing with a cue is left once the
restatement is taken out, so "each customer once, before noon" is still asked about.
"""

from __future__ import annotations

import re

_SUBJECT = (
    r"(?:day|date|van|vehicle|truck|route|trip|tour|loop|round|run|car|driver|crew|team|tech(?:nician)?|"
    r"salesm[ae]n|courier|robot|drone|bike|shift|sortie|one|them|of\s+them|both|all)s?"
)
_ONCE = (
    r"(?:(?:visited|served|seen|done|delivered|covered|inspected|called\s+on)\s+)?(?:exactly\s+|only\s+)?"
    r"(?:once|one\s+time(?:\s+only)?|a\s+single\s+time|one\s+visit|a\s+single\s+visit|1\s+visit|one\s+stop)"
    r"(?:\s+only)?"
)
_RESTATEMENTS = [
    # every stop once
    re.compile(
        rf"\b(?:each|every(?:one|body|\s+one)?|all(?:\s+the)?|any)\b[^.;:!?]{{0,60}}?\b(?:gets?|has|have|needs?|is|are|must\s+be|"
        rf"should\s+be|to\s+be|will\s+be|exactly|only)?\s*{_ONCE}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:served|done|visited|covered|handled|taken)\s+by\s+(?:exactly\s+|only\s+)?(?:one|a\s+single|1)\s+"
        rf"{_SUBJECT}(?:\s+in\s+(?:one|a\s+single)\s+visit)?",
        re.IGNORECASE,
    ),
    # no route empty (the default when the count is fixed)
    re.compile(
        rf"\b(?:at\s+least|minimum|min\.?|a\s+minimum\s+of|no\s+less\s+than|not\s+less\s+than)\s+(?:one|1|a)\b"
        rf"(?:\s+\w+){{0,3}}?\s*(?:(?:per|each|every|a|on\s+(?:each|every))\s+{_SUBJECT})?",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:no|none\s+of\s+(?:the|them|their)?\s*\w*|neither)\s*(?:{_SUBJECT}\s+)?(?:may|can|should|must|will|"
        rf"is\s+to)?\s*(?:be\s+|stay\s+|is\s+|are\s+)?(?:left\s+)?empty\b",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:both|all|every|each)\s+(?:of\s+the\s+)?{_SUBJECT}\s+(?:must\s+|should\s+|have\s+to\s+|has\s+to\s+|"
        rf"need\s+to\s+|needs\s+to\s+)?(?:have|has|get|gets|take|takes|do|does|include|includes|with|go\s+out|"
        rf"goes\s+out|used|be\s+used|are\s+used)\b(?:\s+(?:at\s+least\s+one\s+)?\w+)?",
        re.IGNORECASE,
    ),
    # one vehicle per order
    re.compile(
        r"\b(?:can(?:no|')?t|cannot|can\s+not|never|must\s+not|mustn'?t|shouldn'?t|should\s+not|may\s+not|don'?t|"
        r"do\s+not|won'?t|not\s+to|no)\s+(?:be\s+|get\s+|have\s+|receive\s+)?split\w*[^.;!?]*|\bno\s+splitting\b|"
        r"\bwithout\s+splitting\b|\bno\s+(?:split|partial)\s+(?:deliver|load|order|drop|pickup)\w*|"
        r"\b(?:goes|go|travels?|fits?)\s+(?:on|in)\s+(?:a\s+single|one)\s+(?:run|trip|van|vehicle|truck|tour|route)\b",
        re.IGNORECASE,
    ),
    # back at the base after each route ("after which the guard has to check in at the Gatehouse again")
    re.compile(
        r"\b(?:after\s+which|after\s+that|and\s+then|then|afterwards?)\b[^.;!?]{0,60}?\b(?:check(?:s)?\s+in|"
        r"reports?|returns?|come\s+back|comes\s+back|go\s+back|goes\s+back|head\s+back|be\s+back|is\s+back)\b"
        r"[^.;!?]*",
        re.IGNORECASE,
    ),
    # "has to land back on the Pad after every flight": each route returns to its base
    re.compile(
        r"\bback\s+(?:on|at|to|in)\s+(?:the\s+)?[\w' -]{1,30}?\s+(?:after|at\s+the\s+end\s+of)\s+(?:every|each)\s+\w+",
        re.IGNORECASE,
    ),
    # a note for the driver, not an order among stops ("C-15: call first", "ring ahead")
    re.compile(r"\b(?:call|phone|ring|text|knock|ring\s+the\s+bell)\s+(?:ahead|first|before(?:hand)?|twice)\b", re.I),
    # waiting at a window
    re.compile(
        r"\b(?:if|when)\s+(?:i|we|you|he|she|they|the\s+\w+|a\s+\w+)\s+(?:arrives?|gets?\s+there|(?:is|are|am)\s+"
        r"(?:there\s+)?early|comes?)\b[^.;!?]{0,40}?\b(?:wait\w*|is\s+fine|ok(?:ay)?)\b|"
        r"\b(?:arriv\w+|being|is|are)\s+(?:too\s+)?early\b[^.;!?]{0,30}?\b(?:wait\w*|fine|ok(?:ay)?|allowed)\b|"
        r"\bwait\w*\s+(?:is|are)\s+(?:fine|ok(?:ay)?|allowed)\b|"
        r"\b(?:can(?:no|')?t|cannot|can\s+not|must\s+not|may\s+not|not)\s+(?:begin|start)\s+(?:after|later|late)\b"
        r"[^.;!?]{0,40}|\bstart(?:ing)?\s+late\s+is\s+not\b[^.;!?]{0,20}|"
        r"\b(?:must|has\s+to|have\s+to|needs?\s+to|should)\s+(?:begin|start)\s+(?:inside|within|in|during)\s+"
        r"(?:the|its|their|that)\s+(?:\w+\s+)?(?:window|slot|time)\b",
        re.IGNORECASE,
    ),
]


def without_restatements(clause: str) -> str | None:
    """The clause with what it restates of the default plan taken out, or None when it restates nothing."""
    rest, found = clause, False
    for pattern in _RESTATEMENTS:
        rest, count = pattern.subn(" ", rest)
        found = found or count > 0
    return rest if found else None
