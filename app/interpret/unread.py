"""Sentences that state a constraint the readers could not read: "250 km is the most I can drive in a day",
"B must be done first", "never more than 3 coffee breaks a day", "avoid the motorway".

The rule is never a silent guess: a fact in the request is read into the spec, asked about, or reported as
not understood. Each sentence with a constraint cue (a limit word next to a number, an order word next to a
place, a prohibition) is read again on its own; when the readers find nothing of that kind in it, the
interpretation says so in a note, quoting the sentence, instead of planning as if it had not been written.
Clauses count on their own: "make it 3 days and keep each day to 10 km or less" reads the days, and the
limit is still reported when the sentence read without it says the same.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass, replace

from app.interpret.defaults import without_restatements
from app.interpret.locations import without_examples
from app.interpret.mentions import find_mentions
from app.interpret.places import PlaceBook
from app.interpret.reading import prepare, read_facts, read_only, read_removals
from app.interpret.weekdays import weekdays_as_days

MAX_NOTES = 3
MAX_CHECKS = 20  # sentences re-read per message, so a long message costs a bounded amount of work
MAX_SENTENCE = 300  # longer "sentences" are lists or pasted data, which the location readers own
_ANY_CUE = re.compile(
    r"\b(?:breaks?|pause|shifts?|works?|duty|lunch|refrigerated|fridge|chilled|frozen|certified|licensed|qualified|"
    r"equipped|only|re-?load\w*|re-?fill\w*|"
    r"than|least|most|up\s+to|max\w*|min\w*|limit\w*|capped|exceed\w*|above|over|under|below|beyond|within|"
    r"tops?|or\s+(?:less|fewer)|before|after|first|last|prior|ahead|earlier|later|followed|preced\w*|same|together|"
    r"separate\w*|avoid\w*|off|allowed|forbidden|prohibited|must|mustn'?t|may|never|can'?t|cannot|can\s+not|"
    r"capacit\w*|day|(?:mon|tues|wednes|thurs|fri|satur|sun)day)\b",
    re.IGNORECASE,
)  # a cheap first look at the raw sentence: one of these words, or no cue can follow
_SPLIT = re.compile(r"(?<=[.!?])(?<!\bSt\.)(?<!\bMt\.)(?<!\bDr\.)(?<!\bMr\.)(?<!\bMrs\.)(?<!\bMs\.)(?<!\bNo\.)\s+|\n+")
_LIMIT = re.compile(
    r"\b(?:more\s+than|less\s+than|fewer\s+than|at\s+(?:most|least)|up\s+to|maxim(?:um|al)|max|minim(?:um|al)|"
    r"limit\w*|capped|exceed\w*|(?:longer|shorter|further|farther|greater|higher)\s+than|above|"
    r"over(?!\s+(?:the|\d+\s+(?:days?|nights?|weeks?)|days?\s*\d))|under|below|"
    r"beyond|within|top)\b[^.!?\d]{0,25}\d|"
    r"\d[^.!?]{0,25}\b(?:or\s+(?:less|fewer|under|below)|tops|at\s+(?:the\s+)?most|max(?:imum)?|the\s+most|limit)\b|"
    r"\bcapacit\w*\b[^.!?\d]{0,25}\d",
    re.IGNORECASE,
)  # a limit word next to a number: "never more than 3 stops", "250 km is the most I can drive"
_ORDER = re.compile(  # a weekday too: read alone, "X is Wednesday only" keeps its weekday
    r"\b(?:before|after|first|last|prior\s+to|ahead\s+of|earlier\s+than|later\s+than|followed\s+by|precede\w*|"
    r"same\s+(?:day|route|van|vehicle|trip)|together|"
    r"separate\w*(?!\s+(?:address|addresses|house|home|building|entrance|door|flat|apartment|stop|drop|place|location|"
    r"site|postcode|order|invoice|bill|account|note)\b)|day\s*#?\s*\d+|"
    r"(?<!\bfor\s)(?<!\bthis\s)(?<!\bnext\s)(?:mon|tues|wednes|thurs|fri|satur|sun)day)\b",
    re.IGNORECASE,
)  # a rule only when it names a place: "after completing their deliveries" describes, "B first" rules
_FORBID = re.compile(
    r"\b(?:avoid\w*|stay\s+off|keep\s+off|not\s+allowed|forbidden|prohibited|must\s+not|mustn'?t|may\s+not|never|"
    r"can(?:no|')t|can\s+not)\b",
    re.IGNORECASE,
)
_FLEET = re.compile(
    r"\b(?:(?:lunch|coffee|tea|rest|meal)\s+(?:breaks?|pause)|breaks?|pause|shifts?(?=[^.;\n]{0,25}\d)|"
    r"works?\s+(?:from\s+)?\d|\bnot\s+(?:between|from|before|after|until)\s+\d+|"
    r"on\s+duty|(?:only|needs?|requires?|must|can'?t|cannot)\b[^.;\n]{0,40}\b(?:refrigerated|fridge|chilled|certified|"
    r"licensed|qualified|equipped)|re-?load\w*|re-?fill\w*|"
    r"only\s+(?:the\s+|our\s+)?(?:\w+\s+){0,2}(?:vans?|trucks?|lorry|cars?|bikes?|drivers?|vehicles?)\b|"
    r"only\s+(?:be\s+\w+\s+by|go\s+(?:with|on|in)|with)\s+(?:the\s+|our\s+)?\w+)\b",
    re.IGNORECASE,
)  # a fact of the fleet (app/interpret/fleet_spec.py): "takes a break", "only the cold van can do B"
_NO_FLEET = re.compile(
    r"\b(?:no|without|never|not|skip\w*)\s+(?:\w+\s+){0,2}(?:breaks?|pause|shifts?|re-?load\w*)\b", re.IGNORECASE
)  # "no lunch break", "without reloading": nothing to plan
_PAIR = re.compile(r"[(\[]\s*[-+]?\d+(?:\.\d+)?\s*[,;]\s*[-+]?\d")  # a place's coordinates: a list, not a rule
_PLACE = "\x00"
_CLAUSE = re.compile(r",\s+|;\s*|:\s+|\s+(?:and|but|while|whereas)\s+", re.IGNORECASE)
# facts a sentence with a limit word may state that limit nothing: where routes start, a free count
_NOT_LIMITS = {"start", "end", "open_end", "per_route", "per_route_open", "renamed", "ambiguous_depot", "free_count"}


NOT_READ = "I could not read"
_ASK = "If it matters, please say it another way, e.g."
_REPHRASE = {
    "limit": f"{_ASK} 'no day longer than 250 km' or 'each van carries at most 10'.",
    "order": f"{_ASK} 'visit B before C' or 'B must be on day 2'.",
    "forbid": f"{_ASK} 'do not visit B'.",
    "fleet": f"{_ASK} 'Van A carries 12 and works 8:00-16:00', 'a 30-minute lunch between 12 and 14' or 'only Van B "
    "can serve the Dairy'.",
}


def _sentences(text: str) -> list[str]:
    return [s.strip() for s in _SPLIT.split(without_examples(text)) if s and s.strip()]


def _blank_book(book: PlaceBook) -> PlaceBook:
    """The places with nothing but their names and coordinates, so re-reading a sentence shows what it adds."""
    return PlaceBook(
        [replace(p, demand=None, service=None, window=None, prize=None, aliases=set(p.aliases)) for p in book]
    )


def _local_book(sentence: str, book: PlaceBook) -> PlaceBook:
    """The places whose names occur in the sentence: re-reading it with the whole list of a long message
    would make every sentence cost as much as the list."""
    low = sentence.casefold()
    return PlaceBook([p for p in book if any(name.casefold() in low for name in (p.label, *p.aliases))])


_GOING_BACK = re.compile(
    r"\b(?:before|then)\s+(?:(?:flying|going|heading|coming|getting|driving|walking|cycling|riding|sailing)\s+"
    r"(?:back|home)|returning)\b",
    re.IGNORECASE,
)


def _cue(prose: str, book: PlaceBook) -> str | None:
    """'limit', 'order', 'forbid' or 'fleet' when the clause reads like a constraint of that kind, else None."""
    mentions = find_mentions(prose, book)
    masked = prose
    for m in reversed(mentions):
        masked = masked[: m.start] + _PLACE + masked[m.end :]
    masked = _GOING_BACK.sub(" ", masked)  # "visit each flower once before flying home to the Hive": no order
    if _LIMIT.search(masked):
        return "limit"
    if _ORDER.search(masked) and mentions:
        return "order"
    if _FORBID.search(masked):
        return "forbid"
    if _FLEET.search(_NO_FLEET.sub(" ", masked)):
        return "fleet"
    return None


def _reading(text: str, cue: str, book: PlaceBook, latlon: bool) -> tuple[tuple[object, ...], ...]:
    """What the readers find in `text` alone that a clause with this cue could have stated."""
    blank = _blank_book(book)
    facts = read_facts(text, blank, latlon)
    ignored = _NOT_LIMITS | {"place_values"} if cue == "limit" else {"place_values"}  # values: below
    stated = tuple((name, repr(getattr(facts, name))) for name in facts.stated() if name not in ignored)
    values = tuple((p.label, p.demand, p.service, p.window) for p in blank if p.demand or p.service or p.window)
    removed = (*read_removals(text, book), *read_only(text, book)) if cue == "forbid" else ()
    return stated, values, removed


_NOTHING: tuple[tuple[object, ...], ...] = ((), (), ())


def _clauses(sentence: str) -> list[tuple[int, int]]:
    """Spans of the sentence's clauses; a clause of one or two words ("A" in "A and B can't ...") joins the next."""
    depth, inside = 0, bytearray(len(sentence) + 1)
    for i, ch in enumerate(sentence):  # "(0, 0)": a comma inside brackets separates no clauses
        depth = max(0, depth + (ch in "([") - (ch in ")]"))
        inside[i] = depth > 0
    separators = [m for m in _CLAUSE.finditer(sentence) if not inside[m.start()]]
    starts = [0, *(m.end() for m in separators)]
    ends = [*(m.start() for m in separators), len(sentence)]
    spans: list[tuple[int, int]] = []
    begin = 0
    for index, end in enumerate(ends):
        if len(sentence[begin:end].split()) >= 3 or index == len(ends) - 1:
            spans.append((begin, end))
            begin = starts[index + 1] if index + 1 < len(starts) else end
    return spans


