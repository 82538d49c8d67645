"""Order and choice among stops: "C has to be visited before E", "Y only after X", "Z must be on day 2",
"day 3 must include Q", "visit exactly 4 cities (including the depot)", "one city from each group", and
pickups before their deliveries (pickups.py).

Every rule names known places, found with the same mention finder as the depots, so the sentence may say
"visit X before Y" or "X must come before Y" or "do Y only after X".
"""

from __future__ import annotations

import bisect
import functools
import re

from app.interpret.facts import Facts, Prose
from app.interpret.mentions import Mention, find_mentions
from app.interpret.pickups import pickup_pairs

_FILLER = (
    r"(?:\s*\([^)]*\))?\s*,?\s*(?:(?:has|have|needs?|must|should|is|are|to|be|been|being|gets?|got|visited|served|"
    r"done|seen|reached|handled|picked\s+up|come|comes|go|goes|always|only|strictly|first|also|the|stop|"
    r"[a-z]+ed|i|we|you|he|she|they|can|could|may|will|shall|visit|do|see)\s+)*"
)
_CLAUSE = (
    r"(?:(?:(?:i|we|you|he|she|they)(?:'ve|'ll|'m|'d)?\s+)?(?:(?:can|could|may|will|would|must|have\s+to|has\s+to|"
    r"need\s+to|needs\s+to|get\s+to|am\s+able\s+to|have|has|had|go\s+and)\s+)?(?:(?:the|a|an|my|our)\s+)?"
    r"(?!(?:and|or|but|then|so|because|also)\b)[a-z]+\s+(?:(?:her|him|them|it|the|my|our|his|their)\s+)?"
    r"(?:(?:[a-z]+\s+)?(?:at|to|in|into|from|with|on|by|for|of)\s+)?)?"
)  # "before I can show", "after I've shown", "before I drop her at", "before the repair at"
_BEFORE = re.compile(
    rf"^{_FILLER}(?:happen\s+|take\s+place\s+|be\s+done\s+|come\s+)?(?:before|ahead\s+of|prior\s+to|"
    rf"earlier\s+than|precede[sd]?)\s+(?:(?:visiting|serving|going\s+to|reaching|we\s+visit|you\s+visit|"
    rf"i\s+visit|the\s+visit\s+to|stop)\s+|{_CLAUSE})(?:the\s+)?$",
    re.IGNORECASE,
)
_AFTER = re.compile(
    rf"^{_FILLER}(?:happen\s+|take\s+place\s+|be\s+done\s+|come\s+)?(?:after|later\s+than|following)\s+"
    rf"(?:(?:visiting|serving|going\s+to|reaching|we\s+visit|you\s+visit|i\s+visit|the\s+visit\s+to|stop)\s+|"
    rf"{_CLAUSE})(?:the\s+)?$",
    re.IGNORECASE,
)
_ALSO = re.compile(r"^\s*(?:,\s*)?(?:or|and|,|and\s+also|as\s+well\s+as|&)\s*(?:the\s+)?$", re.IGNORECASE)
_THEN = re.compile(
    r"^\s*(?:first\s*)?,?\s*(?:and\s+)?(?:only\s+)?then\s+(?:visit\s+|go\s+to\s+)?$", re.IGNORECASE
)  # "A first, then B", "Go to A first, and only then B"
_SAME_ROUTE = re.compile(r"\b(?:same\s+(?:day|route|trip|tour|vehicle|van|truck)|on\s+one\s+route)\b", re.IGNORECASE)
_SAME_ALLOWED = re.compile(
    r"\bor\s+(?:\w+\s+){0,2}?(?:on\s+|in\s+)?(?:the\s+)?same\s+(?:day|route|trip|tour|vehicle|van|truck)\b|"
    r"\bsame\s+(?:day|route|trip|tour|vehicle|van|truck)\s+(?:is|are|would\s+be|will\s+be)\s+(?:also\s+)?(?:fine|ok|"
    r"okay|allowed|acceptable|possible|good)\b",
    re.IGNORECASE,
)  # "an earlier day, or earlier on the same day", "the same day is fine as long as ...": no one-route rule
_ON_ROUTE = re.compile(
    rf"^{_FILLER}(?:on|in|during|for|into|onto|to|with)\s+(?:the\s+)?(?P<noun>day|route|trip|tour|vehicle|van|"
    r"truck|robot|driver|shift|car)\s*#?\s*(?P<n>\d+)\b",
    re.IGNORECASE,
)
_ONLY_ON = re.compile(
    r"^[^.;\n]{0,40}?\b(?:only|just|exclusively)\b[^.;\n]{0,30}?\b(?:on|in|during)\s+(?:the\s+)?"
    r"(?P<noun>day)\s*#?\s*(?P<n>\d+)\b(?!\s*(?:and|or|,|-|–|to)\s*\d)",
    re.IGNORECASE,
)  # "Brandt & Söhne only has someone in on Tuesday" (weekdays became days)
_TO_BE_ON = re.compile(
    r"^\s*(?:\([^)]*\)\s*)?[:,–—-]?\s*(?:note\s*:\s*)?(?:(?:has|have|needs?|must|should|is)\s+(?:to\s+)?be\s+|"
    r"(?:is|are)\s+(?=(?:only\s+)?(?:on\s+)?(?:the\s+)?day\s*#?\s*\d+\s*(?:only|exclusively)\b|only\s+))(?:only\s+)?"
    r"(?:(?:on|in|during)\s+)?(?:the\s+)?(?P<noun>day)\s*#?\s*(?P<n>\d+)\b(?!\s*(?:and|or|,|-|–|to)\s*\d)",
    re.IGNORECASE,
)  # "Kim Dental Practice: has to be Monday", "Greenhouse Farm is Wednesday only" (weekdays became days)
_LISTED = re.compile(r"^\s*(?:,\s*)?(?:and|&|as\s+well\s+as|plus|,)\s*(?:also\s+)?(?:the\s+)?$", re.IGNORECASE)
_NOT_ON = re.compile(
    r"^\s*(?:\([^)]*\)\s*)?[:,–—-]?\s*(?:[a-z]+\s+){0,2}?(?:can'?t|cannot|can\s+not|must\s+not|mustn'?t|"
    r"shouldn'?t|won'?t|(?:is|are)\s+not|isn'?t|aren'?t|may\s+not|never)\s+(?:be\s+|happen\s+|go\s+|"
    r"take\s+place\s+|be\s+(?:visited|done|served|scheduled)\s+)?(?:on|in|during)\s+(?:the\s+)?"
    r"(?P<noun>day)\s*#?\s*(?P<n>\d+)\b(?!\s*(?:and|or|,|-|–|to)\s*\d)",
    re.IGNORECASE,
)  # "The Town Hall meeting can't be on Monday" (weekdays became days): any day but that one
_ROUTE_HAS = re.compile(
    r"(?P<noun>day|route|trip|tour|vehicle|van|truck|robot|driver)\s*#?\s*(?P<n>\d+)\s+(?:must|should|has\s+to|needs\s+to|"
    r"will)?\s*(?:include|includes|contain|contains|cover|covers|visit|visits|serve|serves|do|does|handle|handles|"
    r"is\s+for|is\s+reserved\s+for|gets?)\s*:?\s*(?:the\s+)?$",
    re.IGNORECASE,
)
_EXACTLY = re.compile(
    r"\b(?:visit(?:s|ing)?|see|choose|pick|select|serve|cover)\s+(?:only\s+|just\s+)?(?:exactly|precisely|any|only|"
    r"just)\s+(?P<k>\d+)\s*(?:of\s+(?:the|them|these|those)\s*)?(?P<noun>cities|stops|places|customers|locations|"
    r"sites|nodes|towns|points|of\s+them)?(?P<incl>\s*,?\s*\(?(?:including|incl\.?|counting|with)\s+the\s+"
    r"(?:depot|start|home)(?:\s+city)?)?",
    re.IGNORECASE,
)
_GROUPS = re.compile(
    r"\b(?:1|one|exactly\s+one|a\s+single)\s+(?:city|stop|place|location|node|customer|site)?\s*"
    r"(?:from|of|in|per)\s+(?:each|every)\s+(?:group|cluster|set|zone)",
    re.IGNORECASE,
)


