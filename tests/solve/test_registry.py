"""The registry lists each generator once, under its own name and module; declarations replace names."""

from __future__ import annotations

from app.solve import registry
from app.solve.types import Traits, traits_of


def test_each_entry_builds_the_generator_it_names() -> None:
    names = [e.name for e in registry.ENTRIES]
    assert len(names) == len(set(names))
    for entry in registry.ENTRIES:
        generator = entry.make(seed=1)
        assert generator.name == entry.name
        assert type(generator).__module__.startswith(entry.module)
        assert isinstance(traits_of(generator), Traits)


def test_twins_are_declared_not_named() -> None:
    assert set(registry.twin_names()) == {"pyvrp", "tsp", "ortools_fleet"}


def test_a_generator_that_declares_nothing_gets_the_defaults() -> None:
    class Plain:
        name = "plain"

    assert traits_of(Plain()) == Traits()  # type: ignore[arg-type]
