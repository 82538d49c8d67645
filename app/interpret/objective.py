"""What to minimise: total distance (the default), the longest route ("balance the days", "make the longest
day as short as possible", "makespan") or the longest single leg ("bottleneck", "the longest distance
between two consecutive cities").
"""

from __future__ import annotations

import re

_LEG = re.compile(
    r"\b(?:longest|maximum|max|largest|biggest)\s+(?:single\s+)?(?:leg|edge|hop|jump|step|arc|link|stretch|"
    r"distance\s+between\s+(?:any\s+)?(?:2\s+|two\s+)?(?:consecutive|successive|adjacent))|\bbottleneck\b|"
    r"\b(?:min-?max|minimax)\s+(?:leg|edge)",
    re.IGNORECASE,
)
_ROUTE = re.compile(
    r"\bbalanc\w*|\bmakespan\b|\bmin[- ]?max\b|\bminimax\b|\b(?:longest|longer|maximum|max|largest|biggest|"
    r"worst|busiest|heaviest)\s+"
    r"(?:of\s+(?:the\s+|our\s+|my\s+|their\s+|your\s+|all\s+(?:the\s+)?)?(?:\d+\s+|both\s+)?)?(?:single\s+)?(?:[a-zA-Z]+\s+)?(?:day|route|tour|trip|loop|shift|van\s+route|vehicle\s+route|"
    r"robot|vehicle|driver|technician|salesman|round|run|journey|circuit|itinerary|hike|walk|drive|ride|van|truck|"
    r"car|courier|inspector|worker|nurse|engineer|agent|team|crew|one|1(?!\d))s?\b"  # "the longer one" is digits by now
    r"(?!\s+(?:may|can|must|should)\s+be\s+(?:at\s+most|no))"
    r"(?!\s*(?:length|distance|duration)?\s*(?:is|of|=|:)?\s*\d)|"  # "Max route length: 120" is a limit
    r"\bmaximum\s+(?:distance|travel\s+cost|length|cost|time)\s+(?:(?:traveled|travelled|driven|covered|walked|"
    r"done)\s+)?(?:of|among|by|for)?\s*(?:any|all|each|a|one)\b|\b(?:even|fair|equal)\w*\s+(?:split|spread|workload|distribution|days|routes)|"
    r"\bspread\s+(?:the\s+)?(?:work|load|stops)\s+evenly|"
    r"\b(?:the\s+)?last\s+(?:\w+\s+)?(?:van|vehicle|truck|driver|car|crew|team|courier|one|route|tour|trip|robot|"
    r"technician|salesman|person|drone|boat|bus|bike|rider|nurse|engineer|plane|ship|walker|[a-z]+er)s?\s+"
    r"(?:to\s+)?(?:get(?:s|ting)?\s+back|return\w*|com(?:e|es|ing)\s+back|"
    r"finish\w*|arriv\w+|be\s+back|back|home|land\w*|dock\w*|touch\w*\s+down)|"
    r"\b(?:whole|entire)\s+(?:\w+\s+){1,2}?(?:is\s+|be\s+)?(?:finished|done|over|complete[sd]?|wrapped\s+up)\s+"
    r"as\s+(?:early|soon|quickly)\s+as|\b(?:everyone|everybody|all\s+(?:of\s+)?(?:the\s+)?\w+)\s+"
    r"(?:is\s+|are\s+|get\s+|gets\s+)?(?:back|home|finished|done)\s+as\s+(?:early|soon)\s+as",
    re.IGNORECASE,
)
_TOTAL = re.compile(r"\b(?:total|overall|combined|sum|shortest)\b", re.IGNORECASE)
_MINIMISE = re.compile(
    r"\b(?:minimi[sz](?:e|es|ed|ing)|as\s+(?:short|early|soon)\s+as\s+(?:possible|(?:it|they|we|you|i)\s+can)|"
    r"shortest|smallest|earliest|"
    r"reduc(?:e|es|ed|ing)|"
    r"keep(?:s|ing)?|mak(?:e|es|ing)|balanc(?:e|es|ed|ing)|lowest|least|goals?|objectives?|want(?:s|ed)?|"
    r"fair(?:ly|ness)?|even(?:ly)?|primary)\b",
    re.IGNORECASE,
)  # whole words: "Fairley" and "Evensham" are names, not a wish for fairness


_LAST_EARLY = re.compile(
    r"(?:\blast\s+(?:van|vehicle|truck|lorry|driver|crew|robot|technician|courier|car|team|bus|boat)\b|"
    r"\b(?:gets?|comes?|is|arrives?)\s+back\s+last\b|\bback\s+last\b)[^.\n]{0,50}?\bas\s+(?:early|soon)\s+as\s+"
    r"(?:possible|we\s+can|you\s+can)",
    re.IGNORECASE,
)  # "finish the last van as early as possible", "the lorry that gets back last should get back as early as possible"


def read_objective(text: str) -> str | None:
    """'longest_leg', 'longest_route', 'total_distance', or None when the text does not say."""
    for pattern, name in ((_LEG, "longest_leg"), (_ROUTE, "longest_route")):
        for match in pattern.finditer(text):
            window = text[max(0, match.start() - 80) : match.end() + 60]
            if re.search(
                r"\b(?:no|not|never)\s+(?:\w+\s+){0,3}$",
                text[max(0, match.start() - 30) : match.start()],
                re.IGNORECASE,
            ):
                continue
            if _MINIMISE.search(window) or name == "longest_leg":
                return name
    if _LAST_EARLY.search(text):
        return "longest_route"
    if re.search(
        r"\b(?:minimi[sz]e|shortest|smallest|least|lowest)\b[^.\n]{0,40}\b(?:total|overall|combined|sum)",
        text,
        re.IGNORECASE,
    ):
        return "total_distance"
    return None