_NEGATED_BEFORE = re.compile(
    r"\b(?:don'?t|do\s+not|never|not|no)\s+(?:visit|go\s+to|serve|do|stop\s+at)?\s*(?:the\s+)?$", re.IGNORECASE
)
_NOT_IN_BETWEEN = re.compile(
    r"\b(?:can'?t|cannot|can\s+not|must\s+not|mustn'?t|should\s+not|shouldn'?t|may\s+not|"
    r"is\s+not|isn'?t)\b",
    re.IGNORECASE,
)


def _zero_based(text: str, noun: str) -> bool:
    return bool(re.search(rf"\b{noun}\s*#?\s*0\b|\b{noun}\s+ids?\s+starts?\s+(?:from|at)\s+0", text, re.IGNORECASE))


_FULL_STOP = r"(?<!\bMrs)(?<!\bMr)(?<!\bMs)(?<!\bDr)(?<!\bSt)(?<!\bMt)(?<!\bNo)\."  # "Mrs. Chen" goes on
_SENTENCE_END = re.compile(rf"[;!?\n]|{_FULL_STOP}")  # a clause: two places in one rule are never split by it


def _pairs(text: str, mentions: list[Mention]) -> list[tuple[Mention, Mention, str]]:
    """Consecutive mentions within a sentence, with the words between them."""
    out = []
    for a, b in zip(mentions, mentions[1:], strict=False):
        between = re.sub(r"^['’]s\b", "", text[a.end : b.start])  # "Dr. Lind's before the Pharmacy"
        if _SENTENCE_END.search(between) or len(between) > 80:
            continue
        out.append((a, b, between))
    return out


