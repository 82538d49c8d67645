"""Vehicles of their own: "two vans that carry 10 crates and one truck for 30", "Van A (cap 12), Van B (cap
20)", "a refrigerated van for 8"; and reloads: "the van can go back to the depot to reload".

Each vehicle is named as the request names it (the answer and its routes use the names): a named vehicle
keeps its name ("Van A"), a counted one is its noun, numbered when there are several ("van 1", "van 2"), with
the words that describe it ("refrigerated van"). The text has already had number words turned into digits.
Whether the vehicles make a fleet problem (routes.vehicles) is decided when the spec is built
(app/interpret/fleet_spec.py): vans all alike stay a count and one capacity.
"""

from __future__ import annotations

import re
from collections import Counter

from app.interpret.clauses import sentence_around
from app.interpret.facts import Facts, Prose, VehicleWords
from app.interpret.fleet_table import fleet_rows

VEHICLE = (
    r"(?:vans?|trucks?|lorr(?:y|ies)|cars?|vehicles?|cargo[ -]bikes?|bikes?|motorbikes?|scooters?|minibus(?:es)?|"
    r"buses|bus|tankers?|pickups?|trailers?)"
)
_STOP = r"(?:that|which|who|each|can|could|and|or|with|for|of|the|a|an|to|at|in|on|we|have|has|are|is|one)"
_CARRIES = (
    r"(?:(?:that|which|each)\s+)?(?:can\s+|could\s+|each\s+|will\s+)*(?:carr(?:y|ies|ying)|hold(?:s|ing)?|"
    r"tak(?:e|es|ing)|fits?|loads?|"
    r"has\s+(?:a\s+)?(?:capacity|room)\s+(?:of|for)|with\s+(?:a\s+)?(?:capacity|room|space)\s+(?:of|for)|"
    r"(?:has\s+|with\s+)?(?:a\s+)?capacity(?:\s+of)?|for|of)\s*[:=]?\s*(?:up\s+to\s+|at\s+most\s+|max(?:imum)?\s+)?"
)
_GROUP = re.compile(
    rf"(?<![\w.,:/-])(?P<n>\d+|an?)\s+(?P<traits>(?:(?!{_STOP}\b|{VEHICLE}\b)[a-z][a-z-]*\s+){{0,2}}?)"
    rf"(?P<noun>{VEHICLE})\b\s*(?:\([^)]*\)\s*)?,?\s*{_CARRIES}(?P<cap>\d+(?:\.\d+)?)(?![\d:])",
    re.IGNORECASE,
)  # "2 vans that carry 10 crates", "1 truck for 30", "a refrigerated van with a capacity of 8"
LOAD = r"(?:crates?|boxes|box|pallets?|parcels?|packages?|seats?|tonnes?|tons?|kg|items?|cases?|bags?|cylinders?)"
_SIZED = re.compile(
    rf"(?<![\w.,:/-])(?P<n>\d+|an?)\s+(?P<cap>\d+(?:\.\d+)?)[\s-]*{LOAD}\s+"
    rf"(?P<traits>(?:(?!{_STOP}\b|{VEHICLE}\b)[a-z][a-z-]*\s+){{0,2}}?)(?P<noun>{VEHICLE})\b",
    re.IGNORECASE,
)  # "1 20-crate truck", "2 6-pallet vans"
_PERSON = re.compile(
    rf"(?<![\w-])(?<![A-Z][a-z]\s)(?<![A-Z][a-z]{{2}}\s)(?<![A-Z][a-z]{{3}}\s)(?<![A-Z][a-z]{{4}}\s)(?P<name>[A-Z][a-z]+)"
    rf"\s*\((?P<inside>[^()]*\b(?i:{VEHICLE})\b[^()]*\d[^()]*)\)"
)  # "Tom (van, 10 crates, 7-15)": a driver and the vehicle they drive; not "Oak Avenue (bus shelter)"
_INSIDE_CAP = re.compile(rf"(?<![\d:.-])(?P<cap>\d+(?:\.\d+)?)\s*{LOAD}\b", re.IGNORECASE)
_NAMED = re.compile(
    rf"(?<![\w-])(?P<name>(?i:{VEHICLE})\s+(?:[A-Z]\b|\d{{1,3}}\b(?![.,:]\d)|[A-Z][a-z]+\b)|[A-Z][a-z]+(?:\s+[A-Z][a-z]+)?"
    rf"\s+(?i:{VEHICLE})\b)\s*(?:\(\s*(?i:cap(?:acity)?\.?|carries|max(?:imum)?|load)?\s*[:=]?\s*(?P<cap>\d+(?:\.\d+)?)"
    rf"(?![\d:])[^)]*\)|[:,-]?\s*(?i:{_CARRIES}|cap\.?\s*[:=]?\s*)(?P<cap2>\d+(?:\.\d+)?)(?![\d:])|"
    rf"\s*[:–-]\s*(?P<cap3>\d+(?:\.\d+)?)\s*(?i:{LOAD})\b)"
)  # "Van A (cap 12)", "Truck 2 carries 20", "the Blue Van: capacity 14", "Van 1 - 10 crates"
_NOT_A_NAME = re.compile(r"^(?:The|A|An|Our|My|One|Each|Every|Both|All|Only|Two|Three|And|Plus|Then)\s", re.I)


def _traits(words: str) -> tuple[str, ...]:
    return tuple(w.lower() for w in words.split() if w)


