"""How many routes (days, vehicles, robots, technicians, trips) and whether one may stay empty.

Reads "2 days", "3-day itinerary", "exactly 2 trucks", "at most 4 vans", "up to 2 days", "as many vehicles
as needed", "Number of robots: 8", "a single technician"; the text has already had number words turned into
digits. Two different fixed counts ("3 days" ... "over the 2 days") are reported, not settled silently. A
number and its noun are on one line: "qty 5" ending one line and "Routes end" opening the next are not 5 routes.
"""

from __future__ import annotations

import re

from app.interpret.clauses import sentence_around
from app.interpret.facts import Facts, Prose
from app.interpret.weekdays import named_weekdays

NOUN = (
    r"(?:days?|routes?|tours?|trips?|loops?|rounds?|vehicles?|vans?|trucks?|lorries|lorry|cars?|robots?|drones?|"
    r"drivers?|couriers?|riders?|bikes?|technicians?|techs?|engineers?|salesm[ae]n|salespeople|salespersons?|"
    r"shifts?|agents?|teams?|crews?|nurses?|workers?|buses|bus|boats?|ships?|planes?|tours?|circuits?|"
    r"employees?|inspectors?|runs?|días?|dias?|jours?|tage?n?|giorni|giorno|vehículos?|véhicules?|fahrzeuge?|"
    r"camiones|camions?|lkws?|robots?|flights?|sorties|minibus(?:es)?|tankers?|coaches|minivans?|ambulances?|"
    r"taxis?|scooters?|motorbikes?|cyclists?|volunteers?|guards?|pilots?|paramedics?|patrols?|sweeps?|outings?|excursions?)"
)
_NOT_ADJECTIVE = (
    r"of|for|in|on|at|per|to|from|and|or|with|a|an|the|each|every|more|than|km|kms|miles?|units?|stops?|"
    r"customers?|clients?|places?|visits?|jobs?|cities|city|towns?|villages?|sites?|shops?|stores?|calls?|"
    r"deliver(?:y|ies)|hours?|minutes?|mins?|kg|tons?|boxes|crates|pallets|parcels|items|people|persons?|nights?|"
    r"weeks?|months?|years?|times?"
)  # words that end a count's description: "3 stops a day" counts stops, not days
_FIXED = re.compile(
    rf"(?<![\w.:,;/-])(?P<n>\d+)(?![.,:;]\d)[ \t-]*(?:(?:separate|different|identical|delivery|service|whole|"
    rf"full|working|work|more|other|of\s+(?:the\s+|my\s+|our\s+)?|available\s+|)[ \t]*)?"
    rf"(?:(?!(?:{NOUN}|{_NOT_ADJECTIVE})\b)[a-z]+[ \t-]+){{0,2}}?"
    rf"(?P<noun>{NOUN})\b",
    re.IGNORECASE,
)  # "3 volunteer drivers", "2 refrigerated vans": a word or two may describe what is counted
_KEYED = re.compile(
    rf"\b(?:number\s+of\s+)?(?P<noun>{NOUN})\s*(?:count|number|available|in\s+use)?\s*[:=]\s*(?P<n>\d+)\b",
    re.IGNORECASE,
)
_UPPER = re.compile(
    rf"\b(?:up\s+to|at\s+most|no\s+more\s+than|not\s+more\s+than|a\s+maximum\s+of|maximum\s+of|max(?:imum)?\.?|"
    rf"as\s+many\s+as|within|over\s+up\s+to|fewer\s+than|less\s+than|<=|≤)\s*(?P<n>\d+)\s*(?P<noun>{NOUN})\b",
    re.IGNORECASE,
)
_UPPER_AFTER = re.compile(
    rf"(?<![\w.:,;/-])(?P<n>\d+)\s*(?P<noun>{NOUN})\s+(?:at\s+(?:the\s+)?most|max(?:imum)?\b|tops\b|or\s+(?:fewer|less))",
    re.IGNORECASE,
)  # "I only have time for 3 rounds at most"
_UPPER_KEYED = re.compile(
    rf"\b(?:max(?:imum)?\.?\s+(?:number\s+of\s+)?(?P<noun>{NOUN})|(?P<noun2>{NOUN})\s+(?:max(?:imum)?|"
    rf"at\s+most|limit))\s*[:=]\s*(?P<n>\d+)\b",
    re.IGNORECASE,
)  # "max flights: 4", "vans max: 3"; "trucks available: 3" is a count (_KEYED), whose use "not every truck
# has to be used" may loosen
_FREE = re.compile(
    rf"\bas\s+many\s+(?:{NOUN}\s+)?as\s+(?:you\s+|we\s+|I\s+)?(?:need(?:ed)?|necessary|required|needed|"
    rf"want(?:ed)?|like|it\s+takes|possible)|"
    rf"\b(?<!\bon\s)(?<!\bin\s)(?<!\bfor\s)(?<!\bof\s)(?:any|unlimited|an\s+unlimited)\s+(?:number\s+of\s+)?{NOUN}\b|"
    rf"\b(?:unlimited|plenty\s+of)\s+{NOUN}|\bfleet\s+size\s+is\s+free|\bhowever\s+many\s+{NOUN}|"
    rf"\b(?:we\s+have|there\s+are|got)\s+(?:enough|plenty(?:\s+of)?|lots\s+of)\s+{NOUN}|\bhow\s+many\s+{NOUN}\s+"
    rf"(?:do\s+)?(?:we|i|you)\s+(?:need|should\s+(?:use|send))",
    re.IGNORECASE,
)
_ONE = re.compile(
    r"\b(?:(?:a|an)\s+(?:single\s+)?(?:delivery\s+|service\s+)?(?P<vehicle>vehicle|van|truck|car|robot|drone|driver|"
    r"courier|rider|technician|tech|salesman|bike)|(?:one|single|1|only\s+one|just\s+one|there\s+is\s+one)\s+"
    r"(?:single\s+)?(?:delivery\s+|service\s+)?(?P<noun>vehicles?|van|truck|car|robot|drone|driver|courier|rider|"
    r"technician|tech|salesman|day|route|tour|trip|loop|bike))\b(?!\s+(?:from|of|per|can|may|must|should|is|has|"
    r"takes?|carr(?:y|ies)|holds?|fits?|loads?))",
    re.IGNORECASE,
)
_ONE_TAKES = re.compile(r"\s+(?:can\s+|could\s+)?(?:takes?|carr(?:y|ies)|holds?|fits?|loads?)\b", re.IGNORECASE)
_TWO_OF_US = re.compile(
    r"\b(?:we\s+both|both\s+of\s+us|the\s+two\s+of\s+us|(?:me|i)\s+and\s+(?:my\s+)?[a-z]+\s+(?:are|r|will|both))\b",
    re.IGNORECASE,
)  # "me and jake r putting up posters ... we both start at school": two people, two routes
_EMPTY_OK = re.compile(
    r"\bempty\s+(?:day|route|trip|van|truck|vehicle)s?\s+(?:is|are)?\s*(?:allowed|fine|ok|okay|acceptable|permitted)|"
    r"\b(?:may|can|could|is\s+allowed\s+to|are\s+allowed\s+to)\s+(?:be\s+|stay\s+|remain\s+)?(?:empty|unused|idle|"
    r"free\b(?!\s+(?:of|from|for|to))|off\b|a\s+(?:free\s+)?day\s+off)|"
    r"\b(?:don'?t|do\s+not|doesn'?t|does\s+not|needn'?t)\s+(?:have|need)\s+to\s+(?:use|be\s+used|visit)|"
    r"\bnot\s+(?:every|all|each)\s+\w+\s+(?:has|have|needs?|must)\s+to\s+be\s+used|"
    r"\bif\s+(?:it\s+)?(?:is\s+|works\s+out\s+|turns\s+out\s+|comes\s+out\s+)?(?:\w+\s+)?(?:shorter|better|"
    r"cheaper|quicker)\s+to\s+do\s+(?:everything|the\s+lot|it\s+all|them\s+all|all\s+of\s+(?:it|them))\s+"
    r"(?:in|on)\s+(?:1\b|one\b|a\s+single\b|day\s*\d)|"
    r"\bunused\s+\w+\s+(?:is|are)\s+(?:fine|ok|allowed)|\b(?:leave|keep)\s+\w+\s+(?:unused|idle|empty)\b|"
    r"\ban?\s+empty\s+(?:day|route)\s+is\s+allowed|"
    r"\b(?:stay|staying|remain|rest|resting)\s+(?:at\s+)?(?:home|in)\s+(?:on|for)\s+(?:a|one|1|some|any|either|"
    r"(?:one|1|a)\s+or\s+(?:two|2))\s+(?:\w+\s+)?(?:of\s+(?:those|these|the|them)\s+)?(?:days?|them)\b|"
    r"\b(?:skip|take)\s+(?:a|one|1)\s+(?:day|route)\s+(?:off\s+)?(?:if|is|would\s+be|that'?s)\b",
    re.IGNORECASE,
)  # "if it works out better to stay at home on one or two of those days that is quite all right"
_EMPTY_NOT_OK = re.compile(
    r"\bat\s+least\s+(?:1|one)\s+(?:stop|city|place|customer|visit|call|site|village|town|sight|job|"
    r"delivery|location|node)|\b(?:no|none\s+of\s+the)\s+(?:day|route|van|truck|vehicle|robot)s?\s+(?:may|can|should|"
    r"must)\s+(?:be|stay)\s+empty|\b(?:all|every|each|2|both)\s+(?:of\s+the\s+)?\w+\s+(?:must|should|have\s+to|has\s+to|"
    r"need\s+to|get|are)\s+(?:be\s+)?used|\bmust\s+(?:each\s+)?(?:do|visit|serve)\s+at\s+least|"
    r"\b(?:at\s+least|minimum(?:\s+of)?|min\.?)\s+(?:1|one)\s+(?:\w+\s+)?(?:per|a|each|every)\s+(?:day|route|van|"
    r"vehicle|trip|driver|truck)|\b(?:each|every|per)\s+(?:day|route|van|vehicle|trip|driver|truck)\s+(?:\w+\s+)?"
    r"at\s+least\s+(?:1|one)\b",
    re.IGNORECASE,
)  # "at least one per day", "each day at least one", "minimum one town per day"


