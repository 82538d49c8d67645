"""The template library, stored as data: one JSON file per template.

The built-in files live next to this module in templates/; an operator extends the library by dropping
more files into the directory named by ROUTEWRIGHT_TEMPLATE_DIR. Files are read once and cached; a file
that does not hold a valid template stops the load with an error naming the file, so a broken library is
noticed at start-up and not at the first request that happens to need it.
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from app.config import get_settings
from app.problem.spec import ProblemSpec

BUILTIN_DIR = Path(__file__).parent / "templates"
ENV_DIR = "ROUTEWRIGHT_TEMPLATE_DIR"


class Template(BaseModel):
    """One problem type: what it is in words, an example request and its spec, and how answers are written."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    id: Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9_]*$", max_length=64)]
    title: Annotated[str, Field(min_length=1, max_length=200)]
    description: Annotated[str, Field(min_length=1, description="the problem and its constraints, in words")]
    example_request: Annotated[
        str, Field(min_length=1, description="a realistic plain-language request, data written in it")
    ]
    example_spec: ProblemSpec = Field(description="the example request's full formulation")
    output_format: Annotated[str, Field(min_length=1, description="how an answer's routes are written")]


class TemplateError(ValueError):
    """A template file that cannot be used; the message starts with the file's path."""


def load_template_file(path: Path) -> Template:
    """Read one file; its name must be the template's id, so files and ids cannot drift apart."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise TemplateError(f"{path}: cannot be read: {exc.strerror or exc}") from exc
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise TemplateError(f"{path}: not valid JSON: {exc}") from exc
    try:
        template = Template.model_validate(data)
    except ValidationError as exc:
        problems = "; ".join(
            f"{'.'.join(str(part) for part in error['loc']) or '(top level)'}: {error['msg']}" for error in exc.errors()
        )
        raise TemplateError(f"{path}: not a valid template: {problems}") from exc
    if template.id != path.stem:
        raise TemplateError(f"{path}: id {template.id!r} does not match the file name {path.name!r}")
    return template


def _files(directory: Path) -> list[Path]:
    if not directory.is_dir():
        raise TemplateError(f"{directory}: template directory does not exist (set by {ENV_DIR})")
    return sorted(directory.glob("*.json"))


@lru_cache(maxsize=8)
def _load(extra_dir: str | None) -> tuple[Template, ...]:
    paths = _files(BUILTIN_DIR) + (_files(Path(extra_dir)) if extra_dir else [])
    found: dict[str, tuple[Template, Path]] = {}
    for path in paths:
        template = load_template_file(path)
        if template.id in found:
            raise TemplateError(f"{path}: id {template.id!r} is already defined by {found[template.id][1]}")
        found[template.id] = (template, path)
    return tuple(template for _, (template, _) in sorted(found.items()))


def load_templates() -> list[Template]:
    """Every template, built-in and dropped-in, sorted by id. Read once per directory setting."""
    return list(_load(get_settings().template_dir or None))


def get_template(template_id: str) -> Template:
    """The template with this id; KeyError names the known ids when there is none."""
    for template in load_templates():
        if template.id == template_id:
            return template
    known = ", ".join(t.id for t in load_templates())
    raise KeyError(f"no template {template_id!r}; the library has: {known}")


def clear_cache() -> None:
    """Forget what was read, so files dropped in since are seen (tests, or a reload after an edit)."""
    _load.cache_clear()
