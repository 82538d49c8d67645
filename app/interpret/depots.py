"""Where routes start and end: one depot ("leave from the Warehouse", "out of Camp", "based in Paris"), a
different base per day or robot ("day 1 at hotel H1", "Robot 0 starts and ends at depot city 0"), an open
end ("no need to come back", "fly out of Barcelona"), a path ("drive from A to B, visiting X and Y") and
renames ("the depot is called Depot").

Cues are read from the words right before (and after) each mention of a known place, so "from Depot and
back to Depot" and "I leave H1 in the morning" both name the depot without a fixed sentence shape.
"""

from __future__ import annotations

import re

from app.interpret.facts import Facts, Prose
from app.interpret.mentions import Mention, find_mentions
from app.interpret.places import Place, PlaceBook

_THE = (
    r"\s*(?:the\s+|my\s+|our\s+|its\s+|his\s+|her\s+|their\s+|your\s+|hotel\s+|depot\s+)?(?:(?-i:[A-Z])[\w'’-]*\s+)?(?:[a-z][\w'’]*(?:\s+[a-z][\w'’]*)?\s*\(\s*(?:the\s+|i\.?e\.?\s+|"
    r"aka\s+)?)?$"
)  # "start at my halls (Fenwick Hall)": the name in brackets after a description is the place; "from the
# Pathology Lab" names the place Lab
_START_AND_END = re.compile(
    r"(?:\b(?:start|begin)\w*\s*(?:and|/|&|\+|n|'n')\s*(?:end|finish|return|come\s+back)\w*|\bround\s*trip\s+from|"
    r"\b(?:a\s+)?loop\s+from|\bfrom\s+and\s+back\s+to)(?:\s+|\s*(?=[:=]))(?:at|in|from|to|is|are|=|:)?" + _THE,
    re.IGNORECASE,
)
_FLY_OUT = re.compile(
    r"\b(?:fly|flying|flight)\s+(?:home\s+)?(?:out|home)\s+(?:(?:leaves|departs|goes|is)\s+)?(?:of|from)" + _THE,
    re.IGNORECASE,
)  # "fly home from Rome", "our flight home leaves from Milan"
_START = re.compile(
    r"(?:\b(?:start(?:s|ing|ed)?|begin(?:s|ning)?|depart(?:s|ing)?|leav(?:e|es|ing)|set(?:s|ting)?\s+(?:off|out)|"
    r"head(?:s|ing)?\s+out|(?:fly|flying|flies)\s+in(?:to|\s+to|\s+at)?|arriv(?:e|ing)\s+in|land(?:ing)?\s+in|"
    r"meet(?:s|ing)?(?:\s+up)?|gather(?:s|ing)?|assembl(?:e|es|ing))\s*"
    r"(?:from|at|in|out\s+of)?|"
    r"\bfrom|\bout\s+of|\b(?:based|stationed|parked|located|living|live|lives|staying|sleeping|stay|sleep|reside|"
    r"residing)\s+(?:at|in|out\s+of)|\bhome\s+is\s+(?:at|in)|"
    r"\b(?:home\s+base|depot|base|hq|starting\s+point|start\s+point|origin|start|launch\s+(?:pad|site|point)|"
    r"(?:start(?:ing)?|depot|home|base|origin)\s+(?:city|town|village|location|place|site|depot|base|address)|"
    r"take-?off\s+(?:point|site)|landing\s+pad)\s*(?:is|=|:)\s*(?:at|in)?|"
    r"\b(?:my|our)\s+(?:base|depot|start)\s+(?:is\s+)?(?:at|in)?)" + _THE,
    re.IGNORECASE,
)
_FINISH = re.compile(
    r"(?:\b(?:will|is\s+going\s+to|'ll)\s+(?:then\s+)?(?:stay|remain|be\s+parked|park)\s+(?:in|at)|"
    r"\b(?:end(?:s|ing)?|finish(?:es|ing)?|terminat\w+|wrap(?:s|ping)?\s+up|(?<!to\s)(?<!also\s)(?<!and\s)"
    r"(?<!then\s)stop(?:s|ping)?)\s+"
    r"(?:(?:the|my|our|their|his|her|today'?s|each|every)\s+(?:day|round|route|tour|trip|shift|walk|run|loop)\s+)?"
    r"(?:at|in|up\s+(?:at|in))|\bfinish(?:es|ing)?\s+(?=(?-i:[A-Z]))|"
    r"\b(?:picks?|picking|collects?|collecting)\s+(?:us|me|them|him|her|everyone|the\s+group)"
    r"(?:\s+up)?\s+(?:at|from|in)|"
    r"\b(?:drop(?:s|ping)?|leav(?:e|es|ing)|hand(?:s|ing)?)\s+(?:the\s+(?:van|car|truck|bike|rental|vehicle|keys|camper|"
    r"motorhome)\s+(?:back\s+)?(?:off\s+)?(?:in|at))|"
    r"\b(?:van|car|rental|camper|motorhome|vehicle|truck)\b[^.;!?\n]{0,40}?\bdrop(?:s|ping)?\s+it\s+off\s+(?:in|at))"
    + _THE,  # "drop the rental off in Naples", "pick up the van in Milan, drop it off in Naples": it ends there
    re.IGNORECASE,
)
_END = re.compile(
    r"(?:\b(?:back|return(?:s|ing)?|come\s+back|comes\s+back|get\s+back|go\s+back|head\s+back|drive\s+back|"
    r"coming\s+back|returns?\s+home)\s*(?:home\s+)?(?:to|at|in|into)?|\bthen\s+(?:back\s+)?to|\band\s+back\s+(?:to|at)|"
    r"\b(?:come|comes|coming|go|goes|going|head|heads|drive|drives|get|gets)\s+home\s+to)" + _THE,
    re.IGNORECASE,
)
_NEGATION = re.compile(
    r"(?:\bno\s+need\s+to|\bdon'?t|\bdo\s+not|\bdoes\s+not|\bdoesn'?t|\bwon'?t|\bnever|\bnot|"
    r"\bneedn'?t|\bwithout)\s+(?:\w+\s+){0,3}$",
    re.IGNORECASE,
)
_AFTER_DEPOT = re.compile(
    r"^\s*(?:\)|\([^)]*\))?\s*(?:is|will\s+be|be|=|:|,)?\s*(?:the|my|our)\s+(?:depot|start(?:ing)?\s+point|base|"
    r"home\s+base|home|hq|origin|warehouse|hub|start)\b",
    re.IGNORECASE,
)
_STARTS_THERE = re.compile(
    r"^\s*(?::\s*)?(?:(?:(?:is|are|sits|lies|stands)\s+)?(?:at|located\s+at)?\s*,?\s*(?:\([^)]*\)|\d[\d\s.,/|;]*\d))?\s*,?\s*(?:"
    r"(?:(?:is|are)\s+)?where\s+(?:we|i|you|they|the\s+\w+|all\s+(?:the\s+)?\w+|every\s+\w+|each\s+\w+|\w+s)\s+"
    r"(?:begin|start|set\s+off|set\s+out|leave|depart)s?\b|"
    r"and\s+(?:(?:every|each|all|the|our|my)\s+)?(?:\w+\s+)?(?:start|begin|leave|depart)s?\s+(?:there|here|from\s+(?:it|there))\b|"
    r"(?:and\s+)?(?:that|this|it)(?:\s+is|['’]s)\s+where\s+(?:the\s+|our\s+|my\s+)?\w+(?:\s+will|['’]ll)?\s+"
    r"(?:start|begin|set\s+off|leave)s?\b)",
    re.IGNORECASE,
)  # after the mention: "HQ is at (2, 3) and every route starts there", "Home: (1, 1) is where we begin"
OPEN = re.compile(
    r"\bno\s+need\s+to\s+(?:come\s+back|return|go\s+back|get\s+back|finish\s+(?:at|in)|end\s+(?:at|in)|be\s+back)|"
    r"\b(?:don'?t|do\s+not|does\s+not|doesn'?t|won'?t|will\s+not|never|not|needn'?t)\s+(?:need\s+to\s+|have\s+to\s+)?"
    r"(?:return|come\s+back|go\s+back|get\s+back|head\s+back)|\b(?:is|are|am)\s+not\s+(?:coming|going|getting|"
    r"heading)\s+back\b|\bone[- ]way\b|\bopen[- ](?:path|route|tour|ended|end)|"
    r"\b(?:end|finish|stop|park)(?:s|es)?\s+(?:up\s+)?(?:anywhere|wherever|at\s+any)|"
    r"\b(?:don'?t|do\s+not|does\s+not|doesn'?t|needn'?t|no\s+need\s+to)\s+(?:need\s+to\s+|have\s+to\s+)?"
    r"(?:bring|take|drive|ride|walk)\s+(?:\w+\s+){0,3}back\b|\bany\s+(?:city|stop|place|location|node)\s+as\s+"
    r"(?:their|its|the)\s+end|\bwithout\s+returning|\bno\s+return\b|\bnot\s+(?:required|necessary)\s+to\s+return|"
    r"\bgo(?:es)?\s+(?:straight\s+|directly\s+)?home\s+from\s+(?:their|the|its|each)\s+(?:last|final)\b|"
    r"\bno\s+(?:coming|going|getting|heading)\s+back\b|\bno\s+return\s+(?:leg|trip|journey)\b|"
    r"\b(?:nobody|no\s+one|none\s+of\s+(?:us|them|the\s+\w+))\s+(?:needs?|has|have)\s+to\s+"
    r"(?:return|come\s+back|go\s+back|get\s+back|head\s+back)|"
    r"\b(?:end|finish|stop|terminate)(?:s|es)?\s+(?:at|with|on)\s+(?:the|their|its|each|every)\s+(?:\w+\s+)?"
    r"(?:last|final)\s+(?:stop|visit|customer|delivery|place|location|call|job)",
    re.IGNORECASE,
)
_REF = re.compile(
    r"\b(?P<noun>day|night|robot|vehicle|van|truck|driver|route|trip|tour|technician|tech|salesman|courier|car)s?"
    r"\s*#?\s*(?P<n>\d+)\b(?P<rest>(?:\s*(?:,|and|&|-|–|to|through)\s*\d+\b)*)(?!\s*[.,]\d)",
    re.IGNORECASE,
)