_UNAVAILABLE = re.compile(
    r"\s*(?:are\s+|is\s+|will\s+be\s+)?(?:on\s+holiday|on\s+vacation|on\s+leave|off\s+sick|off\s+work|away|"
    r"unavailable|not\s+available|sick|absent|out\s+of\s+service|in\s+(?:the\s+)?(?:shop|repair|garage)|broken)\b",
    re.IGNORECASE,
)
_NEGATED = re.compile(r"(?:\bno\b|\bnot\b|n't\b|\bnever\b|\bnone\b)[^.;\n]{0,25}$", re.IGNORECASE)


_NO_SPLIT = re.compile(
    r"\b(?:don'?t|do\s+not|never|not|can'?t|cannot|must\s*n[o']t|shouldn'?t|no)\s+(?:be\s+)?split", re.IGNORECASE
)
_RELOADS = re.compile(
    r"\b(?:(?:back|return\w*|come\s+back|go\s+back|head\s+back)\s+(?:\w+\s+){0,4}?to\s+(?:re-?load|load\s+(?:up\s+)?"
    r"again|refill|restock|pick\s+up\s+more)|re-?load(?:s|ing)?\s+(?:and|then)\s+(?:go|head|set)\w*\s+(?:out\s+)?"
    r"again|(?:several|multiple|many|more\s+than\s+one)\s+(?:runs|trips|tours|loops|rounds)|"
    r"(?:runs|trips|tours|loops|rounds)\s+as\s+(?:often|many\s+times)\s+as\s+(?:needed|necessary|required))\b",
    re.IGNORECASE,
)  # "it may have to come back to the farm to reload", "it can do several runs"


