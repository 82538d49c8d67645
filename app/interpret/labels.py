"""The name a place is given, cut out of the words written just before its coordinates.

"City A sits at 3,4" -> "City A"; "On day 1 I sleep at North Inn (4, 30)" -> "North Inn"; "Our office (I
call it "the office") is at 2,25" -> "the office"; "Frankfurt (am Main): 50.1, 8.7" -> "Frankfurt";
"- Depot: (4, 20)" -> "Depot"; "our depot at (0, 0)" -> "depot"; "the warehouse W at (0, 0)" -> "W" (with
"warehouse W" as an alias). A label is what the user calls the place, so case and inner words stay.
"""

from __future__ import annotations

import re
import unicodedata

_BULLET = re.compile(r"^\s*(?:[-*•·+>▪◦‣]+|\(?\d{1,3}[.):]|\(?[a-zA-Z][.)]|#\d*)\s+")
_QUOTED_NAME = re.compile(
    r"(?:call(?:ed)?\s+(?:it\s+)?|named\s+|known\s+as\s+|label(?:led|ed)?\s+(?:it\s+)?(?:as\s+)?|name\s+it\s+)"
    r"[\"“'‘]([^\"”'’]{1,60})[\"”'’]",
    re.IGNORECASE,
)
_CALLED = re.compile(r"\b(?:called|named|known\s+as)\s+([A-Z][\w'-]*(?:\s+[A-Z0-9][\w'-]*){0,3})")
_TRAILING = re.compile(
    r"(?:\s*(?:=>|->|[:=@\-–—,]|\b(?:is|are|was|sits?|sitting|located|situated|lies|lying|stands?|standing|"
    r"placed|positioned|found|based|at|in|on|near|coordinates?|coords?|(?-i:location|position|point)|pos|with|of|"
    r"(?-i:grid)(?:\s+ref\w*)?|"
    r"which|that|who|the|x\s*/\s*y|xy|lat\s*/\s*lon|latitude|longitude)\b))+\s*$",
    re.IGNORECASE,
)  # "Gull Point at" keeps its Point: a capital starts a word of a name
_IS_CONTRACTED = re.compile(r"(?<=\b[a-z])(?P<noun>[a-z-]*)['’]s(?=\s+(?:at|in)\s*$)")  # "workshop's at": 's is "is"
_RELATIVE = re.compile(
    r"\s+(?:where|which|that|who|whom)\s+(?:i|we|you|they|he|she|it|is|are|was|were|i'm|we're|has|have)\b.*$",
    re.IGNORECASE,
)  # "the farmhouse where I'm staying", "the shop that we own": the clause describes the place it follows
_INTRODUCER = re.compile(
    r"\b(?:at|from|to|through|thru|via|visit|visiting|see|seeing|and|then|plus|also|including|is|are|in|towards?|add|adding|"
    r"include|insert|new|put|"
    r"sleeping|staying|stay|sleep|start|starting|starts|leave|leaving|leaves|based|begin|beginning|end|ending|"
    r"finish|finishing|return|returning|back|stops?|customers?|clients?|cities|places|sites?|points?|"
    r"locations?|nodes?|jobs?|towns?|villages?|shops?|calls?|retailers?|targets?|destinations?|"
    r"deliveries|delivery|pickups?|then|next|with|between|for|of)\b",
    re.IGNORECASE,
)
_NOUN = re.compile(
    r"(?:stops?|customers?|clients?|city|cities|places?|sites?|points?|locations?|nodes?|jobs?|towns?|"
    r"villages?|shops?|calls?|retailers?|targets?|destinations?|delivery|pickups?|back|start|end|base)",
    re.IGNORECASE,
)
_VERBISH = re.compile(
    r"\b(?:i|i'm|we|we're|my\s+\w+\s+is|start|leave|visit|sleep|stay|begin|return|go|drive|fly|need|want|"
    r"must|should|please|there|here)\b",
    re.IGNORECASE,
)
_SENTENCE = re.compile(
    r"(?<!\bSt)(?<!\bMt)(?<!\bFt)(?<!\bDr)(?<!\bNo)(?<!\bMr)(?<!\bMrs)(?<!\bMs)(?<!\bMx)(?<!\bProf)(?<!\bJr)"
    r"(?<!\bSr)(?<!\bSra)(?<!\bSrta)(?<!\bMme)(?<!\bMlle)(?<!\bHr)(?<!\bFr)(?<!\bRev)(?<!\bCapt)(?<!\bCol)"
    r"(?<!\bGen)(?<!\bSgt)(?<!\bLt)(?<!\bDott)(?<!\bIng)(?<!\bSt)(?<!\b[A-Z])(?<!\b\w\.\w)(?<!\bLtd)(?<!\bInc)(?<!\bCo)(?<!\bBros)(?<!\bCorp)[.!?]\s+(?![a-z])|[;\n]|\s[-–—]\s"
)  # titles with a full stop ("Ms. Lee") do not end a sentence, nor a stop before a small letter ("sp. z o.o.")
MAX_WORDS = 6
# the words a place's amount is counted in, and the verbs a row says what it needs with (shared with inline.py)
LOAD_UNIT = (
    r"(?:units?|pallets?|boxes|parcels?|packages?|items?|kg|crates?|cases?|bags?|tons?|pcs|tonnes?|litres?|liters?|"
    r"gallons?|passengers?|pupils?|child(?:ren)?|kids?|people|persons?|riders?|guests?|baskets?|trays?|bins?|"
    r"bottles?|kegs?|barrels?|sacks?|rolls?|bundles?|cartons?|totes?|cages?|drums?|jugs?|cans|tins?|loaves|"
    r"jars?|buckets?|pieces?|units?)"
)
NEEDS_WORD = r"(?:needs?|wants?|requires?|orders?|ordered|demand|qty|quantity)"
ATTRIBUTE_WORD = rf"(?:{NEEDS_WORD}|takes?|service)"
_NEEDS_INSIDE = re.compile(rf"\s{NEEDS_WORD}\b\s*[:=]?\s*\d", re.IGNORECASE)
AMOUNT_PIECE = re.compile(
    rf"\s*\d+(?:[.,]\d+)?\s*(?:{LOAD_UNIT}|(?-i:[a-z]{{3,}}))\s*[,;]?\s*", re.IGNORECASE
)  # what a place needs, said where its name could be: "6 kids", "3 bouquets" (a number and a lowercase noun)
_UNIT_NUMBER = re.compile(
    r"\s*(?:unit|flat|apt|apartment|suite|bay|gate|block|building|bldg|plot|shop|room|floor|no\.?|number|dock|hangar|"
    r"stand|stall|pitch|berth|lot|house)\s*\d+[a-z]?\s*",
    re.IGNORECASE,
)  # "Unit 3" before a comma and a site: an address's unit, part of the name
_AMOUNT_AT_END = re.compile(rf"(?P<name>.*\S)\s+\d+(?:[.,]\d+)?\s*{LOAD_UNIT}\s*[,;:]?\s*$", re.IGNORECASE)
ATTRIBUTE_PIECE = re.compile(
    rf"\s*{ATTRIBUTE_WORD}\b\s*[:=]?\s*\d", re.IGNORECASE
)  # a piece of a row that says what the place needs, not its name


