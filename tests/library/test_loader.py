"""Loading: files dropped into ROUTEWRIGHT_TEMPLATE_DIR join the library, files are read once, and a bad
file stops the load with a message naming it."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from app.config import get_settings
from app.library import loader
from app.library.loader import BUILTIN_DIR, TemplateError, get_template, load_template_file, load_templates
from app.library.match import match_template


@pytest.fixture(autouse=True)
def _fresh_cache(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """Built-in templates only, read afresh, unless a test sets the directory itself (settings are read
    again after it does, and after the test, so no other test sees its directory)."""
    monkeypatch.delenv("ROUTEWRIGHT_TEMPLATE_DIR", raising=False)
    get_settings.cache_clear()
    loader.clear_cache()
    yield
    get_settings.cache_clear()
    loader.clear_cache()


def set_template_dir(monkeypatch: pytest.MonkeyPatch, value: str) -> None:
    """ROUTEWRIGHT_TEMPLATE_DIR as an operator sets it before the process starts."""
    monkeypatch.setenv("ROUTEWRIGHT_TEMPLATE_DIR", value)
    get_settings.cache_clear()


@pytest.fixture
def extra(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An operator's template directory, set in the environment."""
    set_template_dir(monkeypatch, str(tmp_path))
    return tmp_path


def template_data(template_id: str = "two_vans") -> dict[str, Any]:
    """A valid template: the capacitated example with exactly two vans."""
    data = load_template_file(BUILTIN_DIR / "capacitated.json").model_dump(mode="json")
    data["id"] = template_id
    data["title"] = "Exactly two vans with a capacity"
    data["example_spec"]["routes"] = {"count": 2, "start": "Depot"}
    return data


def write(directory: Path, name: str, content: Any) -> Path:
    path = directory / name
    path.write_text(content if isinstance(content, str) else json.dumps(content), encoding="utf-8")
    return path


def test_dropped_in_file_joins_the_library(extra: Path) -> None:
    """A file in the operator's directory is listed, sorted in, and matched like a built-in."""
    write(extra, "two_vans.json", template_data())
    ids = [t.id for t in load_templates()]
    assert "two_vans" in ids and "tsp" in ids and ids == sorted(ids)
    spec = get_template("two_vans").example_spec
    assert match_template(spec).id == "two_vans"  # type: ignore[union-attr]


def test_read_once(extra: Path) -> None:
    """The library is cached: a file dropped in later is seen only after clear_cache()."""
    before = load_templates()
    write(extra, "two_vans.json", template_data())
    assert load_templates() == before
    loader.clear_cache()
    assert len(load_templates()) == len(before) + 1


def test_returned_list_is_a_copy() -> None:
    """Changing the returned list does not change the library."""
    templates = load_templates()
    templates.clear()
    assert load_templates()


def test_invalid_json_names_the_file(extra: Path) -> None:
    path = write(extra, "broken.json", '{"id": "broken", ')
    with pytest.raises(TemplateError, match="not valid JSON") as caught:
        load_templates()
    assert str(caught.value).startswith(str(path))


def test_invalid_spec_names_the_file_and_the_field(extra: Path) -> None:
    """An example spec with an unknown route start is refused, naming the file and where in it."""
    data = template_data()
    data["example_spec"]["routes"]["start"] = "Nowhere"
    path = write(extra, "two_vans.json", data)
    with pytest.raises(TemplateError) as caught:
        load_templates()
    message = str(caught.value)
    assert message.startswith(str(path)) and "example_spec" in message and "'Nowhere'" in message


def test_missing_field_names_the_file_and_the_field(extra: Path) -> None:
    data = template_data()
    del data["output_format"]
    path = write(extra, "two_vans.json", data)
    with pytest.raises(TemplateError, match="output_format: Field required") as caught:
        load_templates()
    assert str(path) in str(caught.value)


def test_id_must_match_the_file_name(extra: Path) -> None:
    write(extra, "vans.json", template_data("two_vans"))
    with pytest.raises(TemplateError, match=r"vans\.json: id 'two_vans' does not match the file name"):
        load_templates()


def test_duplicate_id_names_both_files(extra: Path) -> None:
    """A dropped-in file may not silently replace a built-in template."""
    path = write(extra, "tsp.json", template_data("tsp"))
    with pytest.raises(TemplateError) as caught:
        load_templates()
    message = str(caught.value)
    assert message.startswith(str(path)) and "already defined by" in message and "templates/tsp.json" in message


def test_missing_directory_is_an_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A misspelt directory in the environment is reported, not ignored."""
    missing = tmp_path / "nope"
    set_template_dir(monkeypatch, str(missing))
    with pytest.raises(TemplateError, match="does not exist"):
        load_templates()


def test_empty_setting_means_builtin_only(monkeypatch: pytest.MonkeyPatch) -> None:
    set_template_dir(monkeypatch, "")
    assert "tsp" in [t.id for t in load_templates()]


def test_load_template_file_directly(tmp_path: Path) -> None:
    """One file can be checked on its own, as an operator does before dropping it in."""
    path = write(tmp_path, "two_vans.json", template_data())
    assert load_template_file(path).id == "two_vans"
    with pytest.raises(TemplateError, match="cannot be read"):
        load_template_file(tmp_path / "absent.json")


def test_templates_are_frozen() -> None:
    """Cached templates are shared, so they cannot be reassigned in place."""
    template = get_template("tsp")
    with pytest.raises(ValueError):
        template.title = "changed"  # type: ignore[misc]
