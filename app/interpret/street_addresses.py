"""Street addresses and named places inside the road tiles' area ("Mannerheimintie 5", "the central railway
station", "Kluuvi shopping centre"), read only when road tiles are configured and resolved offline from the
index built with them (app.roads.addresses). Each place taken is said with the point it was taken as; an
address the index does not have, or has at two different points, is asked about, never guessed. Town names
stay the gazetteer's: a span that is a town is left to it.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from app.interpret.gazetteer import candidates
from app.interpret.inline import attributes, load_units
from app.interpret.places import Place
from app.interpret.realplaces import COMMON
from app.interpret.types import Interpretation
from app.problem.spec import Location, ProblemSpec
from app.roads.addresses import GENERIC, AddressIndex, Point, index_of, normalise

NOTE = "road map index"  # Place.note of a place taken from the index (the gazetteer's say "geonameid ...")
_LETTER = r"[A-ZÄÖÅÉÜ]"
_WORD = r"[\wäöåéü'’-]"
_NUMBER = r"\d{1,4}(?:\s?[A-Za-z](?![\w]))?(?:\s?[-–]\s?\d{1,4}[A-Za-z]?)?"
_ADDRESS = re.compile(
    rf"(?<![\w-])(?P<street>{_LETTER}{_WORD}*(?:\s+{_LETTER}{_WORD}*)?)\s+(?P<number>{_NUMBER})(?![\w.:,]\d)"
)
# how a street's name ends in Finnish, Swedish and English: "Nowherekatu 7" is an address, "Day 2" is not
_STREET_END = re.compile(
    r"(?:katu|tie|kuja|tori|polku|ranta|puistikko|esplanadi|bulevardi|väylä|rinne|gatan|vägen|gränd|torget|"
    r"esplanaden|street|road|avenue|lane|square)$",
    re.IGNORECASE,
)
_GENERIC_NOUN = re.compile(
    r"\b(?:" + "|".join(sorted((re.escape(n) for n in GENERIC), key=len, reverse=True)) + r")\b", re.IGNORECASE
)
_CAPITALISED_BEFORE = re.compile(rf"(?:{_LETTER}{_WORD}+\s+){{1,3}}$")
_TOKEN = re.compile(r"[^\W_][\w'’-]*")
_VAGUE = {"city", "centre", "center", "town", "downtown", "station", "square", "park", "market", "stop", "street"}
_LANDMARK_SHOPS = {"shop=mall", "shop=department_store"}
_MAX_WORDS = 6


@dataclass
class AddressReading:
    """The places taken from the index, what was taken for each, the names it lacks or has twice (asked
    about, never guessed), and the text with every address (and the town they are in) blanked out for the
    readers after."""

    places: list[Place] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    unknown: list[str] = field(default_factory=list)
    ambiguous: list[tuple[str, list[Point]]] = field(default_factory=list)
    rest: str = ""

    def ask(self, settled: frozenset[str] = frozenset()) -> tuple[str | None, list[str], list[str]]:
        """(the question, the names it quotes, the notes for names already asked about). A name in
        `settled` was asked about in the turn before: the reply ('skip it', another place) plans without
        it, and the notes say so."""
        unknown = [n for n in self.unknown if n not in settled]
        ambiguous = [(n, points) for n, points in self.ambiguous if n not in settled]
        left = [n for n in self.unknown if n in settled] + [n for n, _ in self.ambiguous if n in settled]
        notes = [f'I left out "{name}", as the road map does not say which place it is.' for name in left]
        if ambiguous:
            name, points = ambiguous[0]
            options = " or ".join(_described(p) for p in points[:3])
            return (
                f'"{name}" is at {len(points)} different places on the road map: {options}. Which one do you '
                "mean? Give a street address or place that names only one of them, or reply 'skip it' to plan "
                "without it.",
                [name],
                notes,
            )
        if unknown:
            one = len(unknown) == 1
            return (
                f"I could not find {_quoted(unknown)} on the road map of the configured area. Which street "
                f"address or named place {'is it' if one else 'are they'}? You can also give "
                f"{'its' if one else 'each one’s'} latitude and longitude ('{unknown[0]}: lat ..., lon ...'), or "
                f"reply 'skip it' to plan without {'it' if one else 'them'}.",
                unknown,
                notes,
            )
        return None, [], notes


@dataclass
class _Mention:
    start: int
    end: int
    written: str
    points: list[Point]
    known_street: bool = False  # "Mannerheimintie 999": a street of the map, so a place of its area


def _tiles() -> Path | None:
    from app.config import get_settings

    tiles = get_settings().roads_tiles
    return Path(tiles).expanduser() if tiles else None


def _is_town(name: str) -> bool:
    """A span the gazetteer knows as a town ("Helsinki", "Espoo"): the gazetteer's, not the index's."""
    return bool(candidates(name))


def _free(taken: list[_Mention], start: int, end: int) -> bool:
    return all(end <= m.start or start >= m.end for m in taken)


def _addresses(text: str, index: AddressIndex, out: list[_Mention]) -> None:
    """'Mannerheimintie 5', 'Eteläinen Rautatiekatu 8': a known street (or a name ending like a street's)
    and a house number."""
    for match in _ADDRESS.finditer(text):
        street, number = match.group("street"), match.group("number")
        words = street.split()
        if len(words) == 2 and not index.is_street(normalise(street)):  # "Visit Mannerheimintie 5"
            words = words[1:]
        name = " ".join(words)
        start = match.start("street") + len(street) - len(name)
        known = index.is_street(normalise(name))
        if not known and not _STREET_END.search(name):
            continue
        written = f"{name} {number}"
        if _free(out, start, match.end()):
            out.append(_Mention(start, match.end(), written, index.look_up(written), known_street=known))


def _generic(text: str, index: AddressIndex, out: list[_Mention]) -> None:
    """'Kluuvi shopping centre', 'Kamppi shopping centre': a name and the kind of place it is, in English."""
    for noun in _GENERIC_NOUN.finditer(text):
        before = _CAPITALISED_BEFORE.search(text, 0, noun.start())
        if before is None:
            continue
        words = list(re.finditer(r"\S+", before.group(0)))
        while words and words[0].group(0).lower() in COMMON:
            words = words[1:]  # "Visit Kluuvi shopping centre"
        name = " ".join(w.group(0) for w in words)
        if not name or _is_town(name):
            continue  # "Tampere cathedral": the town is the gazetteer's
        start = before.start() + words[0].start()
        written = text[start : noun.end()]
        if _free(out, start, noun.end()):
            out.append(_Mention(start, noun.end(), written, index.look_up(written)))


def _acceptable(words: list[str], after_the: bool, points: list[Point]) -> bool:
    """A span of the text that is a name in the index and reads as one: capitalised (or after 'the' and of
    two words or more), not only ordinary words, not a town, and one word only for a landmark."""
    if not (words[0][0].isupper() or (after_the and len(words) >= 2)):
        return False
    if all(w.lower() in COMMON or w.lower() in _VAGUE for w in words):
        return False  # "the city center", "Day"
    if _is_town(" ".join(words)):
        return False
    if len(words) == 1:  # "Ateneum", "Kiasma", "Stockmann"; not a shop or a person's name ("Olivia", "Happy")
        best = points[0]
        kind = best.kind
        landmark = kind.split("=")[0] in {"railway", "public_transport", "place", "tourism", "historic"}
        return len(words[0]) >= 4 and (landmark or kind in _LANDMARK_SHOPS)
    return True


def _names(text: str, index: AddressIndex, out: list[_Mention]) -> None:
    """Names in the index, longest first: 'the central railway station', 'Helsinki railway station',
    'Ateneum'. Every span of up to six words is asked of the index at once."""
    tokens = list(_TOKEN.finditer(text))

    def span(i: int, length: int) -> tuple[int, int] | None:
        start, end = tokens[i].start(), tokens[i + length - 1].end()
        return None if re.search(r"[,;:()\n]|\.\s", text[start:end]) else (start, end)

    spans = {
        (i, n): where
        for i in range(len(tokens))
        for n in range(1, min(_MAX_WORDS, len(tokens) - i) + 1)
        if tokens[i].group(0)[0].isupper() or (i > 0 and tokens[i - 1].group(0).lower() == "the")
        if (where := span(i, n)) is not None
    }
    keys = index.named(normalise(text[a:b]) for a, b in spans.values())
    i = 0
    while i < len(tokens):
        for length in range(min(_MAX_WORDS, len(tokens) - i), 0, -1):
            where = spans.get((i, length))
            if where is None or not _free(out, *where):
                continue
            key = normalise(text[where[0] : where[1]])
            if key not in keys:
                continue
            after_the = i > 0 and tokens[i - 1].group(0).lower() == "the"
            words = [t.group(0) for t in tokens[i : i + length]]
            if _acceptable(words, after_the, keys[key]):
                out.append(
                    _Mention(where[0], where[1], text[where[0] : where[1]], index.look_up(text[where[0] : where[1]]))
                )
                i += length - 1
                break
        i += 1


def _described(point: Point) -> str:
    return f"{point.describe()} ({point.lat:.4f}, {point.lon:.4f})"


def _quoted(names: list[str]) -> str:
    quoted = [f'"{n}"' for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


_BASES = (
    "depot|shop|office|warehouse|home|base|yard|hq|store|bakery|hotel|hub|kitchen|studio|garage|workshop|"
    "flat|apartment|house|school|restaurant|cafe|café"
)
_BASE_BEFORE = re.compile(
    rf"\b(?:the|our|my)\s+(?P<noun>(?:\w+\s+)?(?:{_BASES}))\s*(?:,|\(|:|\bat\b|\bon\b|\bin\b|\bis\s+at\b)\s*$",
    re.IGNORECASE,
)
_ROW_NOISE = re.compile(r"^[\s|*•·>-]*(?:\d{1,3}[.)]\s+)?|[\s|*•·:;,()–-]+$")
_ROW_LINK = re.compile(r"[\s|:;,()–-]+(?:(?:is|lives|works|at|on)\s+)*$", re.IGNORECASE)


def _line(text: str, mention: _Mention) -> tuple[int, int]:
    start = text.rfind("\n", 0, mention.start) + 1
    end = text.find("\n", mention.end)
    return start, len(text) if end < 0 else end


def _row_name(
    text: str, mention: _Mention, mentions: list[_Mention], towns: frozenset[str]
) -> tuple[str, tuple[int, int]] | None:
    """The name a row gives its address ("- Anna: Kaivokatu 1", "| depot | Mannerheimintie 5 | 0 |", "Cafe
    Sofia, Pohjoisesplanadi 33", "Ben (Aleksanterinkatu 52)"), with where it is: the row's only address,
    written after at most four words that are capitalised or a base ('depot'); after it, nothing but a
    postcode and town, or (in a table) the row's other cells."""
    line_start, line_end = _line(text, mention)
    if sum(1 for m in mentions if line_start <= m.start < line_end) != 1:
        return None
    after = text[mention.end : line_end]
    for town in towns:
        after = re.sub(rf"(?:\b\d{{5}}\s+)?\b{re.escape(town)}\b", " ", after)
    table = text[line_start:line_end].lstrip().startswith("|")
    if re.search(r"\w", after) and not table and not re.match(r"\s*[,;:(–-]\s*[^,;]*\d", after):
        return None  # "Anna: Kaivokatu 1 is where we park": more than a name, its address and their numbers
    if table:  # the cell before the address's: "| Anna | Kaivokatu 1 | 4 |"
        cell = text.rfind("|", line_start, mention.start)
        previous = text.rfind("|", line_start, cell) if cell > line_start else -1
        if previous < 0:
            return None  # the address is the row's first cell: the table reader names the row
        line_start, before = previous + 1, text[previous + 1 : cell]
    else:
        before = _ROW_LINK.sub("", text[line_start : mention.start])
    lead = _ROW_NOISE.match(before)
    start = line_start + (lead.end() if lead else 0)
    name = text[start : line_start + len(before)].strip()
    words = name.split()
    if not 1 <= len(words) <= 4 or re.search(r"[^\w\s&'’.-]", name):
        return None
    bases = re.compile(rf"^(?:{_BASES})$", re.IGNORECASE)
    if not all(w[0].isupper() or bases.match(w) for w in words) or all(
        w.lower() in COMMON and not bases.match(w) for w in words
    ):
        return None  # "Start at": words of a sentence, no name
    return name, (start, start + len(name))


def _row_rest(text: str, mention: _Mention, mentions: list[_Mention], named: bool) -> str | None:
    """What a list row says after its address ("- Kaivokatu 1: 4 boxes, 10 min"), when the row is the
    address's own: its only address, with only a bullet (or the row's name) before it. None in prose and
    tables (the table reader reads its cells)."""
    line_start, line_end = _line(text, mention)
    row = text[line_start:line_end]
    if row.lstrip().startswith("|") or sum(1 for m in mentions if line_start <= m.start < line_end) != 1:
        return None
    lead = _ROW_NOISE.match(text[line_start : mention.start])
    if not named and (lead is None or lead.end() != mention.start - line_start):
        return None
    rest = text[mention.end : line_end]
    return rest if re.search(r"\d", rest) else None


def read_street_addresses(text: str, placed: Callable[[str], bool] | None = None) -> AddressReading | None:
    """The addresses and named places of the tiles' area in `text`, or None when no road tiles (or no index
    beside them) are configured: then nothing is read here and the other readers see the text unchanged.
    A name `placed` says another reader has already put somewhere ("Kamppi shopping centre: lat 60.1688,
    lon 24.9320") is theirs."""
    tiles = _tiles()
    if tiles is None:
        return None
    index = index_of(tiles)
    if index is None:
        return None
    towns = index.towns()
    mentions: list[_Mention] = []
    _addresses(text, index, mentions)
    _generic(text, index, mentions)
    _names(text, index, mentions)
    if placed is not None:
        mentions = [m for m in mentions if not placed(m.written)]
    out = AddressReading(rest=text)
    if not mentions:
        return out
    if not any(m.points or m.known_street for m in mentions):
        return out  # "Greenway School", "Grand Palm Hotel" and nothing of the map: a request about elsewhere
    mentions.sort(key=lambda m: m.start)
    out.unknown = list(dict.fromkeys(m.written for m in mentions if not m.points))
    out.ambiguous = list({m.written: m.points for m in mentions if len(m.points) > 1}.items())
    seen: dict[str, Place] = {}
    spans = [(m.start, m.end) for m in mentions]
    for mention in mentions:
        if len(mention.points) != 1:
            continue
        written = re.sub(r"^the\s+", "", mention.written, flags=re.IGNORECASE)
        written = written[0].upper() + written[1:]
        named = _row_name(text, mention, mentions, towns)
        label = named[0] if named else written
        point = mention.points[0]
        place = seen.get(label.casefold())
        if place is None:
            place = Place(label=label, lat=point.lat, lon=point.lon, note=NOTE)
            place.aliases |= {mention.written, written, f"the {written}"} - {label}
            seen[label.casefold()] = place
            out.places.append(place)
            said = f"{label}: {written}" if named else label
            out.notes.append(f"{said} taken as {_described(point)}.")
        if named:
            spans.append(named[1])
        row_rest = _row_rest(text, mention, mentions, named is not None)
        if row_rest is not None:  # "- Kaivokatu 1: 4 boxes": the row's amount, window and service time
            attributes(place, row_rest, [], None, units=frozenset(load_units(text)))
        base = _BASE_BEFORE.search(text, 0, mention.start)
        if base is not None and not named:  # "from our shop at Mannerheimintie 5": the shop is there
            noun = base.group("noun")
            place.aliases |= {noun, f"the {noun}", f"our {noun}", f"my {noun}"}
    rest = list(text)
    for start, end in spans:
        rest[start:end] = " " * (end - start)
    blanked = "".join(rest)
    for town in sorted(towns, key=len, reverse=True):  # "Mannerheimintie 5, 00100 Helsinki": where, not a stop
        blanked = re.sub(rf"(?:\b\d{{5}}\s+)?\b{re.escape(town)}\b", lambda m: " " * len(m.group(0)), blanked)
    out.rest = blanked
    return out


_TAKEN = re.compile(r"^(?P<label>.+?)(?:: .+?)? taken as .+ \((?P<lat>-?\d+\.\d{4}), (?P<lon>-?\d+\.\d{4})\)\.$")


def pin_to_index(model: ProblemSpec, builtin: Interpretation) -> tuple[ProblemSpec, list[str]]:
    """The model's reading with its places that the built-in reading took from the road map's index put at
    the index's points (a model guesses where "Mannerheimintie 5" is; the index knows), and the built-in's
    words for each; places the model gave on a plane, or that the index did not give, are left as they are."""
    if builtin.spec is None:
        return model, []
    theirs = {loc.label.casefold(): loc for loc in builtin.spec.locations}
    taken: dict[str, tuple[Location, str]] = {}
    for note in builtin.notes:
        match = _TAKEN.match(note)
        known = theirs.get(match.group("label").casefold()) if match else None
        if match and known is not None and known.lat is not None and known.lon is not None:
            if (f"{known.lat:.4f}", f"{known.lon:.4f}") == (match.group("lat"), match.group("lon")):
                taken[known.label.casefold()] = (known, note)
    locations, notes = [], []
    for loc in model.locations:
        hit = taken.get(loc.label.casefold())
        if hit is not None and loc.lat is not None and loc.lon is not None:
            loc = loc.model_copy(update={"lat": hit[0].lat, "lon": hit[0].lon})
            notes.append(hit[1])
        locations.append(loc)
    if not notes:
        return model, []
    return model.model_copy(update={"locations": locations}), notes
