"""Stops per route: "never more than 3 stops a day", "at most 4 visits per route", "no more than 5 deliveries
per van", "each van can make at most 5 deliveries", "4 stops per day max".

A cap is read only when it counts stops (stops, visits, deliveries, customers, ...) and names what it is per
(a day, route, van, ...): "at most 3 vans", "no more than 5 km per day" and "at most 5 boxes per van" are the
fleet, length and capacity readers' part, and "at most 4 stops" alone says nothing about one route.
"""

from __future__ import annotations

import re

from app.interpret.clauses import rule_sentences
from app.interpret.facts import Facts, Prose

_NOUN = (
    r"(?:stops?|visits?|deliveries|delivery|customers?|calls?|jobs?|drop(?:-?off)?s?|pick-?ups?|clients?|"
    r"appointments?|addresses|address|locations?|places?|cities|city|sites?|shops?|houses?|homes?|towns?|"
    r"villages?|points?|destinations?)"
)
_UNIT = (
    r"(?:day|route|trip|tour|vehicle|van|truck|lorry|robot|loop|driver|car|drone|technician|tech|courier|bike|"
    r"journey|circuit|shift|round|run|salesman|salesperson|rep)s?"
)
_SCOPE = (
    rf"(?:(?:per|a|an|each|every|/)\s*(?:single\s+)?{_UNIT}|(?:in|on|for|during)\s+(?:a|one|1|any|each|every|"
    rf"the\s+same|a\s+single)\s+{_UNIT})\b"
)
PER_ROUTE = re.compile(rf"\s*(?:{_SCOPE}|or\s+(?:less|fewer)\b)", re.IGNORECASE)  # "... stops| a day"
_N = r"(?P<n>\d+)"
_AT_MOST = (
    r"(?:no\s+more\s+than|not\s+more\s+than|at\s+most|up\s+to|a\s+maximum\s+of|maximum\s+of|max(?:imum)?\.?|"
    r"limit(?:ed)?\s+(?:of|to)|capped\s+at|only|<=|≤|"
    r"(?:no|not|never|cannot|[a-z]+n['’]t)\s+(?:[a-z]+\s+){0,3}?(?:more\s+than|over|beyond|exceed(?:ing)?))"
)
_FEWER = r"(?P<fewer>fewer\s+than|less\s+than)"
_EXTRA = r"(?:(?:different|separate|individual|customer|client|delivery)\s+)?"
_CAPS = [
    # "never more than 3 stops a day", "at most 4 visits per route", "fewer than 5 customers per van"
    re.compile(rf"\b(?:{_AT_MOST}|{_FEWER})\s*{_N}\s+{_EXTRA}{_NOUN}\s+{_SCOPE}", re.IGNORECASE),
    # "each van can make at most 5 deliveries", "no day may have more than 3 stops"
    re.compile(
        rf"\b(?:(?P<no>no)|each|every|any|a|one|a\s+single)\s+(?:single\s+)?{_UNIT}\s+(?:[a-z']+\s+){{0,4}}?"
        rf"(?:{_AT_MOST}|{_FEWER}|(?P<more>more\s+than|over))\s*{_N}\s+{_EXTRA}{_NOUN}\b",
        re.IGNORECASE,
    ),
    # "4 stops per day max", "3 stops a day at most", "3 stops or fewer per route"
    re.compile(
        rf"\b{_N}\s+{_EXTRA}{_NOUN}\s+(?:{_SCOPE}\s+(?:at\s+(?:the\s+)?most|max(?:imum)?|tops|or\s+(?:less|fewer)|"
        rf"is\s+the\s+(?:max(?:imum)?|limit))|or\s+(?:less|fewer)\s+{_SCOPE})",
        re.IGNORECASE,
    ),
    # "a maximum of 3 stops per day" is the first; "max stops per route: 4", "stop limit per day of 3"
    re.compile(
        rf"\b(?:max(?:imum)?\s+(?:number\s+of\s+)?{_NOUN}|{_NOUN}\s+(?:limit|cap|maximum))\s+{_SCOPE}\s*"
        rf"(?:is|of|=|:)?\s*{_N}\b",
        re.IGNORECASE,
    ),
]


def read_stop_caps(prose: Prose) -> Facts:
    """Max_stops: the smallest cap stated."""
    text, facts = prose.text, Facts()
    found: list[int] = []
    for pattern in _CAPS:
        for match in pattern.finditer(text):
            groups = match.groupdict()
            if groups.get("more") and not groups.get("no"):
                continue  # "each day more than 3 stops" is a minimum, not a cap
            limit = int(match.group("n")) - (1 if groups.get("fewer") else 0)
            if limit >= 1:
                found.append(limit)
    if not found and (clause := _cap_clause(text)) is not None:
        found.append(clause)
    if found:
        facts.max_stops = min(found)
    return facts


_CAP_HOLDER = re.compile(
    r"\b(?:routes?|days?|trips?|tours?|vehicles?|vans?|trucks?|drivers?|robots?|cars?|couriers?|loops?|shifts?)\b",
    re.IGNORECASE,
)
_CAP_BOUND = re.compile(
    r"\b(?:at\s+(?:the\s+)?most|no\s+more\s+than|not\s+more\s+than|up\s+to|max(?:imum)?|or\s+(?:fewer|less)|"
    r"tops|limit(?:ed)?|cap(?:ped)?|never\s+more\s+than|exceed\w*)\b",
    re.IGNORECASE,
)
_NOT_A_CAP = re.compile(
    r"\b(?:at\s+least|minimum|min\.?|km|miles?|hours?|minutes?|long|length|distance)\b", re.IGNORECASE
)


def _cap_clause(text: str) -> int | None:
    """A stop cap said in any order within a sentence: what holds the stops (a route, day, vehicle), the stop
    noun, a bound word and exactly one number ("Each truck visits 3 stops at most")."""
    for sentence in rule_sentences(text, _NOT_A_CAP, _CAP_HOLDER, _CAP_BOUND):
        numbers = re.findall(rf"(?<![\w.])(\d+)\s+(?:\w+\s+)?{_NOUN}\b", sentence, re.IGNORECASE)
        if len(numbers) != 1 or len(re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\w.])", sentence)) != 1:
            continue
        if int(numbers[0]) >= 1:
            return int(numbers[0])
    return None
