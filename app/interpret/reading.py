"""One message read by every fact reader (app/interpret/fact_readers.py): the prose prepared once (number
words to digits, weekdays to days, examples out), each reader's part merged into one Facts value; and the
follow-up readers of removals and "only visit".
"""

from __future__ import annotations

import re

from app.interpret.fact_readers import READERS
from app.interpret.facts import Facts, Prose
from app.interpret.locations import without_examples
from app.interpret.mentions import find_mentions
from app.interpret.numbers import digitize
from app.interpret.places import PlaceBook
from app.interpret.scale import unit_km
from app.interpret.translate import to_english
from app.interpret.units import decimal_commas
from app.interpret.weekdays import weekdays_as_days

_REMOVE = re.compile(
    r"\b(?:drop(?!\s+(?:\w+\s+){0,4}?(?:off\s+)?(?:at|to|in|by|with)\b)|remove|skip|delete|exclude|forget(?:\s+about)?|leave\s+out|"
    r"cancel|take\s+out|no\s+longer\s+(?:visit|"
    r"need\s+to\s+visit|go\s+to)|don'?t\s+(?:visit|go\s+to|need\s+to\s+visit)|without|except(?:\s+for)?|excluding|"
    r"apart\s+from|but\s+not|other\s+than|no\s+need\s+to\s+(?:visit|go\s+to|see|stop\s+at))[^\S\n]+(?P<names>[^.;\n]+)",
    re.IGNORECASE,
)
_ADDING = re.compile(
    r"\b(?:and\s+)?(?:please\s+)?(?:add|adding|include|including|insert|put\s+in|plus|instead\s+of)\b", re.I
)
_ONLY = re.compile(
    r"\b(?:only\s+(?:visit|need\s+to\s+visit|go\s+to|see|serve|deliver\s+to)|(?:visit|see|serve)\s+only)[^\S\n]+"
    r"(?P<names>[^.;\n]+)",
    re.IGNORECASE,
)
_NOT_A_LIST = re.compile(
    r"\b(?:before|after|until|unless|if|on\s+day|because|since|then|first|when|once)\b", re.IGNORECASE
)


_ORDER_WORD = re.compile(r"\b(?:before|after|until|once|when|then|first)\b", re.IGNORECASE)
_THEN_FOR_THAN = re.compile(
    r"\b(more|less|longer|shorter|further|farther|greater|fewer|higher|bigger|later|earlier)\s+then\b", re.I
)  # "not more then 75 km": the common slip
_THOUSANDS = re.compile(
    r"(?<![\d.,])\d{1,3}(?:,\d{3})+(?=\s*[A-Za-z€$£])|"
    r"(?<![\d.,]\s)(?<![\d.,])\d{1,3}(?:[ \u00a0\u202f]\d{3})+(?=\s*(?:litres?|liters?|l\b|kg|kilos?|tons?|tonnes?|"
    r"units?|gallons?|boxes|crates|pallets|parcels|items|bottles|bags))",
    re.IGNORECASE,
)  # "a payload of 1,000 kg", "carries 10 000 litres": one number


_QUOTED_KEY = re.compile(r"[\"'](?P<key>[A-Za-z][A-Za-z_ ]{0,40})[\"']\s*:\s*(?:[\"'](?P<value>[^\"'\n]{0,200})[\"'])?")
_HYPHENED_NUMBER = re.compile(
    r"\b(?P<noun>day|route|van|vehicle|truck|trip|tour|driver|robot|technician)-(?P<n>\d{1,3})\b(?!-)", re.IGNORECASE
)
_FLAT_OBJECT = re.compile(r"\{[^{}]{0,400}\}")
_DAY_KEY = re.compile(
    r"(?:(?<=[{,])|^)(?P<lead>\s*)(?P<noun>day|route|vehicle|van|truck|driver|trip)\s*:\s*(?P<n>\d+)\b",
    re.IGNORECASE | re.MULTILINE,
)  # {day: 1, ...}: the record of day 1; not "pallets per truck: 14"


def _json_as_words(text: str) -> str:
    """'{"day": 1, "sleep_and_start": "Milan"}' reads as '{day 1, sleep and start: Milan}': a paste's keys
    and values are the words the rules are said in."""
    if '":' not in text and "':" not in text:
        return text
    text = _FLAT_OBJECT.sub(lambda m: " ".join(m.group(0).split()), text)  # one record, one line

    def words(match: re.Match[str]) -> str:
        value = match.group("value")
        return match.group("key").replace("_", " ") + ": " + (value if value is not None else "")

    return _DAY_KEY.sub(lambda m: f"{m.group('lead')}{m.group('noun')} {m.group('n')}", _QUOTED_KEY.sub(words, text))


_SNAKE_KEY = re.compile(r"(?m)^(?P<lead>[ \t]*(?:-[ \t]+)?)[\"']?(?P<key>[A-Za-z]+(?:_[A-Za-z]+)+)[\"']?(?=[ \t]*[:=])")
# "home_base: Toronto", "max_km_per_day = 80": a key's words, read as the words they are


_ABBREVIATED = re.compile(r"\b(max|min|approx|appr|ca|abt|est)\.\s*(?=\d)", re.IGNORECASE)


