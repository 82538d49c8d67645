"""Length limits and vehicle capacity: "no day longer than 250 km", "each vehicle can drive at most 75",
"I can't do more than 40 (distance) in one day", "allow 300 km per day", "capacity 20 each",
"each holds 15 pallets", "The capacity of each robot: 35".

A limit is a route-length limit only when its sentence is about distance (drive, long, km, route, day),
not load, time or stop counts; units are converted to kilometres when the metric is great-circle.
"""

from __future__ import annotations

import re

from app.interpret.clauses import rule_sentences, sentence_around
from app.interpret.facts import Facts, Prose
from app.interpret.labels import LOAD_UNIT
from app.interpret.places import PlaceBook
from app.interpret.scale import to_units
from app.interpret.units import DISTANCE_UNIT, duration_minutes, km_factor
from app.interpret.units import DURATION as DURATION_WORDS

N = r"(?P<n>\d+(?:\.\d+)?)"
U = rf"\s*(?P<unit>{DISTANCE_UNIT})?"
SUBJECT = (
    r"(?:day|route|trip|tour|vehicle|van|truck|robot|loop|driver|car|drone|technician|tech|courier|bike|sortie|boat|"
    r"ship|vessel|flight|"
    r"journey|circuit|shift|hike|walk|ride|drive|round|one)s?(?:['’]s?\s+(?:hike|walk|ride|drive|driving|route|"
    r"trip|tour|journey|loop|round|distance|length|travel))?"
)  # "no day's hike may be longer than 40 km": the possessive names what is limited
_LENGTH = [
    re.compile(
        rf"\b(?:no|not\s+a)\s+(?:single\s+|1\s+)?(?:(?!more\b|longer\b)[a-z]+\s+)?{SUBJECT}\s+(?:may|can|should|must|is\s+allowed\s+to|"
        rf"allowed\s+to|is\s+to|will)?\s*(?:be\s+|go\s+|run\s+|exceed\s+)?(?:longer|more|further|farther|"
        rf"over)\s*(?:than)?\s*{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b{SUBJECT}\s+(?:may|can|should|must|is\s+allowed\s+to|are\s+allowed\s+to|ca|wo)?\s*(?:not|n't|'t|never)\s+"
        rf"(?:be\s+)?(?:longer|more|further|exceed)\s*(?:than)?\s*{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:(?:can|may|could|should|must)\s+(?:only\s+)?(?:drive|travel|go|walk|ride|cover|do|fly|run)|"
        rf"(?:can'?t|cannot|can\s+not|won'?t|shouldn'?t|mustn'?t|never|(?:don'?t|do\s+not)\s+want\s+to)\s+"
        rf"(?:drive|travel|go|walk|ride|cover|do|fly|run))\s+(?:a\s+total\s+of\s+)?"
        rf"(?:at\s+most|up\s+to|no\s+more\s+than|more\s+than|over|beyond|"
        rf"a\s+maximum\s+of)?\s*{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:at\s+most|up\s+to|no\s+more\s+than|not\s+more\s+than|a\s+maximum\s+of|max(?:imum)?|"
        rf"limit(?:ed)?\s+(?:of|to)|capped\s+at|<=|≤)\s*{N}{U}\s*(?:\(?distance\)?\s*|distance\s+units?\s*|"
        rf"units?\s*(?:of\s+distance)?\s*)?(?:long|in\s+(?:total|length|distance)|per\s+(?:day|route|trip|"
        rf"vehicle|van|truck|robot|tour|loop)|each\s+day|a\s+day|in\s+(?:1|a|one)\s+day|per\s+\w+|/\s*(?:day|route|trip|"
        rf"vehicle|van|truck|tour))",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:max(?:imum)?|limit|max\.)\s*(?:{SUBJECT}|daily)?\s*(?:length|distance|range)\s*"
        rf"(?:per\s+\w+\s*)?(?:of|is|=|:)?\s*{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:range|battery(?:\s+range)?|autonomy)(?:[ _]+limit)?\s*(?:of|is|=|:)?\s*(?:only\s+)?{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(  # "the Euclidean length of each tour, including the legs ..., is at most L = 50"
        rf"\b(?:length|distance)\s+of\s+(?:each|every|any|a)\s+(?:single\s+)?{SUBJECT}\b[^.;]{{0,80}}?"
        rf"(?:at\s+most|no\s+more\s+than|not\s+more\s+than|<=|≤|below|under|may\s+not\s+exceed|must\s+not\s+exceed)\s*"
        rf"(?:[A-Za-z]\w{{0,2}}\s*=\s*)?{N}{U}",
        re.IGNORECASE,
    ),
    re.compile(  # "a patrol can't be longer than 100 km", "no single day may exceed 650 km": any noun, with a unit
        rf"\b(?:a|an|the|each|every|any|no)\s+(?:single\s+)?[a-z]+\s+(?:can'?t|cannot|may\s+not|must\s+not|mustn'?t|"
        rf"should\s+not|shouldn'?t|may|can|must|should|is\s+allowed\s+to)?\s*(?:be\s+)?(?:longer|more|further|exceed)\s*"
        rf"(?:than\s*)?{N}\s*(?P<unit>{DISTANCE_UNIT})\b",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:allow(?:ing)?|permit(?:ting)?|raise\s+(?:the\s+limit\s+)?to|increase\s+(?:it\s+|the\s+limit\s+)?"
        rf"to|make\s+it|limit\s+(?:is\s+)?(?:now\s+)?)\s*(?:up\s+to\s+)?{N}{U}\s*(?:per|a|each|every|/)\s*"
        rf"(?:day|route|trip|vehicle|tour|loop)",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b{SUBJECT}\s+(?:can|may|must|should)\s+(?:be\s+)?(?:at\s+most|up\s+to|no\s+more\s+than|"
        rf"a\s+maximum\s+of)\s*{N}{U}\s*(?:long|in\s+length)?",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:each|every|any)\s+{SUBJECT}\s+(?:at\s+most|up\s+to|no\s+more\s+than|max(?:imum)?)\s*{N}{U}",
        re.IGNORECASE,
    ),
]
_LENGTH.append(
    re.compile(
        rf"\b{SUBJECT}\s+(?:are|is)\s+(?:limited|capped|restricted)\s+to\s+(?:at\s+most\s+)?{N}{U}", re.IGNORECASE
    )
)
_LENGTH.append(
    re.compile(
        rf"\b(?:daily|per[- ]day|route|trip|tour|driving|travel)\s+(?:distance\s+|length\s+)?"
        rf"(?:limit|cap|maximum|max|budget)\s*(?:is|of|=|:)?\s*{N}{U}",
        re.IGNORECASE,
    )
)
_NOT_A_LENGTH_UNIT = r"(?!\s*(?:min|minutes|hours?|h|stops?|parcels|boxes|crates|pallets|kg)\b)"
_LENGTH += [  # "Keep each trip within 131.", "every route must stay under 90 km"
    re.compile(
        rf"\b(?:keep|hold)\s+(?:each|every|all|any|the)\s+(?:single\s+)?{SUBJECT}\s+(?:with)?(?:in|under|below|to)\s+"
        rf"(?:at\s+most\s+)?{N}{U}{_NOT_A_LENGTH_UNIT}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:each|every|all|any)\s+{SUBJECT}\s+(?:must|should|has\s+to|have\s+to|needs?\s+to)\s+(?:stay|remain|be|keep)"
        rf"\s+(?:with)?(?:in|under|below)\s+{N}{U}{_NOT_A_LENGTH_UNIT}",
        re.IGNORECASE,
    ),
]
_LENGTH.append(  # "must be back at HUB within 75 units": a distance to be back within is a route's limit
    re.compile(rf"\bback\s+(?:at|to|in|home)\s+(?:the\s+)?[\w' -]{{0,30}}?\s*within\s+{N}{U}", re.IGNORECASE)
)
_LENGTH.append(  # "one battery is good for 90 m of flying": what one charge is good for is a route's limit
    re.compile(
        rf"\b(?:battery|charge|tank|fill)\s+(?:is\s+|lasts\s+)?(?:good|enough)\s+for\s+(?:about\s+)?{N}{U}",
        re.IGNORECASE,
    )
)
_LENGTH.append(  # "the van only does 60 km on a full charge": a range per charge or tank is a route's limit
    re.compile(
        rf"\b(?:does|do|goes|go|covers?|manages?|runs?|drives?|lasts?|gets?|has\s+a\s+range\s+of)\s+(?:only\s+)?"
        rf"(?:about\s+|around\s+)?{N}{U}\s+(?:on|per|with|from)\s+(?:a|one|each|every)\s+(?:full\s+)?"
        rf"(?:charge|tank|battery|fill)",
        re.IGNORECASE,
    )
)
_LENGTH.append(
    re.compile(
        rf"\b(?:at\s+most|up\s+to|no\s+more\s+than|not\s+more\s+than|a\s+maximum\s+of|max(?:imum)?|under|below|"
        rf"within)\s*{N}\s*(?P<unit>km|kilomet(?:er|re)s?|kms|miles?|mi)\b",
        re.IGNORECASE,
    )
)
_NOT_DISTANCE = re.compile(
    r"\b(?:capacit\w*|carr(?:y|ies)|holds?|load|pallets?|boxes|parcels|packages|items|stops?|customers?|cities|"
    r"visits?|calls?|jobs?|minutes?|mins?|hours?|hrs?|kg|tons?|units\s+of\s+(?:goods|load)|demand|weight|"
    r"o'?clock|orders?|deliveries)\b",
    re.IGNORECASE,
)
_LENGTH_FOLLOWER = re.compile(
    r"long|in|per|each|every|a|an|on|for|and|or|the|of|to|when|if|but|please|total|daily|overall|at|with|by|"
    r"from|max|maximum|tops|units?|distance|length|away|far|is|are|so|then|while|whereas|as|that|which|"
    r"altogether|combined|round|there|back|driving|travel\w*",
    re.IGNORECASE,
)  # words that may follow a length limit's number; any other word names what the number counts
_DISTANCE_WORDS = re.compile(
    r"\b(?:drive|driving|travel\w*|distance|long|length|km|kilomet\w+|miles?|metres?|meters?|range|route|day|"
    r"trip|tour|walk\w*|ride|cover|far|further|farther|loop|units?)\b",
    re.IGNORECASE,
)
_TRAVEL = r"(?:of\s+)?(?:walking|driving|flying|riding|cycling|travel(?:l?ing)?|travel\s+time|time\s+on\s+the\s+road)"
_DURATION_LIMIT = [
    re.compile(
        rf"\b{SUBJECT}\s+(?:may|can|should|must|is\s+allowed\s+to)\s+(?:only\s+)?(?:take|last)\s+(?:at\s+most|up\s+to|"
        rf"no\s+more\s+than|a\s+maximum\s+of|max(?:imum)?)\s*(?P<d>{DURATION_WORDS})(?:\s+{_TRAVEL})?",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\bno\s+{SUBJECT}\s+(?:may\s+|should\s+|can\s+|must\s+)?(?:takes?|lasts?|be)\s+(?:longer|more)\s+than\s+"
        rf"(?P<d>{DURATION_WORDS})",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:at\s+most|no\s+more\s+than|max(?:imum)?|up\s+to)\s+(?P<d>{DURATION_WORDS})\s+{_TRAVEL}\s+(?:per|a|each|in\s+any)\s+"
        rf"{SUBJECT}",
        re.IGNORECASE,
    ),
]  # "a round may take at most 30 minutes of walking": a length limit once the speed is known
_REMOVE_LIMIT = re.compile(
    r"\b(?:no|without\s+(?:a|the|any))\s+(?:length\s+|distance\s+|daily\s+)?limit\b|\b(?:remove|drop|lift|forget|"
    r"ignore)\s+(?:the\s+)?(?:length\s+|distance\s+|daily\s+|km\s+)?(?:limit|cap|restriction|maximum)",
    re.IGNORECASE,
)
_CAPACITY = [
    re.compile(
        rf"\b(?:capacit(?:y|ies)|payload)(?:[ _]+(?:in[ _]+)?{LOAD_UNIT}(?=\s*[:=]))?\s*"
        rf"(?:(?:of|per|for)\s+(?:(?:each|every|a|the|one)\s+)?[A-Za-z]+\s*)?(?:is|are|=|:|of|equals|at)?\s*"
        rf"(?:only\s+|up\s+to\s+|of\s+)?{N}",
        re.IGNORECASE,
    ),
    re.compile(
        rf"\b(?:holds?|carr(?:y|ies)|fits?|takes?|load(?:s)?\s+(?:of|up\s+to)|can\s+(?:carry|hold|take|load|fit)|"
        rf"could\s+(?:carry|hold|take)|room\s+for|space\s+for)\s+(?:up\s+to\s+|at\s+most\s+|a\s+maximum\s+of\s+|"
        rf"max(?:imum)?\s+|only\s+|no\s+more\s+than\s+)?{N}\s*(?:units?|pallets?|boxes|parcels?|packages?|"
        rf"items?|crates?|cases?|bags?|kg|tons?|pieces|orders?|m3|litres?|liters?|seats?|passengers?|people|"
        rf"each|per|in\s+total|of\s+(?:goods|load|cargo|demand))?",
        re.IGNORECASE,
    ),
    re.compile(
        rf"{N}[\s-]*(?:units?|pallets?|boxes|parcels?|packages?|items?|crates?|cases?|bags?|kg|tons?)?\s*"
        rf"(?:of\s+)?capacity\b",
        re.IGNORECASE,
    ),
    re.compile(rf"\b(?:Q\s*[=:]|cap\s*[=:]|max(?:imum)?\s+load\s*(?:of|is|[=:])?)\s*{N}", re.IGNORECASE),
    re.compile(  # "2 vans tomorrow, 20 boxes max in each": an amount with its bound after it, each vehicle's
        rf"{N}\s*(?:units?|pallets?|boxes|parcels?|packages?|items?|crates?|cases?|bags?|kg|tons?)\s+(?:max(?:imum)?|at\s+most|"
        rf"tops)\s+(?:in|per|for|on)\s+(?:each|every|a|one)\b",
        re.IGNORECASE,
    ),
    re.compile(  # "two lorries, max 8 pallets on each": the bound first, then the amount each vehicle takes
        rf"\b(?:max(?:imum)?\.?|at\s+most|up\s+to|no\s+more\s+than|not\s+more\s+than)\s+{N}\s*{LOAD_UNIT}\s+"
        rf"(?:on|in|per|for|into)\s+(?:each|every|one|any)\b(?!\s+(?:stop|customer|client|shop|site|drop))",
        re.IGNORECASE,
    ),
    re.compile(  # "the minibus has 8 seats", "a van with room for 6 places": seats are what a vehicle holds
        rf"\b(?:has|have|with|offers?)\s+(?:room\s+for\s+|space\s+for\s+)?(?:only\s+|just\s+)?{N}\s*"
        rf"(?:passenger\s+|free\s+)?(?:seats|places|spaces|spots)\b",
        re.IGNORECASE,
    ),
    re.compile(  # "2 minibuses, 16 seats each": seats with "each" or "per bus" are one vehicle's
        rf"(?<![\w.]){N}\s*(?:passenger\s+)?(?:seats|places)\s+(?:each|apiece|per\s+(?:bus|minibus|van|vehicle|car|"
        rf"coach|boat|trip|run))\b",
        re.IGNORECASE,
    ),
    re.compile(  # "Two tankers tomorrow, 10,000 L each": an amount each vehicle of the sentence takes
        rf"(?<![\w.]){N}[ \t]*(?:{LOAD_UNIT}|l)[ \t]+(?:each|apiece|per[ \t]+(?:truck|van|vehicle|tanker|"
        rf"lorry|car|bike|trailer|bus|minibus|trip|run|load))\b",
        re.IGNORECASE,
    ),
    re.compile(  # "the trucks are actually 15 pallets, not 12": a vehicle said to be an amount
        rf"\b(?:vehicles?|vans?|trucks?|lorr(?:y|ies)|trailers?|tankers?|minibus(?:es)?)\s+(?:are|is)\s+"
        rf"(?:actually\s+|really\s+|now\s+|only\s+)?{N}\s*(?:units?|pallets?|boxes|parcels?|crates?|cases?|bags?|kg|tons?|"
        rf"tonnes?|litres?|liters?|seats|cages)\b",
        re.IGNORECASE,
    ),
    re.compile(  # "Vans are limited to 13 parcels", "trucks are capped at 800 kg"
        rf"\b(?:vehicles?|vans?|trucks?|lorr(?:y|ies)|cars?|trailers?|tankers?|bikes?|drones?|robots?|buses|minibus(?:es)?)\s+"
        rf"(?:are|is)\s+(?:limited|capped|restricted)\s+(?:to|at)\s+(?:at\s+most\s+)?{N}\s*(?:units?|pallets?|boxes|"
        rf"parcels?|packages?|items?|crates?|cases?|bags?|kg|tons?|tonnes?|litres?|liters?|seats|passengers)\b",
        re.IGNORECASE,
    ),
    re.compile(  # "pallets_per_truck: 14", "kg per van = 800": a key naming what one vehicle takes
        rf"\b[a-z]+[ _]per[ _](?:truck|van|vehicle|lorry|car|bike|trailer)\s*[=:]\s*{N}", re.IGNORECASE
    ),
]
_SAYS_ITS_VEHICLE = (_CAPACITY[0], _CAPACITY[3], _CAPACITY[-1])  # "capacity 20", "Q = 20", "kg per van = 800"
_CARRIER = re.compile(
    r"\b(?:vehicles?|vans?|trucks?|lorry|lorries|robots?|cars?|trailers?|each|every|couriers?|drones?|bikes?|"
    r"capacit\w*|tankers?|minibus(?:es)?|bus(?:es)?|coaches|boats?|ships?|shuttles?|wagons?|carts?|planes?|"
    r"scooters?|motorbikes?|taxis?|ambulances?)\b",
    re.IGNORECASE,
)
_STOP_NEEDS = re.compile(r"\b(?:needs?|wants?|orders?|ordered|gets?|receives?|requires?|demand)\b", re.IGNORECASE)
_CAPACITY_CONTEXT = re.compile(r"\b(?:minutes?|hours?|km|miles?|long|distance|drive|per\s+hour|speed)\b", re.IGNORECASE)


