"""Response shapes of the JSON API, named by role; they document /docs and validate what is sent.

A run's document and its best answer are the shapes the rest of the app uses (app/documents.py,
app/result.py), not declared again here.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

from app.documents import RunDocument
from app.result import ViolationResult


class RunPage(BaseModel):
    items: list[RunDocument]
    next: str | None


class CandidatePublic(BaseModel):
    seq: int
    routes: list[list[str]]
    cost: float
    feasible: bool
    violations: list[ViolationResult]
    generator: str
    iteration: int
    elapsed_s: float


class CandidatePage(BaseModel):
    items: list[CandidatePublic]
    next: str | None


class TemplatePublic(BaseModel):
    id: str
    title: str
    description: str
    example_request: str
    example_spec: dict[str, Any]
    output_format: str


class TemplatePage(BaseModel):
    items: list[TemplatePublic]
    next: str | None