def _ref_numbers(match: re.Match[str]) -> list[int]:
    """'days 1-3' -> [1, 2, 3]; 'days 1, 2 and 4' -> [1, 2, 4]."""
    numbers = [int(match.group("n"))]
    for sep, value in re.findall(r"\s*(,|and|&|-|–|to|through)\s*(\d+)", match.group("rest") or ""):
        if sep in ("-", "–", "to", "through") and int(value) > numbers[-1]:
            numbers += list(range(numbers[-1] + 1, int(value) + 1))
        else:
            numbers.append(int(value))
    return numbers


_JOIN = re.compile(r"^\s*(?:,|and|&|\+|/|or)\s*(?:the\s+|on\s+(?:the\s+)?)?$", re.IGNORECASE)
_ASSIGNED = re.compile(
    r"\s*(?:\([^)]*\))?\s*(?:(?:must|should|has\s+to|have\s+to|needs?\s+to|will|is|are|goes|go|gets?|belongs?|"
    r"only|always)\s+)*(?:be\s+)?(?:visited|served|done|seen|scheduled|planned|included|handled)?\s*"
    r"(?:on|in|during|for|to)\s*(?:the\s+)?",
    re.IGNORECASE,
)
_RENAME = re.compile(
    r"\b(?:the\s+)?(?P<old>[\w' -]{1,30}?)\s+is\s+(?:called|named|labell?ed|known\s+as)\s+[\"'“]?"
    r"(?P<new>[\w' -]{1,30}?)[\"'”]?(?=[.,;!\n]|$)",
    re.IGNORECASE,
)
_SENTENCE_END = re.compile(r"(?<!\bSt)(?<!\bMt)[.!?](?=\s)|\n|;")
_DESIGNATED = re.compile(r"\b(?:designated|respective|assigned|own|its)\s+(?:depot|base|start)", re.IGNORECASE)
DEPOT_WORDS = re.compile(
    r"\b(?:depot|home|base|hq|headquarters|warehouse|office|dc|camp|plant|hub|garage|yard|start|origin|hotel|"
    r"lodge|inn|hostel|distribution\s+cent(?:er|re)|shop)\b",
    re.IGNORECASE,
)
STRONG_DEPOT_WORDS = re.compile(
    r"\b(?:depot|hq|headquarters|warehouse|dc|hub|distribution\s+cent(?:er|re))\b", re.IGNORECASE
)  # words that name nothing but a base; "shop", "office", "home" may be customers too
_CUE_NAME = re.compile(r"^\s*([A-Za-z][\w'.-]*(?:\s+[A-Z][\w'.-]*){0,2})")