_SUBJECT_BEFORE = re.compile(
    r"(?:^|[.!?;:\n(]\s*|\b(?:and|so|but)\s+)(?:the|our|my|each|every|this|that)\s+(?P<noun>[a-z][a-z-]{2,})\s+"
    r"(?:only\s+|can\s+|could\s+)?$",
    re.IGNORECASE,
)


def _carried_by_a_thing(before: str, book: PlaceBook) -> bool:
    """'The bowser holds 1,000 litres': a thing named by the sentence's subject carries the amount, when the
    subject is no place ("the bakery takes 5 crates" is what a stop receives)."""
    match = _SUBJECT_BEFORE.search(before[-60:])
    if match is None:
        return False
    noun = match.group("noun").lower()
    return not any(noun in name.lower().split() for name, _ in book.names())


_ROUTE_NOUN = re.compile(rf"\b{SUBJECT}\b", re.IGNORECASE)
_BOUND = re.compile(
    r"\b(?:under|below|at\s+most|up\s+to|no\s+more\s+than|not\s+more\s+than|maxim(?:um|al)|max|the\s+most|"
    r"limit(?:ed)?|capped|cap|exceed\w*|longer\s+than|more\s+than|less\s+than|greater\s+than|bigger\s+than|"
    r"within|or\s+less|tops|beyond|"
    r"above)\b",
    re.IGNORECASE,
)
_LENGTH_WORD = re.compile(
    r"\b(?:length|long|distance|km|kilomet\w+|miles?|mi|cover\w*|driv\w*|travel\w*|far|units?)\b", re.IGNORECASE
)
_CLAUSE_NUMBER = re.compile(rf"(?<![\w.]){N}{U}(?!\w|\.\d)")