def read_ordering(prose: Prose) -> Facts:
    """Precedence, assignments (a stop on a given route or day), visit_exactly and one_per_group."""
    text, book, facts = prose.text, prose.book, Facts()
    mentions = find_mentions(text, book)
    sentences = _Sentences(text)
    zero_based = functools.cache(functools.partial(_zero_based, text))
    pairs = _pairs(text, mentions)
    for a, b, between in pairs:
        same = sentences.says_same_route(a.start)
        negated = bool(_NEGATED_BEFORE.search(text[max(0, a.start - 25) : a.start])) or bool(
            _NOT_IN_BETWEEN.search(between)
        )
        if negated and (
            _BEFORE.match(_NOT_IN_BETWEEN.sub(" ", between)) or re.search(r"\b(?:before|until)\s*$", between, re.I)
        ):
            facts.precedence.append((b.place.label, a.place.label, same))
        elif _BEFORE.match(between):
            facts.precedence.append((a.place.label, b.place.label, same))
        elif _AFTER.match(between):
            facts.precedence.append((b.place.label, a.place.label, same))
        elif _THEN.match(between) and re.search(r"\bfirst\b", text[max(0, a.start - 20) : b.start], re.I):
            facts.precedence.append((a.place.label, b.place.label, same))
    for (a, b, _), (c, d, between) in zip(pairs, pairs[1:], strict=False):
        if c is b and _ALSO.match(between):  # "the keys before Flat 9 or Flat 19": both come after the keys
            for before, after, same in list(facts.precedence):  # and on down the list: "X, Y or the Z"
                listed = before == a.place.label or after == a.place.label or _ALSO.match(text[a.end : b.start])
                if after == b.place.label and listed and before != d.place.label:
                    facts.precedence.append((before, d.place.label, same))
                elif before == b.place.label and listed and after != d.place.label:
                    facts.precedence.append((d.place.label, after, same))
    facts.precedence += _rules_about_references(text, mentions, sentences)
    facts.precedence = list(dict.fromkeys(facts.precedence))  # a rule said twice (a note and a sentence) is one
    for a, b in pickup_pairs(text, pairs):
        if not any(r[:2] == (a.place.label, b.place.label) for r in facts.precedence):
            facts.precedence.append((a.place.label, b.place.label, sentences.says_same_route(a.start)))
    for m in mentions:
        after = text[m.end : m.end + 80]
        on = _ON_ROUTE.match(after) or _ONLY_ON.match(after) or _TO_BE_ON.match(after)
        if on:
            number = int(on.group("n")) + (1 if zero_based(on.group("noun").lower()) else 0)
            facts.assign(m.place.label, number)
            continue
        if off := _NOT_ON.match(after):
            number = int(off.group("n")) + (1 if zero_based(off.group("noun").lower()) else 0)
            days = facts.excluded_days.setdefault(m.place.label, [])
            days.extend(d for d in [number] if d not in days)
            continue
        has = _ROUTE_HAS.search(text[max(0, m.start - 60) : m.start])
        if has:
            number = int(has.group("n")) + (1 if zero_based(has.group("noun").lower()) else 0)
            facts.assign(m.place.label, number)
    for a, b, between in reversed(pairs):  # "the Hospital and the Fishmonger MUST be on van 1": both are
        if b.place.label in facts.assignments and a.place.label not in facts.assignments and _LISTED.match(between):
            facts.assign(a.place.label, facts.assignments[b.place.label])
    exactly = next(
        (
            m
            for m in _EXACTLY.finditer(text)
            if not re.match(
                r"\s*(?:city|stop|place|location|node|customer|site)?\s*(?:from|of|in|per)\s+(?:each|every)\b",
                text[m.end() : m.end() + 30],
                re.IGNORECASE,
            )
        ),
        None,
    )
    if exactly:
        k = int(exactly.group("k"))
        facts.visit_exactly = k - 1 if exactly.group("incl") else k
    if _GROUPS.search(text):
        facts.one_per_group = True
    return facts


