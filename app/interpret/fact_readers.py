"""The fact readers, in one list. Each reads the prepared prose and returns a Facts value stating only the
fields it owns, and says how a follow-up's statement of its facts replaces the old ones; none writes another's
fields or the places (read_facts merges the parts and applies what prose says of places). Adding a fact is
adding its module and one entry here.

Order matters only for readability: no reader sees another's output.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from app.interpret.depots import read_depots
from app.interpret.facts import Facts, Prose
from app.interpret.fleet import read_fleet
from app.interpret.fleet_vehicles import read_reloads, read_vehicles
from app.interpret.limits import read_limits
from app.interpret.objective import read_objective
from app.interpret.ordering import read_ordering
from app.interpret.prose_values import read_prose_values
from app.interpret.shifts import read_shifts
from app.interpret.shipments import read_shipments
from app.interpret.skills import read_skills
from app.interpret.stop_windows import read_stop_windows
from app.interpret.stopcaps import read_stop_caps
from app.interpret.timing import read_timing
from app.interpret.travel import read_travel

Merge = Callable[[Facts, Facts, Facts], None]  # (old, new, merged): writes only the reader's own fields


def replace_stated(owns: frozenset[str]) -> Merge:
    """The usual correction: every field the follow-up states replaces the old value."""

    def merge(old: Facts, new: Facts, merged: Facts) -> None:
        for name in owns & set(new.stated()):
            setattr(merged, name, getattr(new, name))

    return merge


@dataclass(frozen=True)
class FactReader:
    """One kind of fact: its name (for messages), the Facts fields it alone states, how it reads them from
    prose and how a follow-up that states them merges with what the previous problem said."""

    name: str
    owns: frozenset[str]
    read: Callable[[Prose], Facts]
    merge: Merge | None = None  # None: replace_stated(owns)

    def merge_into(self, old: Facts, new: Facts, merged: Facts) -> None:
        (self.merge or replace_stated(self.owns))(old, new, merged)


def _objective(prose: Prose) -> Facts:
    return Facts(objective=read_objective(prose.text))


_DEPOT_FIELDS = ("start", "end", "open_end", "per_route", "per_route_open")
_COUNT_FIELDS = ("count", "max_count", "free_count")


def _merge_depots(old: Facts, new: Facts, merged: Facts) -> None:
    """New days add to a per-day plan; a new start replaces the ends unless it keeps a separate end; and a new
    number of days over one base returns to one start. Renames apply to a first reading only."""
    stated = set(new.stated())
    adds_days = new.per_route and (new.start is None or new.start in {s for s, _ in new.per_route.values()})
    if "per_route" in stated and old.per_route and adds_days:
        merged.per_route = {**old.per_route, **(new.per_route or {})}
    elif "start" in stated or "per_route" in stated:
        for name in _DEPOT_FIELDS:
            setattr(merged, name, getattr(new, name))
        if "start" in stated and "end" not in stated and old.end is not None and old.end != new.start:
            merged.end = old.end
        if "open_end" not in stated and new.start is not None:
            merged.open_end = old.open_end
    elif "open_end" in stated or "end" in stated:
        merged.open_end, merged.end = new.open_end, new.end if new.end is not None else old.end
        if new.open_end:
            merged.end = new.end
    resized = new.count is not None and merged.per_route and new.count != len(merged.per_route)
    if stated & set(_COUNT_FIELDS) and merged.per_route and resized and "per_route" not in stated:
        bases = {s for s, _ in merged.per_route.values()}
        if len(bases) == 1:
            merged.start, merged.per_route = bases.pop(), None
    for name in ("ambiguous_depot", "unknown_depot"):
        if name in stated:
            setattr(merged, name, getattr(new, name))


def _merge_fleet(old: Facts, new: Facts, merged: Facts) -> None:
    """A count said in any form replaces every form of the old count ("at most 4" undoes "3 vans")."""
    stated = set(new.stated())
    if stated & set(_COUNT_FIELDS):
        for name in _COUNT_FIELDS:
            setattr(merged, name, getattr(new, name))
    for name in ("empty_allowed", "count_conflict"):
        if name in stated:
            setattr(merged, name, getattr(new, name))


def _merge_limits(old: Facts, new: Facts, merged: Facts) -> None:
    """A new length replaces the old; "no limit on length" removes it; capacity as usual."""
    if new.max_length is not None:
        merged.max_length, merged.max_duration = new.max_length, None
    elif new.max_duration is not None:
        merged.max_length, merged.max_duration = None, new.max_duration
    elif new.remove_max_length:
        merged.max_length = merged.max_duration = None
    replace_stated(frozenset({"capacity", "capacity_conflict"}))(old, new, merged)


def _merge_ordering(old: Facts, new: Facts, merged: Facts) -> None:
    """Rules add up: a follow-up's precedence and day assignments join the old ones."""
    merged.precedence = list(old.precedence)
    for rule in new.precedence:
        if rule not in merged.precedence:
            merged.precedence.append(rule)
    merged.assignments = {**old.assignments, **new.assignments}
    merged.excluded_days = {**old.excluded_days, **new.excluded_days}
    merged.one_per_group = old.one_per_group or new.one_per_group
    replace_stated(frozenset({"visit_exactly", "assignment_conflict"}))(old, new, merged)


