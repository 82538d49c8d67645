"""Facts: what the constraint readers found in one message, before defaults are applied.

None means "the message does not say"; that distinction lets a follow-up override only what it states
and lets the question stage tell a missing fact from a default.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from app.interpret.places import PlaceBook


@dataclass
class Facts:
    """Everything a message states about the routes, each field None when not stated."""

    count: int | None = None  # a fixed number of routes
    max_count: int | None = None  # "at most 4 vans"
    free_count: bool | None = None  # "as many vehicles as needed"
    count_conflict: tuple[int, int] | None = None  # two different counts stated
    empty_allowed: bool | None = None
    start: str | None = None  # depot label every route starts at
    end: str | None = None  # end label when it differs from the start
    open_end: bool | None = None  # routes end at their last stop
    per_route: dict[int, tuple[str, str | None]] | None = None  # route number (1-based) -> (start, end)
    per_route_open: bool = False
    max_length: float | None = None
    max_duration: float | None = None  # minutes of travel a route may take: "a round may take at most 30 minutes"
    remove_max_length: bool = False
    capacity: float | None = None
    capacity_conflict: tuple[float, float] | None = None
    max_stops: int | None = None  # "never more than 3 stops a day"
    speed: float | None = None  # distance units per minute
    start_time: float | None = None  # minutes
    end_by: float | None = None
    service: float | None = None  # minutes at every stop
    relative_times: bool = False  # times are minutes after departure
    precedence: list[tuple[str, str, bool]] = field(default_factory=list)  # (before, after, same_route)
    assignments: dict[str, int] = field(default_factory=dict)
    assignment_conflict: tuple[str, int, int] | None = None  # one stop put on two different days
    excluded_days: dict[str, list[int]] = field(default_factory=dict)  # "X can't be on day 1"
    visit_exactly: int | None = None
    one_per_group: bool = False
    objective: str | None = None  # "total_distance" | "longest_route" | "longest_leg"
    renamed: dict[str, str] = field(default_factory=dict)  # "the depot is called Depot"
    ambiguous_depot: list[str] | None = None  # "the station" matches two places
    unknown_depot: str | None = None  # a start named but not located
    place_values: dict[str, PlaceValues] = field(default_factory=dict)  # label -> what prose says of it
    by_road: bool | None = None  # "by road": the road engine's distances; False: "as the crow flies"
    profile: str | None = None  # "car", "bicycle" or "foot", with by_road
    # fleet facts (app/interpret/fleet_spec.py builds routes.vehicles from them):
    vehicles: list[VehicleWords] = field(default_factory=list)  # "two vans that carry 10 and one truck for 30"
    shifts: dict[str, tuple[float, float]] = field(default_factory=dict)  # who -> minutes; EVERY: every vehicle
    breaks: dict[str, list[BreakWords]] = field(default_factory=dict)  # who -> breaks; EVERY: every vehicle
    shift_conflict: tuple[str, str] | None = None  # (who, the two shifts in words): said two ways
    stop_windows: dict[str, list[tuple[float, float]]] = field(default_factory=dict)  # "open 9-12 and 14-17"
    skill_rules: list[SkillWords] = field(default_factory=list)  # "only the refrigerated van can take the fish"
    shipments: list[tuple[str, str]] = field(default_factory=list)  # (pickup, delivery) of one load
    shipment_amounts: dict[tuple[str, str], float] = field(default_factory=dict)  # "pick up 3 boxes at A ..."
    reloads: str | None = None  # the sentence saying a vehicle goes back to reload

    def assign(self, label: str, route: int) -> None:
        """Fix a stop to a route (1-based); a second, different route for it is a conflict to ask about."""
        known = self.assignments.get(label)
        if known is not None and known != route and self.assignment_conflict is None:
            self.assignment_conflict = (label, known, route)
        self.assignments[label] = route

    def stated(self) -> list[str]:
        """Names of the fields this message states (for follow-ups: what it changes)."""
        empty = Facts()
        return [f.name for f in fields(self) if getattr(self, f.name) != getattr(empty, f.name)]


EVERY = "*"  # the key of a shift or break said of every vehicle ("all drivers work 8-16")


@dataclass(frozen=True)
class VehicleWords:
    """One vehicle as the request names or counts it: "Van A (cap 12)", one of "two vans that carry 10"."""

    name: str  # how the answer names it: "Van A", "van 2", "truck", "Sam"
    capacity: float | None = None
    traits: tuple[str, ...] = ()  # the words describing it: ("refrigerated",)
    named: bool = False  # the request gives it a name of its own, not only a count


@dataclass(frozen=True)
class BreakWords:
    """A break: minutes long, and the window (minutes) it must fit in; None: any time of the shift."""

    duration: float
    within: tuple[float, float] | None = None
    name: str = "break"


@dataclass(frozen=True)
class SkillWords:
    """Only the vehicle `vehicle` (words naming it) may serve what `target` names (a place, or goods at one)."""

    vehicle: str
    target: str
    sentence: str


@dataclass(frozen=True)
class PlaceValues:
    """What a sentence about one place says of it: "A needs 3 pallets", "B takes 20 minutes", "C is open 9-10"."""

    demand: float | None = None
    service: float | None = None
    window: tuple[float, float] | None = None


@dataclass(frozen=True)
class Prose:
    """What every fact reader reads: the prepared prose, the places it may name (read, never written) and
    whether distances are in km (latitude/longitude places)."""

    text: str
    book: PlaceBook
    metric_km: bool
    raw: str = ""  # the text before preparation, for readers that need its own words (weekday names)
    unit_km: float | None = None  # km per coordinate unit, when the text states the map's scale
    revising: bool = False  # a follow-up: what it says of a place replaces what the place had