_WHICH_IS_AT = re.compile(
    r"(?<=\w),\s*(?:which|that|who)\s+(?:is|stands|lies|sits|are|can\s+be\s+found)\s+(?:located\s+)?"
    r"(?:at|on|in|by)\s+(?:the\s+)?(?:origin|centre|center|middle|point|spot|corner|position|coordinates?)?\s*$",
    re.IGNORECASE,
)
_POSITION_AFTER_COMMA = re.compile(
    r"[,;]\s*(?:Position|Location|Point|Place|Grid(?:\s+ref\w*)?|Coords?|Coordinates|Pos|Loc|GPS|XY)\s*[:=]?\s*$"
)  # a capitalised word that only introduces the pair, after the name and its amount


def _trailing_symbols(text: str) -> str:
    """Arrows, maths and other symbols, dashes and opening brackets at the end go: 'York →', 'Bath ('."""
    while text and (unicodedata.category(text[-1]) in ("Sm", "So", "Pd", "Ps") or text[-1].isspace()):
        text = text[:-1]
    return text


_ABBREVIATED_END = re.compile(r"(?:\b\w\.\w{1,3}|\b(?:Inc|Ltd|Co|Bros|Corp|Jr|Sr))\.$")


def clean(text: str) -> str:
    """Markup, quotes and stray punctuation removed; inner spaces collapsed."""
    text = re.sub(r"[*_`|]{1,3}", "", text)
    text = text.strip().strip("\"“”'‘’").strip()
    text = _trailing_symbols(text)
    kept = _ABBREVIATED_END.search(text)  # "Kowalski Junior sp. z o.o.", "Acme Ltd.": the stop is the name's
    text = re.sub(r"[\s,;:.=@\-–—>]+$", "", text) + ("." if kept else "")
    text = re.sub(r"^[\s,;:=@\-–—&+]+", "", text)
    if text.startswith(("(", "[")) and not re.search(r"[)\]]", text):
        text = text[1:].lstrip()  # "(Service Centre = 0, 0)": the bracket opened before the name, not in it
    return " ".join(text.split())