Orders = Callable[[], list[tuple[str, str, bool]]]


def _restates_an_order(clause: str, book: PlaceBook, orders: Orders) -> bool:
    """'X before Y — an earlier day, or the same day but X first', 'collect the prescription at Boots and
    take it to Mrs Kaur ... the prescription before Mrs Kaur': the clause names only places of an order the
    request already states, the first of them as first."""
    named = {m.place.label for m in find_mentions(clause, book)}
    pairs = orders() if named else []
    if not named or not pairs:
        return False
    firsts = {before for before, _, _ in pairs}
    in_pairs = {label for before, after, _ in pairs for label in (before, after)}
    said_first = re.search(r"first", clause, re.IGNORECASE) is not None
    return named <= in_pairs and (not said_first or named <= firsts)


def _unread_clause(sentence: str, book: PlaceBook, latlon: bool, orders: Orders) -> tuple[str, str] | None:
    """(clause, cue) for the first clause with a constraint cue from which nothing is read: alone it states
    nothing, and the sentence read without it gives the same facts ("make it 3 days and keep each day to 10 km
    or less")."""
    for start, end in _clauses(sentence):
        clause = sentence[start:end]
        if _PAIR.search(clause):
            continue  # a place and its coordinates (and its values): the location readers' part
        cue = _cue(prepare(clause, book), book)
        if cue is None:
            continue
        rest = without_restatements(clause)
        if rest is not None and _cue(prepare(rest, book), book) is None:
            continue  # "each day at least one visit": what every plan guarantees, said again
        if _reading(clause, cue, book, latlon) != _NOTHING:
            continue
        if cue == "order" and _restates_an_order(clause, book, orders):
            continue
        others = sentence[:start] + " " + sentence[end:]
        if _reading(sentence, cue, book, latlon) == _reading(others, cue, book, latlon):
            return re.sub(r"^(?:and|but|while|whereas)\s+", "", clause.strip(), flags=re.IGNORECASE), cue
    return None