_FROM = re.compile(r"\bfrom" + _THE, re.IGNORECASE)
_FROM_NOT_A_PATH = re.compile(
    r"\b(?:(?:distance|dist|time|times|minutes?|mins?|hours?|km|miles?|far|leg|legs|cost|costs)\s+(?:\w+\s+)?|"
    r"(?:parcels?|packages?|items?|goods|loads?|orders?|shipments?|boxes|crates?|passengers?|deliver\w*|"
    r"carr(?:y|ies|ying)|bring(?:s|ing)?|transport\w*|mov(?:e|es|ing)|ship(?:s|ping)?|tak(?:e|es|ing)|"
    r"send(?:s|ing)?)\b[^.;!?\n]{0,30}\b)from" + _THE,
    re.IGNORECASE,
)  # "the distance from A to B is 7" states a leg, "carry a parcel from A to B" a pickup: neither ends a route
_ROUND_TRIP = re.compile(
    r"\bround[- ]?trip\b|\bclosed\s+(?:loop|tour)\b|\b(?:a|the)\s+(?:loop|tour)\s+from\b", re.IGNORECASE
)
_COORDS = r"(?:\s*[(\[][^)\]\n]{0,40}[)\]])?"
_TO = re.compile(rf"^{_COORDS}\s+(?:all\s+the\s+way\s+)?to\s+(?:the\s+|my\s+|our\s+)?$", re.IGNORECASE)
_NOT_THE_END = re.compile(
    rf"^{_COORDS}\s*(?:(?:is|are|takes?|was|costs?)\b|[=\d]|:\s*\d|,?\s*(?:and\s+|then\s+)?(?:back|return\w*|"
    rf"come\s+back|coming\s+back|home)\b|,?\s*(?:then|first|next|before|after)\b)",
    re.IGNORECASE,
)  # "to B is 7 km" is a leg; "to B and back" comes back; "to B first, then C" goes on


