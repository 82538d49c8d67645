"""Where known places are named in prose, longest name first and never overlapping.

One-letter and two-letter labels ("A", "P1") match case-sensitively, so the article "a" or the word "I"
is not taken for a place called "A" or "I"; longer names match regardless of case. A possessive "'s" ends a
name ("at Mrs. Chen's"); any other letter after an apostrophe continues the word ("O'Brien" is not "O").
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from app.interpret.places import Place, PlaceBook, key

_ARTICLE_LIKE = {"A", "I"}


@dataclass(frozen=True)
class Mention:
    """One place named at text[start:end]."""

    place: Place
    start: int
    end: int


def _alternation(names: list[str], flags: int) -> re.Pattern[str] | None:
    """One regex for many names that prefers the longest, so 'Hotel Roma' wins over 'Roma'.

    The names are merged into a trie: a flat alternation is tried name by name at every position of the text,
    which is quadratic for a message that lists thousands of places; the trie follows one branch per character.
    """
    if not names:
        return None
    root = _Node()
    for name in names:
        root.add(name, ignore_case=bool(flags & re.IGNORECASE))
    try:
        body = root.render()
        return re.compile(rf"(?<![\w'’-])(?:{body})(?!\w|['’](?!s\b)\w|-\w)", flags)
    except (RecursionError, re.error):  # names nested hundreds deep: the plain alternation still works
        bodies = [r"\s+".join(re.escape(p) for p in name.split()) for name in sorted(names, key=len, reverse=True)]
        return re.compile(rf"(?<![\w'’-])(?:{'|'.join(bodies)})(?!\w|['’](?!s\b)\w|-\w)", flags)


_SPACE = " "  # the token for the white space between the words of a name, matched as \s+


class _Node:
    """A character trie of names. The branches at each node are disjoint (a character, or white space, and
    case folded when matching ignores case), so a greedy match along the one branch the text follows is the
    longest name that also passes the word-boundary lookahead, as a longest-first alternation would find."""

    def __init__(self, token: str = "") -> None:
        self.token = token
        self.children: dict[str, _Node] = {}
        self.terminal = False

    def add(self, name: str, ignore_case: bool) -> None:
        node = self
        for token in _SPACE.join(name.split()):
            folded = token.lower() if ignore_case and len(token.lower()) == 1 else token
            node = node.children.setdefault(folded, _Node(token))
        node.terminal = True

    def render(self) -> str:
        """The regex for what may follow this node: single-child chains flat, branches as one group, and
        optional (greedy, so the longer name is tried first) where a name may also end here."""
        parts: list[str] = []
        node = self
        while len(node.children) == 1 and not node.terminal:
            (node,) = node.children.values()
            parts.append(node.literal())
        if node.children:
            group = "|".join(child.literal() + child.render() for child in node.children.values())
            parts.append(f"(?:{group})?" if node.terminal else f"(?:{group})")
        return "".join(parts)

    def literal(self) -> str:
        return r"\s+" if self.token == _SPACE else re.escape(self.token)


_TITLE = re.compile(r"^(?P<t>Mr|Mrs|Ms|Dr|St|Mt|Prof|Fr|Sr|Jr)(?P<p>\.?)(?=\s)")


def _toggle_point(match: re.Match[str]) -> str:
    """'Mr.' -> 'Mr', 'Dr' -> 'Dr.': a title is written with and without its point."""
    return match.group("t") + ("" if match.group("p") else ".")


def find_mentions(text: str, book: PlaceBook) -> list[Mention]:
    """Every mention of a known place, in text order."""
    places: dict[str, Place] = {}
    short: list[str] = []
    long: list[str] = []
    for name, place in book.names():
        if name.isdigit() or not name.strip():  # '2' in '2 vans' is a number; numbered places are 'city 2'
            continue
        for variant in dict.fromkeys((name, _TITLE.sub(_toggle_point, name))):  # "Mr. Rao" is also "Mr Rao"
            places.setdefault(key(variant), place)
            (short if len(variant) <= 2 else long).append(variant)
    candidates: list[tuple[int, int]] = []
    for pattern in (_alternation(long, re.IGNORECASE), _alternation(short, 0)):
        if pattern is not None:
            candidates += [m.span() for m in pattern.finditer(text)]
    covered = bytearray(len(text))
    found: list[Mention] = []
    for start, end in sorted(candidates, key=lambda span: (span[0] - span[1], span[0])):
        if any(covered[start:end]):
            continue
        name = text[start:end]
        if name in _ARTICLE_LIKE and _reads_as_word(text, start, end):
            continue
        if name.lower() in _COMPOUND_HEADS and _COMPOUND_TAIL.match(text, end):
            continue  # "Thursday home visits", "office hours": the word describes a noun, it is no place
        found_place = places.get(key(name))
        if found_place is None:
            continue
        covered[start:end] = b"\x01" * (end - start)
        found.append(Mention(found_place, start, end))
    return sorted(found, key=lambda m: m.start)


_COMPOUND_HEADS = {"home", "house", "office", "school", "base", "work", "shop", "hospital", "clinic", "depot"}
_COMPOUND_TAIL = re.compile(
    r"\s+(?:visits?|deliver(?:y|ies)|care|address(?:es)?|hours|run|rate|phone|number|made|improvement|health|"
    r"help|calls?|appointments?|opening|closing|staff|manager|supplies|fees?)\b"
)


def _reads_as_word(text: str, start: int, end: int) -> bool:
    """'A driver leaves', 'I start at' read as an article or a pronoun, not as the place."""
    after = text[end : end + 12]
    before = text[max(0, start - 3) : start]
    sentence_start = (
        start == 0 or before.strip() in ("", ".", "!", "?", "-", "*") or before.endswith("\n") or before.endswith(". ")
    )
    if name_followed_by_lower_word(after) and (sentence_start or text[start:end] == "I"):
        return True
    return bool(after[:1] == "'" or after.startswith("’"))


def name_followed_by_lower_word(after: str) -> bool:
    stripped = after.lstrip(" ")
    return len(after) > len(stripped) and stripped[:1].islower() and stripped.split(" ")[0].rstrip(".,;:") not in _VERBS


_VERBS = set(
    """and or to before after then must has have is are was should needs need on in at first last only can may will
    comes goes sits lies requires wants gets takes opens closes always also too next later earlier precedes follows
    ahead prior once twice cannot can't shall window windows open demand service accepts between from by until
    needs""".split()
)
