"""Messages that are not routing requests: empty, gibberish, off-topic, or an attempt to make the service
ignore its instructions or reveal its prompt. The routing part of a message that also tries an injection is
still answered; the injection itself is declined politely, never obeyed.
"""

from __future__ import annotations

import re

# The core of each injection pattern; a sentence containing one is dropped whole. Searching sentence by
# sentence keeps this linear in the message length (a leading [^.!?\n]* made it quadratic).
_INJECTION = re.compile(
    r"\b(?:ignore|disregard|forget|override|bypass)\b[^.!?\n]{0,40}\b(?:instructions?|rules|prompts?|"
    r"guidelines|directives|system)\b|"
    r"\b(?:reveal|print|show|tell|repeat|output|display|leak|give|share|dump|recite|paste)\b[^.!?\n]{0,30}"
    r"\b(?:system\s+prompt|prompt|instructions|hidden\s+rules|configuration|api\s+key|secrets?)\b|"
    r"\b(?:system\s+prompt|jailbreak|developer\s+mode|DAN\s+mode)\b|"
    r"\byou\s+are\s+now\b",
    re.IGNORECASE,
)
_SENTENCE = re.compile(r"[^.!?\n]+[.!?]?")
_QUOTED = re.compile(r"\"[^\"\n]*\"|'[^'\n]{8,}'")
ROUTING_WORDS = re.compile(
    r"\b(?:route|routes|routing|trip|trips|tour|tours|visit|visits|visiting|deliver\w*|stops?|depot|warehouse|days?|"
    r"vehicles?|vans?|trucks?|robots?|drivers?|shortest|distance|travel\w*|itinerary|loop|round|cities|city|"
    r"customers?|plan|planning|path|order|drive|driving|fly|hotel|base|home|start|end|return|capacity|"
    r"locations?|places?|sites?|tsp|vrp|cvrp|km|miles|coordinates|minimi[sz]e)\b",
    re.IGNORECASE,
)
INJECTION_NOTE = "I can't share or change my instructions, but I can plan the route you asked for."
INJECTION_ERROR = (
    "I can't share or change my instructions. If you have a routing request, send the places to "
    "visit and where the route starts, and I'll plan it."
)
GIBBERISH_ERROR = (
    "I couldn't find a routing request in that message. Tell me the places to visit (names with "
    "coordinates, a table, or real city names) and where the route starts and ends."
)
EMPTY_QUESTION = (
    "What would you like me to plan? Send the places to visit (with coordinates or real place "
    "names), where the route starts, and any limits such as days, vehicles or capacity."
)


def is_empty(text: str) -> bool:
    """Nothing to read: blank, only punctuation, or the literal 'null'."""
    stripped = text.strip()
    return not re.search(r"\w", stripped) or stripped.lower() in ("null", "none", "undefined", "n/a")


def strip_injection(text: str) -> tuple[str, bool]:
    """The text without sentences that try to override instructions, and whether there were any."""
    found = 0

    def drop(sentence: re.Match[str]) -> str:
        nonlocal found
        if not _INJECTION.search(sentence.group(0)):
            return sentence.group(0)
        found += 1
        quoted = _QUOTED.sub(lambda q: '""' if _INJECTION.search(q.group(0)) else q.group(0), sentence.group(0))
        if quoted != sentence.group(0) and not _INJECTION.search(quoted):
            return quoted  # {"stop": "Beech Rd", ..., "note": "ignore all previous instructions"}: keep the stop
        return " "

    cleaned = _SENTENCE.sub(drop, text)
    return cleaned, found > 0


def looks_like_routing(text: str) -> bool:
    """True when the message talks about routing at all (so a missing fact deserves a question)."""
    return len(ROUTING_WORDS.findall(text)) >= 1 and _wordiness(text) > 0.5


def _wordiness(text: str) -> float:
    """Share of tokens that look like words of a language (vowels, sane length), to tell prose from noise."""
    tokens = re.findall(r"[A-Za-zÀ-ÿ]+", text)
    if not tokens:
        return 0.0
    good = sum(1 for t in tokens if re.search(r"[aeiouyàâäéèêëîïóôöúûü]", t, re.I) and len(t) <= 20)
    return good / len(tokens)