_COUNT_WORDS = {"both": 2, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6}
_REFERENCE = (
    r"(?P<ref>(?:all|both)\s+of\s+them|them\s+all|both|(?:those|these|the|all)\s+(?P<k>two|three|four|five|six|\d)"
    r"(?:\s+(?:places|stops|of\s+them|[a-z]+s))?|them|those|these)"
)
_WHOLE_SENTENCE_END = re.compile(rf"[!?\n]|{_FULL_STOP}")  # a sentence: "...; all three must come before"
_VERB = (
    r"\s+(?:(?:must|should|have\s+to|has\s+to|need\s+to|needs\s+to|all|will|only|can\s+only)\s+)*"
    r"(?:come|go|be(?:\s+visited|\s+done)?)?\s*"
)
_REFERENCE_FIRST = re.compile(rf"\b{_REFERENCE}{_VERB}(?P<dir>before|after)\s+(?:the\s+)?$", re.IGNORECASE)
_REFERENCE_AFTER = re.compile(rf"{_VERB}(?P<dir>before|after)\s+{_REFERENCE}\b", re.IGNORECASE)


def _referred(text: str, mentions: list[Mention], anchor: Mention, ref: re.Match[str], ref_start: int) -> list[str]:
    """The places 'those three' / 'both of them' refer to: the last mentions before the reference in its
    sentence (the anchor excluded), as many as the words count, else the list that ends just before it."""
    begin = max((m.end() for m in _WHOLE_SENTENCE_END.finditer(text, 0, ref_start)), default=0)
    earlier = [m for m in mentions if begin <= m.start < ref_start and m.place is not anchor.place]
    number = ref.group("k")
    wanted = (int(number) if number.isdigit() else _COUNT_WORDS[number.lower()]) if number else None
    if wanted is None and ref.group("ref").lower().startswith("both"):
        wanted = 2
    if wanted is None:  # "them": the list just before, its members joined by commas, "and", "for"
        run = earlier[-1:]
        for previous, current in zip(reversed(earlier[:-1]), reversed(earlier[1:]), strict=False):
            if not re.fullmatch(r"\s*(?:,|and|&|or)?\s*(?:for\s+|the\s+)?", text[previous.end : current.start]):
                break
            run.insert(0, previous)
        return [m.place.label for m in run] if len(run) >= 2 else []
    chosen = earlier[-wanted:]
    return [m.place.label for m in chosen] if len(chosen) == wanted else []


def _rules_about_references(text: str, mentions: list[Mention], sentences: _Sentences) -> list[tuple[str, str, bool]]:
    """'so those three come BEFORE the Lab', 'the Pharmacy must come before both of them'."""
    rules: list[tuple[str, str, bool]] = []
    for anchor in mentions:
        same = sentences.says_same_route(anchor.start)
        before = text[max(0, anchor.start - 90) : anchor.start]
        if (first := _REFERENCE_FIRST.search(before)) is not None:
            start = anchor.start - len(before) + first.start()
            ahead = first.group("dir").lower() == "before"  # "those three come BEFORE the Lab"
            for label in _referred(text, mentions, anchor, first, start):
                rules.append((label, anchor.place.label, same) if ahead else (anchor.place.label, label, same))
        after = _REFERENCE_AFTER.match(text, anchor.end)
        if after is not None:
            ahead = after.group("dir").lower() == "before"  # "the Pharmacy must come before both of them"
            for label in _referred(text, mentions, anchor, after, anchor.start):
                rules.append((anchor.place.label, label, same) if ahead else (label, anchor.place.label, same))
    return rules


class _Sentences:
    """Whether the sentence around a position says "same day/route", each sentence searched once: a message
    that lists thousands of stops in one sentence would otherwise be rescanned for every pair of them."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.ends = [m.start() for m in re.finditer(r"[.\n]", text)]
        self.same: dict[int, bool] = {}

    def says_same_route(self, position: int) -> bool:
        index = bisect.bisect_left(self.ends, position)  # the first '.' or newline at or after the position
        if index not in self.same:
            left = self.ends[index - 1] + 1 if index > 0 else 0
            right = self.ends[index] if index < len(self.ends) else len(self.text)
            self.same[index] = bool(_SAME_ROUTE.search(_SAME_ALLOWED.sub(" ", self.text[left:right])))
        return self.same[index]