SUPERSEDED_BEFORE = re.compile(
    r"\b(?:originally|at\s+first|previously|initially|earlier|(?:i|we)\s+(?:had\s+)?(?:said|planned|booked)|"
    r"instead\s+of|rather\s+than|not)\b[^.;!?\n]{0,20}$",
    re.IGNORECASE,
)
_CORRECTED_AFTER = re.compile(r"^[^.;!?\n]{0,25}\b(?:now|instead)\b", re.IGNORECASE)


def _without_superseded(text: str, fixed: list[int], said_at: list[tuple[int, int, int]]) -> list[int]:
    """'originally I said 4 days, but Friday has been cancelled, so it's 3 days now': when the text marks
    the earlier count as replaced, or the later as the new one, only the later count is meant."""
    distinct = {value for value, _, _ in said_at}
    if len(distinct) != 2:
        return fixed
    first, last = said_at[0], said_at[-1]
    if first[0] == last[0]:
        return fixed
    replaced = SUPERSEDED_BEFORE.search(text[max(0, first[1] - 40) : first[1]])
    renewed = _CORRECTED_AFTER.match(text[last[2] : last[2] + 30])
    return [last[0]] if replaced or renewed else fixed


def read_fleet(prose: Prose) -> Facts:
    """Count, max_count, free_count, empty_allowed and count_conflict; a count of named weekdays ("deliveries
    Monday and Tuesday") when no count is said."""
    text, facts = prose.text, Facts()
    fixed: list[int] = []
    said_at: list[tuple[int, int, int]] = []  # (count, start, end): where each was said
    upper_spans: list[tuple[int, int]] = []
    for match in [*_UPPER.finditer(text), *_UPPER_AFTER.finditer(text), *_UPPER_KEYED.finditer(text)]:
        facts.max_count = int(match.group("n"))
        upper_spans.append(match.span())
    reloads = bool(_RELOADS.search(text))
    if _FREE.search(text) or reloads:
        facts.free_count = True  # one van that goes back to reload: as many trips (routes) as it needs
    for pattern in (_FIXED, _KEYED):
        for match in pattern.finditer(text):
            if any(s <= match.start() < e for s, e in upper_spans):
                continue
            before = text[max(0, match.start() - 12) : match.start()].lower()
            if re.search(r"(?:every|each|per)\s*$", before) or re.search(r"\bday\s*$|\bdays?\s+of\s*$", before):
                continue
            if re.search(r"\b(?:about|around|roughly|approximately|approx\.?|some|nearly|almost|~)\s*$", before):
                continue  # "we have about 12 days": how long the trip is, not how many routes
            if re.search(
                r"\b(?:those|these|the\s+(?:other|last|first|remaining|next|following)|both\s+of\s+the)\s*$", before
            ):
                continue  # "Friday and Saturday ... so those two days": some of the routes, not their count
            if re.match(
                r"\s*(?:or|to|-)\s*\d+\s+of\s+(?:those|these|them)\b|\s+of\s+(?:those|these)\b", text[match.end("n") :]
            ):
                continue  # "one or two of those days": some of the days already counted
            if _UNAVAILABLE.match(text, match.end()):
                continue  # "3 drivers on holiday": a count of what is not there
            if _NO_SPLIT.search(sentence_around(text, match.start(), match.end())):
                continue  # "don't split an order over 2 trips": no count of routes
            if reloads and int(match.group("n")) == 1:
                continue  # "one truck ... it can do several runs": the runs are the routes
            value = int(match.group("n"))
            singular = not match.group("noun").lower().endswith("s")
            if value == 1 and singular and re.search(r"\b(?:by|in|per|on|a|within|exactly|only)\s*$", before):
                continue
            if value == 1 and singular and _ONE_TAKES.match(text, match.end()):
                continue  # "one van take maximum 40 crates": what a van carries, not how many there are
            if 1 <= value <= 500:
                fixed.append(value)
                said_at.append((value, match.start(), match.end()))
    if not fixed and facts.max_count is None and not facts.free_count and _TWO_OF_US.search(text):
        fixed.append(2)
    if not fixed and facts.max_count is None and not facts.free_count:
        one = _ONE.search(text)
        if one:
            fixed.append(1)
    fixed = _without_superseded(text, fixed, said_at)
    distinct = list(dict.fromkeys(fixed))
    if len(distinct) > 1 or facts.max_count is not None:
        distinct = [v for v in distinct if v != 1] if any(v > 1 for v in distinct) else distinct
        if facts.max_count is not None:
            distinct = [v for v in distinct if v >= facts.max_count]
    if distinct:
        facts.count = distinct[0]
        if len(distinct) > 1:
            facts.count_conflict = (distinct[0], distinct[1])
    if facts.max_count is not None and facts.count is not None and facts.count == facts.max_count:
        facts.count = None
    allowed = [m for m in _EMPTY_OK.finditer(text) if not _NEGATED.search(text[max(0, m.start() - 30) : m.start()])]
    if allowed:
        facts.empty_allowed = True
    elif _EMPTY_NOT_OK.search(text) or _EMPTY_OK.search(text):
        facts.empty_allowed = False
    days = len(named_weekdays(prose.raw))
    if days >= 2 and facts.count is None and facts.max_count is None and not facts.free_count:
        facts.count = days  # "deliveries Monday and Tuesday": one route a named day, in week order
    return facts
