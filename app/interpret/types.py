"""Interpretation: what an interpreter read from a conversation, handed to the solve stage as one value."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from app.problem.spec import ProblemSpec

Pathway = Literal["matched", "formulated"]


class Interpretation(BaseModel):
    """A spec ready to solve, or a question to ask, or an error to show; never more than one of them.

    `notes` say what was assumed (which real place a name was taken to be, a default that was applied) and
    which constraint-like sentences could not be read (unread.py), so nothing the user wrote is dropped silently;
    `changes` say what a follow-up changed in the previous problem, so the reply can tell the user.
    """

    model_config = ConfigDict(extra="forbid")

    spec: ProblemSpec | None = None
    template: str | None = None
    pathway: Pathway | None = None
    question: str | None = None
    error: str | None = None
    notes: list[str] = Field(default_factory=list)
    changes: list[str] = Field(default_factory=list)
    unread: list[str] = Field(default_factory=list, description="the sentences the question asks to rephrase")
    interpreter: str = "builtin"

    @property
    def outcome(self) -> Literal["spec", "question", "error"]:
        """Which of the three this is; an error wins over a question, a question over a spec."""
        if self.error is not None:
            return "error"
        if self.question is not None or self.spec is None:
            return "question"
        return "spec"