def _path_ends(text: str, mentions: list[Mention]) -> list[Mention]:
    """'from A to B' (and 'drive from the hotel to the airport via X'): B is where the route ends, unless B
    opens a list of stops ('from the depot to A, B and C') or the route comes back ('to B and back')."""
    ends = []
    for index, (first, second) in enumerate(zip(mentions, mentions[1:], strict=False)):
        before = _clause_before(text, first)
        if not _FROM.search(before) or _FROM_NOT_A_PATH.search(before) or first.place is second.place:
            continue
        if not _TO.match(text[first.end : second.start]) or _NOT_THE_END.match(text[second.end : second.end + 40]):
            continue
        later = mentions[index + 2] if index + 2 < len(mentions) else None
        if later is not None and _JOIN.match(text[second.end : later.start]):
            continue  # "from the depot to A, B and C": the stops, not an end
        ends.append(second)
    return ends


def _clause_before(text: str, mention: Mention, limit: int = 60) -> str:
    """The words before a mention, back to the start of its sentence (at most `limit` characters)."""
    window = text[max(0, mention.start - limit) : mention.start]
    cut = list(_SENTENCE_END.finditer(window))
    return window[cut[-1].end() :] if cut else window


def _role_of(text: str, mention: Mention) -> str | None:
    """'start', 'end', 'both' (start and end), 'not_end' (a negated return), or None for this mention."""
    before = _clause_before(text, mention)
    if _START_AND_END.search(before):
        return "both"
    if _FLY_OUT.search(before) or _FINISH.search(before):
        return "finish" if not _NEGATION.search(before) else None
    end = _END.search(before)
    if end:
        return "not_end" if _NEGATION.search(before[: end.start()]) else "end"
    if _START.search(before):
        return "start"
    if _AFTER_DEPOT.match(text[mention.end : mention.end + 40]) or _STARTS_THERE.match(
        text[mention.end : mention.end + 90]
    ):
        return "start"
    return None


