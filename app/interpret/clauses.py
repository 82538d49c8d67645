"""Sentences of a request, for the readers that find a fact said in any word order within one sentence.

The any-order readers (route length, capacity, stop caps) look at one sentence at a time and need the same
things: where a sentence ends, and which sentences are worth reading (short enough to be a rule, no place's
coordinates in brackets, none of the words that say the number counts something else).
"""

from __future__ import annotations

import re
from collections.abc import Iterator

SENTENCE_END = re.compile(r"[.;!?](?=\s|$)|\n")
MAX_SENTENCE = 200  # longer "sentences" are lists or pasted data, which the location readers own


def rule_sentences(text: str, excluded: re.Pattern[str], *required: re.Pattern[str]) -> Iterator[str]:
    """Each sentence of at most MAX_SENTENCE characters, with no bracket and no `excluded` word, that holds
    every one of the `required` cues."""
    for sentence in SENTENCE_END.split(text):
        if len(sentence) > MAX_SENTENCE or "(" in sentence or excluded.search(sentence):
            continue
        if all(cue.search(sentence) for cue in required):
            yield sentence


def sentence_around(text: str, start: int, end: int) -> str:
    """The sentence holding text[start:end]: back to the last full stop, newline or semicolon before it, on
    to the first after it."""
    left = max(text.rfind(".", 0, start), text.rfind("\n", 0, start), text.rfind(";", 0, start)) + 1
    stops = [i for i in (text.find(".", end), text.find("\n", end), text.find(";", end)) if i >= 0]
    return text[left : min(stops) if stops else len(text)]
