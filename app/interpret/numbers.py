"""Numbers as people write them: digits, words ("eleven", "twenty-one"), ordinals ("second", "3rd").

The readers downstream only look for digits, so `digitize` rewrites number words in a copy of the text;
the original text is kept for labels, which must stay exactly as the user wrote them.
"""

from __future__ import annotations

import re

UNITS = {
    "zero": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "thirteen": 13,
    "fourteen": 14,
    "fifteen": 15,
    "sixteen": 16,
    "seventeen": 17,
    "eighteen": 18,
    "nineteen": 19,
    # the common words of routing in other major languages (Spanish, French, German, Italian, Portuguese)
    "uno": 1,
    "una": 1,
    "dos": 2,
    "tres": 3,
    "cuatro": 4,
    "cinco": 5,
    "seis": 6,
    "siete": 7,
    "ocho": 8,
    "deux": 2,
    "trois": 3,
    "quatre": 4,
    "cinq": 5,
    "sept": 7,
    "huit": 8,
    "neuf": 9,
    "dix": 10,
    "zwei": 2,
    "drei": 3,
    "vier": 4,
    "fünf": 5,
    "sechs": 6,
    "sieben": 7,
    "acht": 8,
    "neun": 9,
    "zehn": 10,
    "due": 2,
    "tre": 3,
    "quattro": 4,
    "cinque": 5,
    "sei": 6,
    "sette": 7,
    "otto": 8,
    "dieci": 10,
    "dois": 2,
    "duas": 2,
    "três": 3,
    "quatro": 4,
}
TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70, "eighty": 80, "ninety": 90}
SCALES = {"hundred": 100, "thousand": 1000}
ORDINALS = {
    "first": 1,
    "second": 2,
    "third": 3,
    "fourth": 4,
    "fifth": 5,
    "sixth": 6,
    "seventh": 7,
    "eighth": 8,
    "ninth": 9,
    "tenth": 10,
    "eleventh": 11,
    "twelfth": 12,
    "last": -1,
}
SPECIAL = {"a couple of": 2, "a pair of": 2, "a dozen": 12}
ROUTE_NOUNS = (
    r"(?:day|night|morning|evening|route|tour|trip|loop|vehicle|van|truck|car|robot|drone|driver|courier|"
    r"technician|tech|salesman|salesperson|shift|week|run|hotel)"
)

_WORD = "|".join(sorted([*UNITS, *TENS], key=len, reverse=True))
_NUMBER_WORDS = re.compile(
    rf"\b(?:{_WORD})(?:[\s-]+(?:and\s+)?(?:{_WORD}|hundred|thousand))*\b(?![\s-]*way\b)",
    re.IGNORECASE,
)
_ORDINAL_DIGITS = re.compile(r"\b(\d+)(?:st|nd|rd|th)\b", re.IGNORECASE)
_ORDINAL_NOUN = re.compile(
    r"\b(" + "|".join(o for o in ORDINALS if o != "last") + rf"|\d+(?:st|nd|rd|th))[\s-]+({ROUTE_NOUNS})\b",
    re.IGNORECASE,
)
_BOTH = re.compile(r"\bboth(?=\s+(?:of\s+(?:the\s+|my\s+|our\s+)?)?\w+s\b)", re.IGNORECASE)
_NUMBER = re.compile(r"[-+]?(?:\d+(?:[.,]\d+)?|\.\d+)(?:[eE][-+]?\d+)?")


def words_value(phrase: str) -> int | None:
    """'twenty-one' -> 21, 'one hundred and five' -> 105, 'eleven' -> 11; None when it is not a number."""
    total, current, seen = 0, 0, False
    for word in re.split(r"[\s-]+", phrase.lower().strip()):
        if word == "and" or not word:
            continue
        if word in UNITS:
            current += UNITS[word]
        elif word in TENS:
            current += TENS[word]
        elif word in SCALES:
            current = max(current, 1) * SCALES[word]
            if SCALES[word] >= 1000:
                total, current = total + current, 0
        else:
            return None
        seen = True
    return total + current if seen else None


def digitize(text: str) -> str:
    """Number words and ordinals rewritten as digits: 'two days' -> '2 days', 'second day' -> '2 day'."""
    text = _ORDINAL_NOUN.sub(_noun_number, text)
    text = _ORDINAL_DIGITS.sub(lambda m: m.group(1), text)
    for phrase, value in SPECIAL.items():
        text = re.sub(rf"\b{phrase}\b(?=\s+\w)", str(value), text, flags=re.IGNORECASE)

    def number(match: re.Match[str]) -> str:
        value = words_value(match.group(0))
        return match.group(0) if value is None else str(value)

    text = _BOTH.sub("2", text)
    return _NUMBER_WORDS.sub(number, text)


def _noun_number(match: re.Match[str]) -> str:
    """'second day' -> 'day 2', '3rd vehicle' -> 'vehicle 3'."""
    word = match.group(1).lower()
    value = ORDINALS[word] if word in ORDINALS else int(re.sub(r"\D", "", word))
    return f"{match.group(2)} {value}"


def parse_number(text: str) -> float | None:
    """The first number in `text` ('1,5' read as 1.5 only when no other comma reading makes sense)."""
    match = _NUMBER.search(text)
    if match is None:
        return None
    raw = match.group(0)
    if "," in raw:
        head, tail = raw.split(",", 1)
        raw = head + "." + tail if len(tail) != 3 else head + tail
    return float(raw)