def _route_groups(text: str) -> list[tuple[list[int], int, int, int, str]]:
    """Groups of route references ('Day 1 and day 3'): (numbers, first ref, clause start, clause end, noun)."""
    refs = list(_REF.finditer(text))
    groups: list[tuple[list[int], int, int, int, str]] = []
    i = 0
    while i < len(refs):
        numbers = _ref_numbers(refs[i])
        j = i
        while j + 1 < len(refs) and _JOIN.match(text[refs[j].end() : refs[j + 1].start()]):
            j += 1
            numbers += _ref_numbers(refs[j])
        start = refs[j].end()
        stop = refs[j + 1].start() if j + 1 < len(refs) else len(text)
        end_match = _SENTENCE_END.search(text, start)
        if end_match and end_match.start() < stop:
            stop = end_match.start()
        groups.append((numbers, refs[i].start(), start, stop, refs[i].group("noun").lower()))
        i = j + 1
    return groups


def _per_route(text: str, book: PlaceBook, mentions: list[Mention], facts: Facts, path_ends: set[int]) -> None:
    """Bases named per day / robot: 'day 1 based at Hotel Roma', 'Robot 0 starts and ends at depot city 0'."""
    zero_based = {m.group("noun").lower() for m in _REF.finditer(text) if m.group("n") == "0"}
    found: dict[int, tuple[str, str | None]] = {}
    for numbers, ref_start, start, stop, noun in _route_groups(text):
        inside = [m for m in mentions if start <= m.start < stop and not _DAY_AFTER.match(text[m.end : m.end + 40])]
        if not inside:
            continue
        if any(m.end <= ref_start and _ASSIGNED.fullmatch(text[m.end : ref_start]) for m in mentions):
            continue
        clause = text[start : inside[0].start]
        if re.search(r"\b(?:visit|see|must|before|after|include|cover)\b", clause, re.IGNORECASE):
            continue
        if not (
            _BASE_CUE.search(clause)
            or re.fullmatch(
                r"\s*(?:\([^)]*\))?\s*[^\w\s]?\s*(?:again\s+|also\s+|back\s+to\s+)?(?:the\s+)?", clause, re.I
            )
            or (
                re.fullmatch(r"\s*is\s+(?:the\s+)?", clause, re.I)
                and _CORRECTION.search(text, max(0, ref_start - 60), stop)
            )
        ):
            continue  # "Church is day 1 only and Forge ...", "Van 2 has the tail-lift: Builders Yard ...": no base
        if _PUT_ON.match(text, inside[0].end):
            continue  # "Builders Yard has to go on van 2": a stop put on the route, not its base
        base = inside[0].place.label
        end: str | None = base
        departs = re.search(r"\b(?:from|out\s+of|leav(?:e|es|ing))\s+(?:the\s+)?$", clause, re.IGNORECASE)
        for later in inside[1:]:
            finish = later.start in path_ends or _role_of(text, later) in ("end", "finish")
            between = text[inside[0].end : later.start]
            # "ride from home to the Red Lion Inn, sleep there": a day from one base to another
            arrives = _ON_TO.fullmatch(between) or _ARRIVES.fullmatch(between) or _SLEEP_AT.search(between)
            finish = finish or bool(departs and arrives)
            if finish and later.place.label != base:
                end = later.place.label
        # "Saturday night we move to X": X is the next day's base; "Friday night I'm at X" is Friday's
        overnight = bool(_NIGHT_OF.match(clause) and _MOVES.search(clause))
        for n in numbers:
            day = (n + 1 if noun in zero_based else n) + (1 if overnight else 0)
            corrects = _CORRECTION.search(text, max(0, ref_start - 40), stop)
            if day in found and found[day][0] != base and facts.ambiguous_depot is None and not corrects:
                facts.ambiguous_depot = [found[day][0], base]  # two bases said for one day: ask, never pick
            found[day] = (base, end)
    found.update(_bases_named_before_day(text, mentions))
    if found:
        facts.per_route = found


