"""The built-in interpreter: rule-based, offline and deterministic.

`interpret(messages, previous)` reads the user's turns of one conversation. With `previous` (the last
solved problem) the newest message edits it; without, turns are read in order, each answering what the
one before asked, and a turn that yields a problem becomes the base the next turn edits.
"""

from __future__ import annotations

from app.interpret.followup import follow_up
from app.interpret.fresh import read_message
from app.interpret.refusals import EMPTY_QUESTION, is_empty
from app.interpret.types import Interpretation
from app.problem.spec import ProblemSpec

__all__ = ["interpret", "read_message"]


def interpret(
    messages: list[str], previous: ProblemSpec | None = None, settled: frozenset[str] = frozenset()
) -> Interpretation:
    """Read a conversation (oldest message first) into a spec, a question or an error. A sentence stating a
    constraint nobody read is asked about, unless it is in `settled` (then it is only noted: a model's reading
    is cross-checked against that spec, as the model may read what the built-in readers cannot)."""
    turns = [m if isinstance(m, str) else "" for m in messages] or [""]
    if previous is not None:
        earlier = "\n\n".join(turns[:-2])
        asked = follow_up(previous, turns[-2], settled, False, earlier) if len(turns) >= 2 else None
        if asked is not None and asked.question is not None:
            # the last message answers what the one before asked: read them together
            return follow_up(previous, turns[-2] + "\n" + turns[-1], settled | frozenset(asked.unread), history=earlier)
        return follow_up(previous, turns[-1], settled, history="\n\n".join(turns[:-1]))
    state: ProblemSpec | None = None
    pending: list[str] = []
    answered: set[str] = set(settled)  # unread sentences a question already quoted: the next turn answered
    result = Interpretation(question=EMPTY_QUESTION)
    for index, turn in enumerate(turns):
        if state is not None:
            if result.question is not None and pending:  # this turn answers what the follow-up before asked
                turn = pending[-1] + "\n" + turn
            result = follow_up(state, turn, frozenset(answered), history="\n\n".join(turns[:index]))
            pending = [turn] if result.question is not None else []
        else:
            pending.append(turn)
            joined = "\n\n".join(p for p in pending if not is_empty(p)) if len(pending) > 1 else turn
            result = read_message(joined, frozenset(answered))
        answered |= set(result.unread)
        if result.spec is not None:
            state, pending = result.spec, []
    return result
