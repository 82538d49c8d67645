"""Finding real place names in prose ("from Chicago through Milwaukee, Columbus (Ohio) and St. Louis").

Runs of capitalised words are looked up in the gazetteer, longest first; a country or state written just
after a name ("Columbus (Ohio)", "Paris, France") is its qualifier, not another stop. Words that start a
sentence and are ordinary English ("Planning", "Fly", "Both") are not taken for towns.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from app.interpret.gazetteer import candidates, fold, holds, index, is_region

COMMON = set(
    """a about above after again all also am an and any are as at back base be before best between both but by
    can city cities could day days depot do does each either end every few first fly for from get go going great
    have he her here home hotel how i if in into is it its just last leave let like make many may me minimize
    more most must my need next no not now of on once one only or order other our out over per plan planning
    please plus return road round route routes same she should shortest so some start stay still stop stops such
    take than thanks that the their them then there these they this those through to today tomorrow tour trip
    trips two up us use via visit want was way we week well what when where which while who why will with would
    yes you your monday tuesday wednesday thursday friday saturday sunday january february march april june july
    august september october november december drive driving flight fly flying straight line great circle
    distance distances total kilometers km miles crow flies between both separate each minimise minimize
    note next finally afterwards then first second third also actually ok okay hi hello dear team morning evening
    night weekend north south east west central new old big little add remove drop make now also thanks sorry
    actually instead lets what how why can could use keep change move swap put include allow set allowed give
    show find tell help need want""".split()
)
_TOKEN = re.compile(r"[^\W\d_][\w'’.-]*|\S")  # any script's letters: 'Łódź' is a word, not three symbols
_CONNECTORS = {
    "de",
    "la",
    "le",
    "del",
    "der",
    "am",
    "upon",
    "on",
    "sur",
    "di",
    "da",
    "do",
    "dos",
    "das",
    "of",
    "en",
    "im",
    "an",
    "y",
    "les",
    "los",
    "el",
}


@dataclass(frozen=True)
class Mention:
    """A place name as written, its qualifier (country/state) if any, and where it is in the text."""

    name: str
    qualifier: str | None
    start: int
    end: int


def _qualifier_after(text: str, end: int, name: str) -> tuple[str | None, int]:
    """'(Ohio)' or ', France' right after a name, when it names a country or state (or says 'the city'). After a
    comma the region must hold a town of that name: in "Sydney, Victoria, Melbourne" Victoria is a stop, and in
    "Akure, Benin City" Benin City is a town, not the country."""
    paren = re.match(r"\s*\(([^()]{1,40})\)", text[end:])
    if paren:
        inner = paren.group(1).strip()
        if is_region(inner) or re.search(r"\bcity\b", inner, re.IGNORECASE):
            return inner, end + paren.end()
        return None, end + paren.end()
    comma = re.match(r",\s*([A-Z][\w.]*(?:\s+[A-Z][\w.]*)?)", text[end:])
    if comma:
        region = comma.group(1).rstrip(".")  # "Portland, Oregon." ends a sentence; the full stop is not the state's
        two_words = region if is_region(region) else region.split()[0] if " " in region else None
        if (
            two_words
            and is_region(two_words)
            and holds(two_words, name)
            and not (two_words != region and candidates(region))
        ):
            return two_words, end + comma.start(1) + len(two_words)
    return None, end


def _sentence_start(text: str, position: int) -> bool:
    before = text[:position].rstrip(" \t\"'“(*-")
    return not before or before[-1] in ".!?:\n"


_ABBREVIATIONS = {"st.", "mt.", "ft.", "dr.", "pt.", "s.", "n.", "e.", "w.", "ste.", "st-", "sta."}


def _run_end(tokens: list[tuple[str, int, int]], i: int) -> int:
    """The index after the run of capitalised words (and name connectors) that starts at token i."""
    j = i
    while j < len(tokens) and (tokens[j][0][0].isupper() or (j > i and tokens[j][0].lower() in _CONNECTORS)):
        j += 1
        if tokens[j - 1][0].endswith(".") and tokens[j - 1][0].lower() not in _ABBREVIATIONS:
            break  # "Manchester. Split the cities": a sentence ends the name
    while j > i + 1 and not tokens[j - 1][0][0].isupper():
        j -= 1
    return j


def _names_something(word: str) -> bool:
    """A capitalised word that is no ordinary English word (nor "I'll", "We're"): part of a name."""
    if re.match(r"(?:I|We|You|They|It|He|She|Let|That|There|What)['’]", word):
        return False
    return word.lower().rstrip(".,;:") not in COMMON and word.lower() not in _CONNECTORS and len(word) > 2


_CALENDAR = {
    *("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday"),
    *("mon", "tue", "tues", "wed", "thu", "thur", "thurs", "fri", "sat", "sun"),
    *("january", "february", "march", "april", "may", "june", "july", "august", "september", "october"),
    *("november", "december", "jan", "feb", "mar", "apr", "jun", "jul", "aug", "sep", "sept", "oct", "nov", "dec"),
}  # "two day trips (Mon + Tue)": a day, not the town of Mon in India


_IMPERATIVE_OBJECT = re.compile(r"\s+(?:the|a|an|my|our|your|this|these|those|it|them|all|each|every|me|us)\b", re.I)
_FOLLOWS_IN_A_LIST = re.compile(r"\s*(?:[,;:)(/]|\band\b|\bor\b|\bto\b|\bthen\b|\bvia\b|$|\.\s|\n)")


_SIGN_OFF = re.compile(
    r"(?:^|[\n.!?]\s*|,\s*)(?:cheers|thanks(?:\s+a\s+lot)?|thank\s+you(?:\s+(?:so|very)\s+much)?|many\s+thanks|"
    r"(?:kind\s+|best\s+|warm\s+)?regards|best(?:\s+wishes)?|viele\s+grü(?:ß|ss)e|liebe\s+grü(?:ß|ss)e|grü(?:ß|ss)e|"
    r"saludos|merci(?:\s+beaucoup)?|cordialement|ta|love|bye|tschüss|ciao|obrigad[oa]|gracias|greetings|gru(?:ß|ss)|"
    r"warmly|warm\s+wishes|all\s+the\s+best|sincerely|yours(?:\s+truly|\s+faithfully)?|pozdrawiam|dziękuję|arigato|"
    r"dhanyavaad|danke|thanking\s+you|with\s+regards|regds|thanks\s+(?:&|and)\s+regards)\b"
    r"[\s,!.:)]*"
    r"[^\n]{0,60}(?:\n[^\n]{0,60}){0,2}\s*$",
    re.IGNORECASE,
)  # "Cheers, Gareth", "Viele Grüße\nSabine Krüger, Marketing": who wrote it, not where to go


_GREETING = re.compile(
    r"^\s*(?:respected|dear|hello|hi|hey|good\s+(?:morning|afternoon|evening))\s+(?:sir|madam|sir\s*/\s*madam|"
    r"madam\s*/\s*sir|team|all|colleagues?|friends?)\b[^\n]{0,20}\n",
    re.IGNORECASE,
)  # "Respected Sir/Madam,": a salutation, not a place called Respected Sir


def without_sign_off(text: str) -> str:
    """The message without its salutation and its closing greeting and signature (at most three short lines
    at its end)."""
    text = _GREETING.sub("\n", text, count=1)
    match = _SIGN_OFF.search(text, max(0, len(text) - 200))
    return text[: match.start()] if match else text


def unknown_names(text: str) -> list[str]:
    """Runs of capitalised words that look like a place's name but are no place the gazetteer knows, even in
    part ("Glenvarrow Springs": a town that is not in the gazetteer, not the Springs in South Africa)."""
    unknown: list[str] = []
    find_places(without_sign_off(text), unknown)
    calendar = [n for n in unknown if all(w.lower() in _CALENDAR | _CONNECTORS for w in re.findall(r"[\w']+", n))]
    codes = [n for n in unknown if re.search(r"\d", n)]  # "flight numbers are EZY2511 and FR 9043": codes
    return [n for n in dict.fromkeys(unknown) if n not in calendar and n not in codes]  # "on Sat and Sun": days


def find_places(text: str, unknown: list[str] | None = None) -> list[Mention]:
    """Every gazetteer place named in the text, in order (a repeated name is returned each time). A run of
    capitalised words is taken whole or not at all: a known town inside a longer unknown name is no mention
    of that town; such runs are added to `unknown` when given."""
    index()
    tokens = [(m.group(0), m.start(), m.end()) for m in _TOKEN.finditer(text)]
    found: list[Mention] = []
    i = 0
    run_start, run_end = 0, 0
    while i < len(tokens):
        word, start, _ = tokens[i]
        if not word[0].isupper():
            i += 1
            continue
        if i >= run_end:
            run_start, run_end = i, _run_end(tokens, i)
        best = None
        region_end = 0
        for length in range(min(5, len(tokens) - i), 0, -1):
            span = tokens[i : i + length]
            if not span[-1][0][0].isupper() or any(
                not (w[0].isupper() or w.lower() in _CONNECTORS or w == "-") for w, _, _ in span
            ):
                continue
            name = text[span[0][1] : span[-1][2]].rstrip(".,;:")
            if name.endswith("'s"):
                continue
            if length == 1 and (name.lower() in COMMON or len(name) < 3 or (name.isupper() and len(name) <= 3)):
                if _sentence_start(text, start) or name.lower() in COMMON or name.isupper():
                    continue
            if re.match(r"(?:I|We|You|They|It|Let)['’]", name) or (length == 1 and name.lower() in _CALENDAR):
                continue
            if length == 1 and _sentence_start(text, start) and _IMPERATIVE_OBJECT.match(text, span[-1][2]):
                continue  # "Split the cities over two days": a verb opening the sentence, not Split in Croatia
            if length == 1 and _sentence_start(text, start) and not _FOLLOWS_IN_A_LIST.match(text, span[-1][2]):
                if not any(fold(c.name) == fold(name) and c.population >= 100_000 for c, _ in candidates(name)):
                    continue  # "Pub quiz argument, ...": a sentence's first word, not a small town's name
            big_city = any(c.population >= 1_000_000 for c, _ in candidates(name))  # "New York": the city
            if is_region(name) and not any(p for _, p in candidates(name)) and not big_city:
                if length >= 2:
                    region_end = i + length  # "not the one in South Africa": the country, and no town "Africa"
                    break
                continue
            if candidates(name):
                best = (name, span[-1][2] - (len(text[span[0][1] : span[-1][2]]) - len(name)))
                break
        if region_end:
            i = region_end
            continue
        if best is not None:
            outside = [w for w, b, e in tokens[run_start:run_end] if e <= start or b >= best[1]]
            if any(_names_something(w) for w in outside):
                if unknown is not None:
                    unknown.append(text[tokens[run_start][1] : tokens[run_end - 1][2]].rstrip(".,;:"))
                i = run_end  # "Glenvarrow Springs": the run names one place, and not the town "Springs"
                continue
        if best is None:
            if unknown is not None and i == run_end - 1 and not any(m.start >= tokens[run_start][1] for m in found):
                run = text[tokens[run_start][1] : tokens[run_end - 1][2]].rstrip(".,;:")
                words = [w for w, _, _ in tokens[run_start:run_end]]
                listed = re.search(r"(?:,|\band|\bor|:)\s*$", text[: tokens[run_start][1]]) or re.match(
                    r"\s*(?:,|\band\b|\bor\b)", text[tokens[run_end - 1][2] :]
                )
                if (
                    listed
                    and all(_names_something(w) or w.lower() in _CONNECTORS for w in words)
                    and found
                    and not is_region(run)
                ):
                    unknown.append(run)  # "Stuttgart, Nuremberg, Hintertupfingen, Leipzig": a listed town nobody knows
            i += 1
            continue
        name, end = best
        qualifier, after = _qualifier_after(text, end, name)
        found.append(Mention(name=name, qualifier=qualifier, start=start, end=end))
        while i < len(tokens) and tokens[i][1] < after:
            i += 1
    return found