_STRONG_START = re.compile(
    r"\b(?:start(?:s|ing)?|begin(?:s|ning)?|depart(?:s|ing)?|leav(?:e|es|ing)|based|stay(?:s|ing)?|sleep(?:s|ing)?|"
    r"lodg\w*)\s+(?:(?:will\s+be\s+)?(?:at|in|from|out\s+of)\s+)?(?:the\s+|my\s+|our\s+)?$",
    re.IGNORECASE,
)  # a start said outright; "carry a parcel from A" is a pickup's place, not where the day starts
_PUT_ON = re.compile(
    r"\s*(?:has\s+to|must|should|needs?\s+to|is\s+to|will|can\s+only)\s+(?:go|be|ride|travel)\s+(?:on|in|with)\s+",
    re.IGNORECASE,
)
_CORRECTION = re.compile(
    r"\b(?:correction|sorry|actually|instead|not\s+(?:the|at)\b|rather\s+than|change\s+of\s+plans?|i\s+mean|"
    r"(?:the\s+)?other\s+way\s+(?:a)?round|wait,?\s+no|no,?\s+wait)\b",
    re.IGNORECASE,
)  # "oh sorry correction - Wednesday I'm at The Grand as well, not the Plaza": the later base replaces the first
_SLEEP_AT = re.compile(
    r"\b(?:sleep|stay|overnight|spend\s+the\s+night|check(?:ing)?\s+in|end\s+(?:the\s+day\s+)?)\w*\s+(?:in|at)\s+"
    r"(?:the\s+)?(?:[\w&'’]+\s+(?:in|at)\s+(?:the\s+)?)?$",
    re.IGNORECASE,
)  # "Day 1: I leave the Hostal Luna and I sleep in Hostal Sol": the day ends where we sleep
_MOVES = re.compile(
    r"\b(?:mov(?:e|es|ed|ing)|switch\w*|chang\w*|transfer\w*|relocat\w*|check\w*\s+in|go(?:es|ing)?\s+(?:on\s+)?to|"
    r"head\w*\s+to|travel\w*\s+to|drive\w*\s+to|ride\w*\s+to)\b",
    re.IGNORECASE,
)
_NIGHT_OF = re.compile(r"^\s*(?:'s\s+)?(?:night|evening)\b", re.IGNORECASE)
_BASE_CUE = re.compile(
    r"\b(?:based|base|from|out\s+of|start\w*|leav\w*|depart\w*|stay\w*|sleep\w*|hotel|at|in|begin\w*|camp\w*|"
    r"accommodation|depot|hq|yard|hostel|lodge|"
    r"overnight|lodg\w*|nights?|ends?|return\w*|back|home|mov(?:e|es|ed|ing)\s+(?:on\s+)?to|relocat\w*|"
    r"switch\w*\s+to|chang\w*\s+(?:hotels?\s+)?to|transfer\w*\s+to)\b",
    re.IGNORECASE,
)  # what makes the place after "day 1" its base: "day 1 based at X", "Day 2: X", "robot 0 starts at X"
_ON_TO = re.compile(
    r"\s*(?:\([^)]*\)\s*)?(?:[^.;:!?]{0,40}?\b(?:drive|ride|walk|go|head|travel|move|cycle|continue|fly|sail)\w*\s+)?"
    r"(?:on\s+|over\s+|across\s+)?(?:to|towards|into|until|till)\s+(?:the\s+)?",
    re.IGNORECASE,
)  # "from home to the Red Lion Inn", "check out of Hotel Astoria in the morning and drive to Villa Rosa"
_ARRIVES = re.compile(
    r"[^.;:!?]{0,50}?\b(?:reach(?:es|ing)?|arriv(?:e|es|ing)\s+(?:at|in)|gets?\s+to|make\s+it\s+to|"
    r"ends?\s+up\s+(?:at|in))\s+(?:the\s+)?",
    re.IGNORECASE,
)  # "start from Guest House K and in the evening he has to reach Guest House W": the day ends at W
_STAY_BEFORE = re.compile(
    r"\b(?:(?:stay\w*|sleep\w*|based|lodg\w*|overnight|be)\s+(?:in|at)|hotel|nights?\s+(?:at|in)|at|in)\s+(?:the\s+)?$",
    re.IGNORECASE,
)
_DAY_AFTER = re.compile(r"^\s*(?:\([^)]*\))?\s*(?:on|for|during)\s+(?:the\s+)?(?=days?\s*\d)", re.IGNORECASE)