_COUNTS_ROUTES = re.compile(rf"\s*(?:[a-z]+\s+)?{SUBJECT}\b", re.IGNORECASE)  # "of the 2 cars": a count of vehicles


def _counts_something(after: str) -> bool:
    """'at least 1 village every day': the word after a number names what it counts, so it is no length."""
    following = re.match(r"\s*\(?([A-Za-z']+)", re.sub(r"^\s*\([^)]{0,30}\)", "", after[:50]))
    return bool(following) and not _LENGTH_FOLLOWER.fullmatch(following.group(1))  # type: ignore[union-attr]


def _length_clause(text: str, metric_km: bool, per_unit_km: float | None = None) -> float | None:
    """A length limit said in any order within one sentence: a route noun, a length word, a bound word and
    exactly one number, and nothing about loads, stops or time ("The maximum length of a route is 167",
    "Keep every route under 91 in length", "150 is the most any single route may cover")."""
    for sentence in rule_sentences(text, _NOT_DISTANCE, _ROUTE_NOUN, _LENGTH_WORD, _BOUND):
        numbers = [
            n
            for n in _CLAUSE_NUMBER.finditer(sentence)
            if n.group("unit") or not _COUNTS_ROUTES.match(sentence, n.end())
        ]  # "20 km a day" is a length; "of the 2 cars" counts routes
        numbers = [n for n in numbers if n.group("unit") or not _counts_something(sentence[n.end() :])]
        said = {(float(n.group("n")), (n.group("unit") or "").lower()) for n in numbers}
        if len(said) != 1:  # "does 16 km on one battery ... can't be more than 16 km": one number said twice
            continue
        unit = numbers[0].group("unit")
        if not metric_km:
            return to_units(float(numbers[0].group("n")), unit, per_unit_km)
        factor = km_factor(unit) if unit else None
        return float(numbers[0].group("n")) * (factor or 1.0)
    return None