def _singular(noun: str) -> str:
    low = noun.lower()
    for plural, one in (("lorries", "lorry"), ("buses", "bus"), ("minibuses", "minibus")):
        if low == plural:
            return one
    return low[:-1] if low.endswith("s") and not low.endswith("ss") and low != "bus" else low


def read_vehicles(prose: Prose) -> Facts:
    """Vehicles with their own capacity, named or counted, in the order said."""
    text = prose.text
    found: list[tuple[int, VehicleWords]] = []
    taken: list[tuple[int, int]] = []
    for match in _NAMED.finditer(text):
        name = " ".join(match.group("name").split())
        if _NOT_A_NAME.match(name + " "):
            name = name.split(None, 1)[1]  # "The Blue Van" is the Blue Van; "Each van" names none
            if re.fullmatch(VEHICLE, name, re.IGNORECASE):
                continue
        cap = float(match.group("cap") or match.group("cap2") or match.group("cap3"))
        words = name.split()
        traits = _traits(" ".join(words[:-1])) if re.fullmatch(VEHICLE, words[-1], re.I) else ()
        found.append((match.start(), VehicleWords(name=name, capacity=cap, traits=traits, named=True)))
        taken.append(match.span())
    for match in _PERSON.finditer(text):
        if any(a <= match.start() < b for a, b in taken):
            continue
        cap_said = _INSIDE_CAP.search(match.group("inside"))
        capacity = float(cap_said.group("cap")) if cap_said else None
        if capacity is None and not re.search(r"\d\s*(?:-|–|to)\s*\d", match.group("inside")):
            continue  # "Dave (van 3, reg. KT19 XWB)": which van he drives, no capacity or shift of its own
        if prose.book.find(match.group("name")) is not None:
            continue  # a place's note in brackets
        found.append((match.start(), VehicleWords(name=match.group("name"), capacity=capacity, named=True)))
        taken.append(match.span())
    groups: list[tuple[int, str, int, tuple[str, ...], float]] = []
    for match in [*_GROUP.finditer(text), *_SIZED.finditer(text)]:
        if any(a <= match.start("noun") < b for a, b in taken):
            continue
        taken.append(match.span())
        n = 1 if match.group("n").lower() in ("a", "an") else int(match.group("n"))
        if not 1 <= n <= 50:
            continue
        noun = _singular(match.group("noun"))
        groups.append((match.start(), noun, n, _traits(match.group("traits")), float(match.group("cap"))))
    per_noun: Counter[tuple[str, tuple[str, ...]]] = Counter()
    for _, noun, n, traits, _ in groups:
        per_noun[(noun, traits)] += n
    numbered: Counter[tuple[str, tuple[str, ...]]] = Counter()
    for at, noun, n, traits, cap in groups:
        base = " ".join([*traits, noun])
        for _ in range(n):
            numbered[(noun, traits)] += 1
            name = base if per_noun[(noun, traits)] == 1 else f"{base} {numbered[(noun, traits)]}"
            found.append((at, VehicleWords(name=name, capacity=cap, traits=traits)))
    for row in fleet_rows(text):  # a fleet table: one vehicle a row
        amount = re.match(r"\s*(\d+(?:\.\d+)?)", row.cells.get("capacity", ""))
        at = text.find(row.name)
        named = bool(re.search(r"[A-Z0-9]", row.name)) and not re.fullmatch(VEHICLE, row.name, re.IGNORECASE)
        capacity = float(amount.group(1)) if amount else None
        found.append((at, VehicleWords(name=row.name, capacity=capacity, named=named)))
    found.sort(key=lambda pair: pair[0])
    names = Counter(v.name.casefold() for _, v in found)
    vehicles = [v for _, v in found]
    if any(count > 1 for count in names.values()):  # "Van A (cap 12) ... Van A carries 12": said twice, one van
        first: dict[str, VehicleWords] = {}
        for v in vehicles:
            first.setdefault(v.name.casefold(), v)
        vehicles = list(first.values())
    return Facts(vehicles=vehicles)


_RELOADS = re.compile(
    r"\b(?:(?:go|come|head|return|drive|get)s?\s+back|returns?|goes\s+back|comes\s+back)\s+(?:\w+\s+){0,5}?to\s+"
    r"(?:re-?load|re-?fill|re-?stock|load\s+(?:up\s+)?again|pick\s+up\s+more|top\s+up)|"
    r"\bre-?load(?:s|ing|ed)?\s+(?:and|then)\s+(?:go|head|set)\w*\s+(?:out\s+)?again|"
    r"\b(?:can|may|could|is\s+allowed\s+to)\s+re-?load\b|\breloads?\s+(?:is|are)\s+(?:allowed|fine|ok|possible)|"
    r"\bre-?(?:load|fill|stock)(?:s|ing)?\s+(?:again\s+)?(?:at|in|from)\s+(?:the\s+)?\w|"
    r"\b(?:several|multiple|many|more\s+than\s+1)\s+(?:runs|trips|tours|loops|rounds)\b",
    re.IGNORECASE,
)
_NO_RELOAD = re.compile(r"\b(?:no|not|never|can'?t|cannot|can\s+not|without)\b[^.;\n]{0,20}$", re.IGNORECASE)


def read_reloads(prose: Prose) -> Facts:
    """The sentence saying a vehicle may go back to reload and go out again, unless it is denied."""
    for match in _RELOADS.finditer(prose.text):
        if _NO_RELOAD.search(prose.text[max(0, match.start() - 30) : match.start()]):
            continue  # "no need to go back to reload", "it cannot return to reload"
        return Facts(reloads=" ".join(sentence_around(prose.text, match.start(), match.end()).split()))
    return Facts()