def _strip_qualifiers(text: str) -> str:
    """'Frankfurt (am Main)' -> 'Frankfurt'; a parenthetical qualifies, it is not part of the name."""
    return re.sub(r"\s*\([^()]*\)", "", text).strip()


# "city 3", "node 7": a graph's numbered vertices, named by their number (groups and rules cite "3")
_INDEX_NOUN = re.compile(r"cit(?:y|ies)|nodes?|vert(?:ex|ices)|points?|locations?", re.IGNORECASE)


_PERSON_FROM = re.compile(
    r"(?:[A-Z][a-z'’-]+\s+){1,2}(?:from|at|of|in)\s+(?:the|my|our|his|her|their)\s+[a-z][\w'’-]*(?:\s+[a-z][\w'’-]*){0,2}"
)


def _names_with(introducer: re.Match[str], text: str) -> bool:
    """A singular noun in title case that opens `text`, a name: 'Town Hall', 'Site 1', 'Shop North', not
    'Stops A' (`introducer` is matched in `text` or in a text that `text` is the tail of)."""
    word = introducer.group(0)
    if word == "New":  # "New York", "New Street": the adjective of a name, not "add a new stop"
        return (
            text.startswith(word)
            and bool(re.fullmatch(r"New(?:\s+[A-Z][\w'.-]*)+", text))
            and not any(_NOUN.fullmatch(w) for w in text.split()[1:])
        )
    return (
        text.startswith(word)
        and word[:1].isupper()
        and not word.lower().endswith("s")
        and bool(_NOUN.fullmatch(word))
        and not _INDEX_NOUN.fullmatch(word)
        and bool(re.fullmatch(r"\S+(?:\s+(?:[A-Z][\w'.-]*|\d+[a-z]?))+", text))
    )


def _inner_of(text: str, match: re.Match[str]) -> bool:
    """'Cathedral of San Pietro', 'Isle of Man': 'of' between two capitalised words is inside a name."""
    if match.group(0).lower() != "of":
        return False
    before, after = text[: match.start()].split(), text[match.end() :].split()
    return bool(before and after and before[-1][:1].isupper() and after[0][:1].isupper())


_NOTE_AT_END = re.compile(
    r"\(\s*(?:the\s+|aka\s+|a\s+)?(?P<note>[a-zß-ÿąćęłńóśźżčďěňřšťůž][\wß-ÿąćęłńóśźżčďěňřšťůž'’&-]*(?:\s+[a-z][a-z'’&-]*)?)\s*\)\s*(?:[:=@,–—-]\s*)?$"
)  # "Lower Hill (hut): 9, 9": a word or two in brackets after the name is what prose may call it


def label_before(segment: str, at_line_start: bool) -> str | None:
    """The label that `segment` (the text before a coordinate) ends with, or None for an unnamed place; a
    short note in brackets stays on it ('Lower Hill (hut)') for the location reader to make an alias."""
    label = _label_before(segment, at_line_start)
    note = _NOTE_AT_END.search(segment)
    if label is None or note is None or "(" in label or not segment[: note.start()].rstrip().endswith(label):
        return label
    return f"{label} ({note.group('note')})"