def prepare(text: str, book: PlaceBook | None = None) -> str:
    """The text the constraint readers see: translated common words, digits for number words, no examples."""
    keep = {name for name, _ in book.names()} if book is not None else set()
    text = to_english(without_examples(text), keep)
    protected: dict[str, str] = {}
    for name in sorted(keep, key=len, reverse=True):
        if digitize(name) != name:
            token = f"\x00{len(protected)}\x00"
            text, count = re.subn(rf"(?<!\w){re.escape(name)}(?!\w)", token, text, flags=re.IGNORECASE)
            if count:
                protected[token] = name
    text = _THEN_FOR_THAN.sub(r"\1 than", weekdays_as_days(digitize(text)))
    text = _ABBREVIATED.sub(
        r"\1 ", decimal_commas(text)
    )  # "takes max. 12 kegs": the point ends a word, not the sentence
    text = _THOUSANDS.sub(lambda m: re.sub(r"[,\s]", "", m.group(0)), text)
    text = _HYPHENED_NUMBER.sub(r"\g<noun> \g<n>", text)  # "on Day-1 he stays at X": day 1
    text = _SNAKE_KEY.sub(lambda m: m.group("lead") + m.group("key").replace("_", " "), _json_as_words(text))
    for token, name in protected.items():
        text = text.replace(token, name)
    return text


def read_facts(text: str, book: PlaceBook, metric_km: bool, changes_places: bool = False) -> Facts:
    """Everything the message states about routes, limits, times, order and the objective: each registered
    reader's part, merged. What the prose says of places is written into `book` here, and only here, where
    no table or list gave it already."""
    raw = without_examples(text)
    scale = None if metric_km else unit_km(raw)
    prose = Prose(prepare(text, book), book, metric_km, raw=raw, unit_km=scale, revising=changes_places)
    facts = Facts()
    for reader in READERS:
        part = reader.read(prose)
        stray = set(part.stated()) - reader.owns
        if stray:
            raise AssertionError(f"the {reader.name} reader stated {sorted(stray)}, which it does not own")
        for name in part.stated():
            setattr(facts, name, getattr(part, name))
    for label, values in facts.place_values.items():
        place = book.find(label)
        for name in ("demand", "service", "window"):
            unset = getattr(place, name) is None or changes_places  # a follow-up's "is 6 boxes now" replaces
            if place is not None and unset and getattr(values, name) is not None:
                setattr(place, name, getattr(values, name))
    return facts


_TITLE_POINT = "|".join(rf"(?<=\b{t})\." for t in ("St", "Dr", "Mr", "Mrs", "Ms", "Mt", "No", "Jr", "Sr"))
# the point of "St. Mary's", "Dr. O'Neill": inside a name, not the end of a sentence
_CANCELLED = re.compile(
    rf"(?P<names>(?:[^.;!?\n]|{_TITLE_POINT}){{1,80}}?)\s+(?:has\s+|have\s+|just\s+|has\s+just\s+|(?:is|are|was|were|has\s+been|have\s+been)"
    r"\s+)?(?:cancell?ed|dropped\s+out|pulled\s+out|called\s+off|postponed|put\s+off|rescheduled)\b|"
    r"\b(?:take|cross|strike|knock|scratch|leave)\s+(?P<obj>[^.;!?\n]{1,60}?)\s+(?:off|out)\b(?:\s+(?:the\s+|my\s+|our\s+)?"
    r"(?:plan|list|route|schedule|round|run)\b)?",
    re.IGNORECASE,
)  # "Kingsmead Academy just cancelled on us, please take them off the plan"


def read_removals(text: str, book: PlaceBook) -> list[str]:
    """Labels a follow-up drops: 'drop F', 'remove B and C', 'skip the Bakery', 'X cancelled'."""
    found: list[str] = []
    prepared = prepare(text, book)
    for match in _CANCELLED.finditer(prepared):
        names = match.group("names") or match.group("obj")
        if match.group("obj") and re.fullmatch(r"(?:it|them|that(?:\s+one)?|this(?:\s+one)?)", names.strip(), re.I):
            # "the post office is closed both days so take it off the list": the place the sentence named last
            sentence = re.split(r"[.;!?\n]", prepared[: match.start()])[-1]
            before = find_mentions(sentence, book)
            found += [before[-1].place.label] if before else []
            continue
        found += [m.place.label for m in find_mentions(names, book)]
    for match in _REMOVE.finditer(prepare(text, book)):
        names = _ADDING.split(match.group("names"))[0]  # "drop the Zoo, and add the Castle at 38,12": only the Zoo
        if _NOT_A_LIST.search(names):
            continue
        for mention in find_mentions(names, book):
            if _DEFINED_HERE.match(names, mention.end):
                continue  # "- drop the post at the Admin Annex (9, 5)": the line that says where it is
            found.append(mention.place.label)
    return list(dict.fromkeys(found))


_DEFINED_HERE = re.compile(r"\s*(?:[:=@]\s*|at\s+)?[(\[]?\s*-?\d+(?:[.,]\d+)?\s*[,;/ ]\s*-?\d")


def read_only(text: str, book: PlaceBook) -> list[str]:
    """Labels a request limits the visit to: 'only visit A, C and E' (empty when it does not)."""
    for match in _ONLY.finditer(prepare(text, book)):
        if _ORDER_WORD.search(match.group("names")):
            continue  # "I can only go to the Notary after I've shown Flat Ten": an order, not a short list
        names = _NOT_A_LIST.split(match.group("names"))[0]
        labels = [m.place.label for m in find_mentions(names, book)]
        if labels:
            return labels
    return []