def _bases_named_before_day(text: str, mentions: list[Mention]) -> dict[int, tuple[str, str | None]]:
    """'staying at the Grand Hotel on day 1 and at the Beach Hotel on day 2' (weekdays became days)."""
    found: dict[int, tuple[str, str | None]] = {}
    for m in mentions:
        after = _DAY_AFTER.match(text[m.end : m.end + 40])
        ref = _REF.match(text, m.end + after.end()) if after else None
        if ref and _STAY_BEFORE.search(_clause_before(text, m, 30)):
            for n in _ref_numbers(ref):
                found[n] = (m.place.label, m.place.label)
    return found


_NOT_A_START_NAME = {
    *("the", "a", "my", "our", "each", "every", "there", "here", "once", "dawn", "noon", "midday", "night"),
    *("morning", "evening", "same", "one", "any", "all", "least", "most", "different", "point", "that", "this"),
    *("it", "which", "what", "whichever", "wherever", "where", "first", "last", "random"),
}


def _cue_without_mention(text: str, book: PlaceBook, facts: Facts) -> None:
    """'start at the station' when two places are stations; 'start from Denver' when Denver is unknown."""
    cue = (
        r"\b(?:start|begin|leave|depart)\w*\s+(?:(?:from|at|in)\s+(?:the\s+)?|(?:the|my|our)\s+|(?=(?-i:[A-Z])))|"
        r"\b(?:stay|staying|sleep|sleeping|based|lodging)\s+(?:at|in)\s+(?:the\s+|my\s+|our\s+)?"
    )  # "we stay at the hut" with no hut listed: ask where it is, never take another place for it
    for match in re.finditer(cue, text, re.IGNORECASE):  # "start at school", "I leave the kitchen at t=0"
        name = _CUE_NAME.match(text[match.end() :])
        if name is None:
            continue
        word = re.split(r"\.\s", name.group(1))[0].strip().rstrip(".,")  # "the Service Centre. Each one drives"
        if book.find(word) is not None:
            continue
        if _known_place_follows(text, match.end(), book):
            continue
        pattern = re.compile(rf"\b{re.escape(word)}\b", re.IGNORECASE)
        hits = [p.label for p in book if pattern.search(p.label)]
        if len(hits) >= 2:
            facts.ambiguous_depot = hits
        elif len(hits) == 1:
            facts.start = facts.start or hits[0]
        elif (word[:1].isupper() or re.fullmatch(r"[a-z][a-z'-]{2,}", word)) and word.lower() not in _NOT_A_START_NAME:
            facts.unknown_depot = word  # "we both start at school" with no school listed: ask where, never guess


_BASE_PHRASE = re.compile(
    r"\b(?:(?:always\s+)?(?:from|out\s+of)\s+(?=(?:the|my|our)\s+\w+\s+(?:and|&)\s+back\b)|back\s+(?:to|at|in)\s+|"
    r"return\w*\s+to\s+|(?:start|begin|finish|end)\w*\s+(?:and\s+(?:end|finish)\w*\s+)?(?:at|in|from)\s+)"
    r"(?:the|my|our)\s+(?P<word>[a-z][\w'-]{2,})\b",
    re.IGNORECASE,
)
_NOT_A_BASE = {"start", "same", "beginning", "end", "first", "last", "one", "place", "spot", "point", "route", "day"}
_NOT_A_BASE |= {"road", "car", "van", "truck", "morning", "evening", "afternoon"}


def _known_place_follows(text: str, at: int, book: PlaceBook) -> bool:
    """'start from the company office': a listed place (the office) among the next words after the one at
    `at`, so that word only describes it."""
    following = " ".join(re.findall(r"[\w'’-]+", text[at : at + 60])[:3])
    return any(m.start > 0 for m in find_mentions(following, book))