def _label_before(segment: str, at_line_start: bool) -> str | None:
    quoted = list(_QUOTED_NAME.finditer(segment))
    if quoted:
        return clean(quoted[-1].group(1))
    called = list(_CALLED.finditer(segment))
    if called:
        return clean(called[-1].group(1))
    segment = _strip_qualifiers(segment)
    if (amount := _AMOUNT_AT_END.match(segment)) and re.search(r"[A-Za-z]", amount.group("name")):
        segment = amount.group("name") + " "  # "Kiosk am See   2 kegs  (-3|-4)": a column of amounts, then the pair
    segment = _POSITION_AFTER_COMMA.sub(" ", segment)  # "- Restaurant Krone: 180 kg, Position 4/7"
    segment = _WHICH_IS_AT.sub(" ", segment)  # "its Hive, which stands at the origin (0, 0)": the Hive
    segment = re.sub(r"\s+(?:itself|themselves|herself|himself)\b", " ", segment)  # "The pad itself is (0, 0)"
    segment = re.sub(r"^\s*let\s+(?=\w{1,3}\s*(?:=|:=|\bbe\b|$))", "", segment, flags=re.IGNORECASE)  # "Let d = (0, 0)"
    if (needs := _NEEDS_INSIDE.search(segment)) and clean(segment[: needs.start()]):
        segment = segment[: needs.start()] + " "  # "- Village Ada needs 3500 litres, at": the name ends at "needs"
    unclosed = re.match(r"(?P<name>.*\S)\s*\((?P<inside>[^()]*)$", segment)
    if unclosed and re.fullmatch(
        r"\s*(?:we'?re|we\s+are|i'?m|it'?s|it\s+is|that'?s|which\s+is)\s+at\s*", unclosed.group("inside")
    ):
        segment = unclosed.group("name") + " "  # "same Depot each day (we're at 20,20)"
    elif unclosed and (keyed := re.fullmatch(r"\s*([A-Za-z][\w'’ .-]{0,40}?)\s*[=:]\s*", unclosed.group("inside"))):
        segment = keyed.group(1) + " "  # "from the Gatehouse (gatehouse = 0,0)": the bracket names the place
    elif (
        unclosed
        and clean(unclosed.group("name"))
        and (
            not _TRAILING.search(unclosed.group("inside").rstrip(", "))
            or re.fullmatch(
                r"\s*[a-z][a-z ]{1,30},\s*(?:at|@|=|:)?\s*", unclosed.group("inside")
            )  # "(warehouse, at 0,0)"
        )
    ):
        segment = unclosed.group("name") + " "  # "Unit 7 (our warehouse, x=30 y=70)": the name is before the bracket
    segment = _IS_CONTRACTED.sub(r"\g<noun>", segment)
    pieces = [p for p in _SENTENCE.split(segment) if p and p.strip()]
    while len(pieces) > 1 and (
        not clean(_TRAILING.sub("", pieces[-1]))
        or ATTRIBUTE_PIECE.match(pieces[-1])
        or AMOUNT_PIECE.fullmatch(_TRAILING.sub("", pieces[-1]))  # "Hotel Aurora - 15 basket, coordinate 99, 15"
    ):
        pieces = pieces[:-1]  # "1. Mr. Nowak - point (10;12)", "Village Ada - needs 3500 L - at 6,8": no name
    numbered = bool(pieces) and re.fullmatch(r"\s*\d{1,3}\s*", pieces[0]) is not None  # "1. Kowalski" split at "1."
    if numbered:
        pieces = pieces[1:]
    first = _ROW_START.sub("", pieces[0]) if pieces else ""
    opens_row = numbered or (bool(pieces) and _ROW_START.match(pieces[0]) is not None)
    if at_line_start and len(pieces) >= 2 and opens_row and clean(first):
        segment = first  # "1. Kowalski – 22 Elm Rd, flat 3B – grid 12, 4": a numbered row opens with its name
    else:
        segment = pieces[-1] if pieces else segment
    segment = _TRAILING.sub("", segment)
    if ":" in segment:
        head, tail = segment.rsplit(":", 1)
        amount = AMOUNT_PIECE.fullmatch(_TRAILING.sub("", tail))  # "Maple Ave & 3rd: 6 kids, at (12, 20)"
        segment = tail if clean(tail) and not (amount and clean(head)) else head
        at_line_start = at_line_start and not clean(tail)
    if "," in segment:
        head, tail = segment.rsplit(",", 1)
        if _WHERE_IT_IS.match(tail) and clean(head):  # "Lighthouse Café, next to the ferry pier: 18 across"
            tail = ""
        elif _UNIT_NUMBER.fullmatch(_BULLET.sub("", head)) and clean(tail) and at_line_start:
            head, tail = "", f"{clean(_BULLET.sub('', head))}, {clean(tail)}"  # "Unit 3, Mill Yard: 17, -2": one name
        if clean(tail) or not clean(head):
            segment = tail
            at_line_start = False
        else:  # "based at the Depot, (37, 14)": the name is before the comma that leads to its coordinates
            segment = _TRAILING.sub("", head)
    segment = _BULLET.sub("", segment)
    segment = _TRAILING.sub("", segment)
    segment = _RELATIVE.sub("", segment)
    text = clean(segment)
    if not text:
        return None
    copula = re.match(
        r"(?P<name>.+?)\s+(?:is|are|was|will\s+be)\s+(?P<rest>(?:the|an?|my|our|your|their)\s+\S.*)",
        text,
        re.IGNORECASE,
    )
    rest = re.sub(r"^(?:the|an?|my|our|your|their)\s+", "", copula.group("rest"), flags=re.IGNORECASE) if copula else ""
    if copula and not rest[:1].isupper() and len(copula.group("name").split()) <= 4:
        # "The Depot is our starting point": the name comes before the verb (not "Our office is the Depot")
        text = clean(copula.group("name"))
    introducers = [m for m in _INTRODUCER.finditer(text) if not _inner_of(text, m)]
    whole = (
        at_line_start
        and not _VERBISH.search(text)
        and len(text.split()) <= 4
        and not any(m.group(0).lower() != "and" and not _names_with(m, text[m.start() :]) for m in introducers)
    )
    if not whole and at_line_start and _PERSON_FROM.fullmatch(text) and not _VERBISH.search(text.split()[0]):
        whole = True  # "Bill from the bowls club — 24, 9": a row names a person by where they are from
    if not whole:
        # the last introducer with a name after it: in "visit West End", End (a route's end) ends the name
        named = [m for m in introducers if clean(text[m.end() :])]
        last = named[-1] if named else (introducers[-1] if introducers else None)
        if (
            last is not None
            and at_line_start
            and re.fullmatch(rf"[A-Z][a-z'’-]+\s+{re.escape(last.group(0))}\s+\d+[a-z]?", text)
        ):
            last = None  # "Bus stop 22", "Car park 3": the word before the numbered noun is the name's
        if last is not None and _adjective_of_name(text[: last.start()], last):
            last = None  # "Old Town Hall", "Great Barn Site": capitalised words before a noun name one place
        if (
            last is not None
            and last.start() == 0
            and _NOUN.fullmatch(last.group(0))
            and last.group(0)[:1].isupper()
            and len(text.split()) <= 3
            and not _VERBISH.search(text)
        ):
            last = None  # "Town hall", "Shop front": a name that opens with a noun
        if last is not None:
            tail = clean(text[last.end() :])
            if tail and (
                (
                    re.fullmatch(r"\d+[a-z]?", tail, re.IGNORECASE)
                    and _NOUN.fullmatch(last.group(0))
                    and not _INDEX_NOUN.fullmatch(last.group(0))
                )
                or _names_with(last, text[last.start() :])
            ):
                text = clean(text[last.start() :])  # "Shop 2", "customer 12", "There is Site A": noun and name
            elif tail:
                text = tail
            elif last.start() == 0 and not _NOUN.fullmatch(text):
                return None
    text = re.sub(  # "... and West End", "and finally Birch"
        r"^(?:(?:and|or|then|also|plus|finally|lastly|next|after\s+that)\s+)+(?=\w)", "", text, flags=re.IGNORECASE
    )
    text = clean(re.sub(r"^(?:the|an?|my|our|your|their|its|his|her)\s+(?=\w)", "", text, flags=re.IGNORECASE))
    text = clean(_EVERY_DAY.sub("", text))  # "same Depot each day": the Depot
    if not text or len(text.split()) > MAX_WORDS or not re.search(r"[\w]", text):
        return None
    if re.match(r"(?:i|we|you)\s+\w", text, re.IGNORECASE) or text.lower() in _NOT_NAMES:
        return None
    if "(" in text and ")" not in text and clean(text.split("(")[0]):
        text = clean(text.split("(")[0])  # a bracket the name never closes belongs to what follows, not the name
    located = _NOUN_ON_STREET.fullmatch(text)
    defined = _DEFINED_AS.fullmatch(text)  # "launch pad = Pad": a description, then the place's name
    return located.group("noun") if located else defined.group("name") if defined else text


