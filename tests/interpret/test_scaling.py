"""The built-in interpreter reads long coordinate messages in roughly linear time.

A message listing thousands of "name (x, y)" pairs in one sentence used to take quadratic time: the mention
finder tried every name at every position, the ordering reader rescanned the whole sentence for each pair of
neighbouring stops, and the inline reader searched all matches for the next one. Times are compared as a
ratio of CPU times (the same machine, the same process), never as absolute seconds.
"""

from __future__ import annotations

import random
import re
import time

from hypothesis import given, settings
from hypothesis import strategies as st

from app.interpret.builtin import interpret
from app.interpret.mentions import _alternation

LINEAR_BOUND = 8.0  # 4x the stops: ~4x when linear, ~16x when quadratic


def _message(stops: int, one_line: bool) -> str:
    rng = random.Random(stops)
    pairs = [f"S{i} ({rng.randint(0, 1000)}, {rng.randint(0, 1000)})" for i in range(stops)]
    joined = ", ".join(pairs) if one_line else "\n".join(pairs)
    return f"Plan one tour from the Depot visiting every stop: Depot (500, 500), {joined}."


def _cpu_seconds(stops: int, one_line: bool) -> float:
    message = _message(stops, one_line)
    started = time.process_time()
    reading = interpret([message])
    elapsed = time.process_time() - started
    assert reading.spec is not None, reading.question
    assert len(reading.spec.locations) == stops + 1
    return elapsed


def test_a_long_coordinate_message_is_read_in_linear_time() -> None:
    """One sentence with 2,000 and then 8,000 stops (the layout that was quadratic), and a list of lines."""
    for one_line in (True, False):
        small = min(_cpu_seconds(2000, one_line) for _ in range(2))
        large = _cpu_seconds(8000, one_line)
        assert large / small < LINEAR_BOUND, f"one_line={one_line}: {small:.2f} s -> {large:.2f} s"


def _flat_alternation(names: list[str], flags: int) -> re.Pattern[str]:
    """The finder's former pattern, longest name first: the reference the trie must agree with."""
    words = sorted((name.split() for name in names), key=lambda parts: len(" ".join(parts)), reverse=True)
    bodies = [r"\s+".join(re.escape(part) for part in parts) for parts in words]  # longest as matched, not as typed
    return re.compile(rf"(?<![\w'’-])(?:{'|'.join(bodies)})(?!\w|['’](?!s\b)\w|-\w)", flags)  # the finder's boundary


_NAME = st.text(alphabet="abAB1 -'", min_size=1, max_size=6).filter(lambda s: s.strip() != "")


@settings(max_examples=300, deadline=None)
@given(names=st.lists(_NAME, min_size=1, max_size=8), text=st.text(alphabet="abAB1 -'.\n", max_size=60))
def test_the_trie_pattern_finds_what_longest_first_alternation_finds(names: list[str], text: str) -> None:
    for flags in (0, re.IGNORECASE):
        trie = _alternation(names, flags)
        assert trie is not None
        expected = [m.span() for m in _flat_alternation(names, flags).finditer(text)]
        assert [m.span() for m in trie.finditer(text)] == expected