_VEHICLE = re.compile(
    r"\b(?:vehicles?|vans?|trucks?|lorry|lorries|robots?|cars?|trailers?|couriers?|drones?|bikes?|drivers?)\b",
    re.IGNORECASE,
)
_LOAD_WORD = re.compile(r"\b(?:load\w*|carr(?:y|ies|ying)|hold\w*|take[sn]?|fit\w*|capacit\w*|cargo)\b", re.IGNORECASE)
_NOT_LOAD = re.compile(
    r"\b(?:km|kilomet\w+|miles?|long|length|distance|minutes?|hours?|stops?|visits?)\b", re.IGNORECASE
)


def _capacity_clause(text: str) -> float | None:
    """A capacity said in any order within one sentence: a vehicle, a load word, a bound word and exactly one
    number, and nothing about length, time or stop counts ("No vehicle may load more than 8 crates")."""
    for sentence in rule_sentences(text, _NOT_LOAD, _VEHICLE, _LOAD_WORD, _BOUND):
        numbers = re.findall(r"(?<![\w.])(\d+(?:\.\d+)?)(?!\w|\.\d)", sentence)
        if len(numbers) == 1:
            return float(numbers[0])
    return None


def read_limits(prose: Prose) -> Facts:
    """Max_length (and remove_max_length) and capacity, with a conflict when two capacities are said."""
    text, metric_km, facts = prose.text, prose.metric_km, Facts()
    for pattern in _LENGTH:
        for match in pattern.finditer(text):
            value = float(match.group("n"))
            local = text[max(0, match.start() - 5) : match.end() + 25]
            unit = match.group("unit")
            after = re.sub(r"^\s*\([^)]{0,30}\)", "", text[match.end() : match.end() + 50])  # "70 (plan units)"
            following = re.match(r"\s*\(?([A-Za-z']+)", after)
            if unit is None and following and not _LENGTH_FOLLOWER.fullmatch(following.group(1)):
                continue  # "cannot exceed 12 trays": a number counting something, not a length
            if unit is None and _NOT_DISTANCE.search(local) and not _DISTANCE_WORDS.search(local):
                continue
            factor = km_factor(unit) if metric_km else None
            facts.max_length = value * (factor or 1.0) if metric_km else to_units(value, unit, prose.unit_km)
            break
        if facts.max_length is not None:
            break
    if facts.max_length is None:
        facts.max_length = _length_clause(text, metric_km, prose.unit_km)
    if facts.max_length is None:
        said = next((m for pattern in _DURATION_LIMIT if (m := pattern.search(text))), None)
        facts.max_duration = duration_minutes(said.group("d")) if said else None
    if facts.max_length is None and facts.max_duration is None and _REMOVE_LIMIT.search(text):
        facts.remove_max_length = True
    found: list[float] = []
    for pattern in _CAPACITY:
        for match in pattern.finditer(text):
            after = text[match.end() : match.end() + 14]
            if _CAPACITY_CONTEXT.match(after.strip()) or re.match(r"\s*(?:minutes?|hours?|km|miles?|min)\b", after):
                continue
            sentence = sentence_around(text, match.start(), match.end())
            if pattern not in _SAYS_ITS_VEHICLE and not _CARRIER.search(sentence):
                if not _carried_by_a_thing(text[: match.start()], prose.book):
                    continue  # "holds 12" about something that is no vehicle
            if "each" in match.group(0).lower() and _STOP_NEEDS.search(sentence):
                continue  # "the two shops need 5 boxes each": what stops need, not what a vehicle takes
            found.append(float(match.group("n")))
    if not found and (clause := _capacity_clause(text)) is not None:
        found.append(clause)
    distinct = list(dict.fromkeys(found))
    if distinct:
        facts.capacity = distinct[0]
        if len(distinct) > 1:
            facts.capacity_conflict = (distinct[0], distinct[1])
    return facts