_EVERY_DAY = re.compile(
    r"^(?:the\s+)?(?:same|usual)\s+(?=\w)|\s+(?:each|every)\s+(?:day|morning|evening|time|trip|route)$|\s+both\s+days$|"
    r"\s+daily$",
    re.IGNORECASE,
)
_ROW_START = re.compile(r"^\s*(?:[-*•]\s+|\d{1,3}[.)]\s+)")
_WHERE_IT_IS = re.compile(
    r"\s*(?:next\s+to|near|nearby|opposite|behind|beside|by\s+the|across\s+from|close\s+to|in\s+front\s+of|"
    r"at\s+the\s+back\s+of|round\s+the\s+corner\s+from|just\s+off|off)\b",
    re.IGNORECASE,
)  # a clause after the name that only says where it is
_DEFINED_AS = re.compile(r"[a-z][a-z ]{1,30}?\s*(?:=|:=|is\s+called|called|named)\s*(?P<name>[A-Z][\w'’ .-]{0,40})")
_NOUN_ON_STREET = re.compile(
    r"(?P<noun>[a-z]{3,})\s+(?:on|in|off|along)\s+(?:the\s+)?[A-Z][\w'.]*(?:\s+[A-Z][\w'.]*){0,3}"
)  # "the depot on Canal St": the place is the depot, the street only says where it is


