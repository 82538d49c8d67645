"""Classes from set_m's asked and wrong cases: a base named with a word before its listed name ("start
from the company office" with "office" listed) and "minimize the longer one of the two routes", whose "one"
the number reader turns into a digit before the objective reader sees it."""

from __future__ import annotations

import pytest

from tests.interpret.reading import spec_of

_JOBS = "office: (0, 0)\njobs:\nJ1 (2, 6)\nJ2 (5, 9)\nJ3 (9, 7)\nJ4 (8, 2)\nJ5 (12, 4)\nJ6 (4, -3)"


@pytest.mark.parametrize("word", ["company", "main", "head", "regional"])
def test_a_word_before_the_listed_base_names_it(word: str) -> None:
    spec = spec_of(f"Two workers, both start from the {word} office and come back to it.\n{_JOBS}")
    assert spec.routes.start == "office"


@pytest.mark.parametrize(
    "wish",
    [
        "minimize the longer one of the two routes",
        "make the longer one of the 2 routes as short as possible",
        "keep the longest one as short as we can",
    ],
)
def test_the_longer_one_is_the_longest_route(wish: str) -> None:
    spec = spec_of(f"Two workers start from the office and come back to it. Please {wish}.\n{_JOBS}")
    assert spec.objective == "longest_route"