def unlisted_base(text: str, book: PlaceBook) -> str | None:
    """The base a request's routes go from and back to ("always from the bakery and back to the bakery",
    "back to the yard") when no listed place is, or is named with, that word: then the depot is to be asked
    about, not taken from a place whose name happens to say 'shop'."""
    for match in _BASE_PHRASE.finditer(text):
        word = match.group("word")
        if word.lower() in _NOT_A_BASE or book.find(word) is not None:
            continue
        if re.match(r"\s+(?:[A-Z]|\d)", text[match.end() : match.end() + 3]):
            continue  # "from the depot Hotel", "back to the yard 2": the word says what a named place is
        pattern = re.compile(rf"\b{re.escape(word)}\b", re.IGNORECASE)
        if any(pattern.search(name) for p in book for name in (p.label, *p.aliases)):
            continue
        if _known_place_follows(text, match.start("word"), book):
            continue
        return word
    return None


def depot_fallback(book: PlaceBook) -> Place | None:
    """The one place with a depot role or a depot-like name ('Depot', 'Home', 'HQ'), if exactly one."""
    roles = [p for p in book if p.role == "depot"]
    if len(roles) == 1:
        return roles[0]
    if roles:
        return None
    for words in (STRONG_DEPOT_WORDS, DEPOT_WORDS):  # "Depot" beside "Corner Shop": the depot is the Depot
        named = [p for p in book if any(words.search(name) for name in (p.label, *p.aliases))]
        if named:
            return named[0] if len(named) == 1 else None
    return None


def read_depots(prose: Prose) -> Facts:
    """Start, end, open_end, per_route, renamed and the depot questions."""
    text, book, facts = prose.text, prose.book, Facts()
    for match in _RENAME.finditer(text):
        old, new = match.group("old").strip(), match.group("new").strip()
        known = book.find(old)
        if known is not None and (book.find(new) is None or book.find(new) is known) and known.label != new:
            facts.renamed[book.find(old).label] = new  # type: ignore[union-attr]
    mentions = find_mentions(text, book)
    if OPEN.search(text):
        facts.open_end = True
    starts: list[str] = []
    ends: list[str] = []
    finishes: list[str] = []
    for mention in mentions:
        role = _role_of(text, mention)
        if role in ("start", "both"):
            starts.append(mention.place.label)
        if role in ("end", "both"):
            ends.append(mention.place.label)
        if role == "finish":
            finishes.append(mention.place.label)
    path_ends = [] if ends or _ROUND_TRIP.search(text) else _path_ends(text, mentions)
    finishes = [m.place.label for m in path_ends] + finishes  # a stated "finish at B" wins
    if starts:
        facts.start = starts[0]
    if ends and facts.start is None:
        facts.start = ends[0]
    different = [e for e in finishes if e != facts.start]
    if different:
        facts.end = different[-1]
        facts.open_end = None
    _per_route(text, book, mentions, facts, {m.start for m in path_ends})
    strong = [m.place.label for m in mentions if _STRONG_START.search(_clause_before(text, m, 40))]
    distinct = [label for label in dict.fromkeys(starts) if label in strong]
    if len(distinct) > 1 and facts.per_route is None and facts.ambiguous_depot is None and not _CORRECTION.search(text):
        facts.ambiguous_depot = distinct  # "staying at X ... staying at Y" with no day for each: ask, never pick
    if facts.start is None and facts.per_route is None:
        _cue_without_mention(text, book, facts)
    roles = [p for p in book if p.role == "depot"]
    if facts.per_route is None and len(roles) >= 2 and (_DESIGNATED.search(text) or facts.start is None):
        facts.per_route = {i: (p.label, p.label) for i, p in enumerate(roles, start=1)}
        facts.per_route_open = bool(facts.open_end)
    contiguous = facts.per_route is not None and set(facts.per_route) == set(range(1, len(facts.per_route) + 1))
    if facts.per_route is not None and contiguous and len(set(facts.per_route.values())) == 1:
        only = next(iter(facts.per_route.values()))
        facts.start = facts.start or only[0]
        facts.per_route = None
    return facts