def _adjective_of_name(prefix: str, introducer: re.Match[str]) -> bool:
    """Whether `prefix` (the words before a noun such as 'Town' or 'Site') is one or two capitalised words
    that belong to the name: 'Old' in 'Old Town Hall'; not 'Visit' or 'From'."""
    words = prefix.split()
    while words and words[0].lower() in {"the", "a", "an", "my", "our", "your", "their", "and", "or", "then"}:
        words = words[1:]
    return (
        bool(_NOUN.fullmatch(introducer.group(0)))
        and introducer.group(0)[:1].isupper()
        and 1 <= len(words) <= 2
        and all(re.fullmatch(r"[A-Z][\w'’.-]*", w) for w in words)
        and not any(_VERBISH.fullmatch(w) or _INTRODUCER.fullmatch(w) for w in words)
    )


_CODED = re.compile(
    r"^(?P<noun>[a-z]{3,}(?:\s+[a-z]{3,})?)\s+(?P<code>[A-Z][A-Z0-9]{0,3})$|"
    r"^(?P<graph>[Vv]ert(?:ex|ices)|[Nn]odes?|[Pp]oints?)\s+(?P<short>[a-z]_?\d{1,3})$|"
    r"^(?P<role>depot|base|warehouse|hub|yard|hq)\s+(?P<name>[A-Z][\w'’-]+(?:\s+[A-Z][\w'’-]+){0,2})$"
)  # "warehouse W", "vertex v_0" / "Vertices v1" (the text's own short names for a graph's points), and
# "depot Northfield": the role, then the name the text uses


def coded(label: str) -> tuple[str, str | None]:
    """'warehouse W' -> ('W', 'warehouse W'): a common noun before a short code describes the place, and the
    code is what the user calls it (and what they write in later sentences and expect in the answer)."""
    match = _CODED.match(label)
    if match is not None and match.group("short"):
        return match.group("short").replace("_", ""), label
    if match is not None and match.group("name"):
        return match.group("name"), label
    if match is None or match.group("noun").split()[0] in _NOT_NOUNS:
        return label, None
    return match.group("code"), label


_NOT_NOUNS = {"and", "then", "also", "visit", "plus", "near", "via"}
_NOT_NAMES = {"and", "or", "the", "it", "them", "at", "is", "here", "there", "this", "that", "coordinates"}