def _merge_vehicles(old: Facts, new: Facts, merged: Facts) -> None:
    """A follow-up that lists vehicles replaces the fleet; one that names a vehicle already listed ("Van B
    carries 25 now") replaces only that vehicle."""
    if not new.vehicles:
        return
    known = {v.name.casefold(): i for i, v in enumerate(old.vehicles)}
    if old.vehicles and all(v.name.casefold() in known for v in new.vehicles):
        merged.vehicles = list(old.vehicles)
        for v in new.vehicles:
            merged.vehicles[known[v.name.casefold()]] = v
    else:
        merged.vehicles = list(new.vehicles)


def _merge_by_key(*names: str) -> Merge:
    """Shifts, breaks, a stop's windows: what the follow-up says of someone (or some stop) replaces what was
    said of them; the rest stays."""

    def merge(old: Facts, new: Facts, merged: Facts) -> None:
        for name in names:
            setattr(merged, name, {**getattr(old, name), **getattr(new, name)})

    return merge


def _merge_shifts(old: Facts, new: Facts, merged: Facts) -> None:
    """What the follow-up says of someone's shift or breaks replaces what was said of them; its conflict stands."""
    _merge_by_key("shifts", "breaks")(old, new, merged)
    merged.shift_conflict = new.shift_conflict


def _merge_added(name: str) -> Merge:
    """Skill rules and shipments add up, as order rules do."""

    def merge(old: Facts, new: Facts, merged: Facts) -> None:
        setattr(merged, name, list(dict.fromkeys([*getattr(old, name), *getattr(new, name)])))

    return merge


def _merge_shipments(old: Facts, new: Facts, merged: Facts) -> None:
    """Shipments add up; a shipment said again with another amount takes the new one."""
    _merge_added("shipments")(old, new, merged)
    merged.shipment_amounts = {**old.shipment_amounts, **new.shipment_amounts}


def _keep_old(old: Facts, new: Facts, merged: Facts) -> None:
    """What prose says of places is written into the follow-up's places by read_facts, not merged as facts."""


def merge(old: Facts, new: Facts) -> Facts:
    """Old facts with every fact the new message states put in their place, each reader merging its own."""
    merged = Facts(**vars(old))
    merged.precedence, merged.assignments = list(old.precedence), dict(old.assignments)
    merged.vehicles, merged.skill_rules, merged.shipments = (
        list(old.vehicles),
        list(old.skill_rules),
        list(old.shipments),
    )
    merged.shifts, merged.breaks, merged.stop_windows = dict(old.shifts), dict(old.breaks), dict(old.stop_windows)
    for reader in READERS:
        reader.merge_into(old, new, merged)
    return merged


READERS: tuple[FactReader, ...] = (
    FactReader(
        "fleet",
        frozenset({"count", "max_count", "free_count", "count_conflict", "empty_allowed"}),
        read_fleet,
        _merge_fleet,
    ),
    FactReader(
        "depots",
        frozenset(
            {"start", "end", "open_end", "per_route", "per_route_open", "renamed", "ambiguous_depot", "unknown_depot"}
        ),
        read_depots,
        _merge_depots,
    ),
    FactReader(
        "limits",
        frozenset({"max_length", "max_duration", "remove_max_length", "capacity", "capacity_conflict"}),
        read_limits,
        _merge_limits,
    ),
    FactReader("stop caps", frozenset({"max_stops"}), read_stop_caps),
    FactReader("timing", frozenset({"start_time", "end_by", "speed", "service", "relative_times"}), read_timing),
    FactReader(
        "ordering",
        frozenset(
            {"precedence", "assignments", "assignment_conflict", "excluded_days", "visit_exactly", "one_per_group"}
        ),
        read_ordering,
        _merge_ordering,
    ),
    FactReader("place values", frozenset({"place_values"}), read_prose_values, _keep_old),
    FactReader("objective", frozenset({"objective"}), _objective),
    FactReader("travel", frozenset({"by_road", "profile"}), read_travel),
    # the fleet facts (app/interpret/fleet_spec.py makes them routes.vehicles):
    FactReader("vehicles", frozenset({"vehicles"}), read_vehicles, _merge_vehicles),
    FactReader("shifts and breaks", frozenset({"shifts", "breaks", "shift_conflict"}), read_shifts, _merge_shifts),
    FactReader("stop windows", frozenset({"stop_windows"}), read_stop_windows, _merge_by_key("stop_windows")),
    FactReader("skills", frozenset({"skill_rules"}), read_skills, _merge_added("skill_rules")),
    FactReader("shipments", frozenset({"shipments", "shipment_amounts"}), read_shipments, _merge_shipments),
    FactReader("reloads", frozenset({"reloads"}), read_reloads),
)