@dataclass(frozen=True)
class Unread:
    """A sentence stating a constraint nobody read: quoted in the question (or, once asked, in a note)."""

    sentence: str
    where: str  # the sentence, or the clause within it, quoted
    cue: str

    def note(self) -> str:
        """Once asked and answered: the plan follows the reply (a rephrasing, or 'skip it')."""
        return f"{NOT_READ} {self.where}; after I asked, the plan follows your reply."


def ask_about(unread: list[Unread]) -> str:
    """One question quoting every sentence nobody read, so the user answers them together."""
    example = _REPHRASE[unread[0].cue].removeprefix(_ASK).strip()
    quoted = unread[0].where
    if len(unread) > 1:
        quoted = ", ".join(u.where for u in unread[:-1]) + " and " + unread[-1].where
    them = "it" if len(unread) == 1 else "them"
    return (
        f"{NOT_READ} {quoted}, and I will not plan without {them}. Please say {them} another way, for example "
        f"{example} Or reply 'skip it' to plan without {them}."
    )


def unread_sentences(text: str, book: PlaceBook, latlon: bool) -> list[Unread]:
    """Each sentence (at most MAX_NOTES) that states a constraint nobody read."""
    found_all: list[Unread] = []
    checks = 0
    said = _sentences(text)
    as_days = _sentences(weekdays_as_days(text))  # "C is Wednesday only" read alone keeps the plan's day 3
    readable = as_days if len(as_days) == len(said) else said

    @functools.cache
    def orders() -> list[tuple[str, str, bool]]:  # the whole request's orders, read once when a clause asks
        return read_facts(text, _blank_book(book), latlon).precedence

    for sentence, reading in zip(said, readable, strict=True):
        if len(sentence) > MAX_SENTENCE or not _ANY_CUE.search(sentence):
            continue
        if sentence.count("|") >= 2 or sentence.count("\t") >= 2:
            continue  # a table's header or row: data the table readers read (app/interpret/fleet_table.py)
        checks += 1
        if checks > MAX_CHECKS:
            break
        found = _unread_clause(reading, _local_book(reading, book), latlon, orders)
        if found is None:
            continue
        clause, cue = found
        whole = clause.rstrip(".!?") == reading.rstrip(".!?")
        where = f'"{sentence}"' if whole else f'"{clause}" in "{sentence}"'
        found_all.append(Unread(sentence, where, cue))
        if len(found_all) == MAX_NOTES:
            break
    return found_all
