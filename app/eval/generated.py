"""Requests composed from independent choices, each with its ground truth: a test of reading, not of recall.

A request is a greeting (or none), its places written in one of many layouts, its depot and ends said one of
several ways, a route count, at most one side constraint phrased one of several ways, label styles and
irrelevant numbers. Two sets of choice lists: TUNED, the lists the readers were measured and fixed on, and
FRESH, written once afterwards by hand and never looked at case by case, so their pass rate says how the
reading generalises. The truth is what a careful reader would write down: places with coordinates, the depot,
whether routes return, how many there are and the constraint's kind and value.
"""

from __future__ import annotations

import json
import math
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

Place = tuple[str, float, float]


@dataclass(frozen=True)
class Truth:
    """What the request states, in the spec's terms."""

    places: tuple[Place, ...]  # stops, in the order written
    depot: Place
    returns: bool  # routes end at the depot (else open paths)
    routes: int | None  # a fixed count, or None for "as many as needed"
    constraint: tuple[str, Any] | None = None  # (kind, value): a limit's number, (before, after), (stop, day)
    demands: tuple[float, ...] | None = None  # per stop, when capacity is stated
    objective: str = "total_distance"


@dataclass(frozen=True)
class Generated:
    id: str
    text: str
    truth: Truth
    choices: dict[str, int] = field(default_factory=dict)  # choice name -> index in its list
    fresh: bool = False


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else str(v)


# --- how places are written: (stops with optional demands, depot or None when the depot is said elsewhere) ---

Layout = Callable[[Sequence[Place], Sequence[float] | None, str], str]


def _rows(
    places: Sequence[Place], demands: Sequence[float] | None, unit: str, row: str, demand: str, end: str = ""
) -> list[str]:
    """One text per place: `row` with {n} (the name), {x}, {y} and {i} (its number from 1), then `demand` with
    {d} and {u} (the unit) when the request has demands, then `end`. Every written layout is a choice of these."""
    return [
        row.format(n=n, x=_num(x), y=_num(y), i=i + 1)
        + (demand.format(d=_num(demands[i]), u=unit) if demands else "")
        + end
        for i, (n, x, y) in enumerate(places)
    ]


def inline_parens(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "Stops: " + ", ".join(_rows(places, demands, unit, "{n} ({x}, {y})", " needs {d} {u}")) + "."


def bullets_colon(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "Stops:\n" + "\n".join(_rows(places, demands, unit, "- {n}: {x}, {y}", " (demand {d})"))


def lines_at(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} at ({x}, {y})", ", demand {d}"))


def lies_at(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} lies at {x}, {y}.", " It needs {d} {u}."))


def at_sign(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} @ {x}/{y}", " - {d} {u}"))


def arrow(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} => {x} / {y}", " ({d} {u})"))


def pipes(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return " | ".join(_rows(places, demands, unit, "{n} ({x}, {y})", " {d} {u}"))


def csv_table(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "name,x,y" + (",demand" if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, "{n},{x},{y}", ",{d}")])


def markdown_table(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "| name | x | y |" + (" demand |" if demands else "")
    rule = "|---|---|---|" + ("---|" if demands else "")
    return "\n".join([head, rule, *_rows(places, demands, unit, "| {n} | {x} | {y} |", " {d} |")])


def json_objects(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    items = []
    for i, (n, x, y) in enumerate(places):
        item: dict[str, Any] = {"name": n, "x": x, "y": y}
        if demands:
            item["demand"] = demands[i]
        items.append(item)
    return json.dumps({"stops": items})


def json_rows(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    rows = [[n, x, y, demands[i]] if demands else [n, x, y] for i, (n, x, y) in enumerate(places)]
    return json.dumps({"stops": rows})


def yaml_list(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    rows = _rows(places, demands, unit, "- name: {n}\n  x: {x}\n  y: {y}", "\n  demand: {d}")
    return "stops:\n" + "\n".join(rows)


def numbered(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{i}. {n} - ({x}, {y})", ", {d} {u}"))


def xy_equals(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} is at x={x}, y={y}", " and needs {d} {u}"))


def tabs(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "name\tx\ty" + ("\tdemand" if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, "{n}\t{x}\t{y}", "\t{d}")])


def prose(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    parts = _rows(places, demands, unit, "{n} at ({x}, {y})", " with {d} {u}")
    return "I need to visit " + ", ".join(parts[:-1]) + f" and {parts[-1]}."


def square_brackets(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} [{x}, {y}]", " demand={d}"))


LAYOUTS: list[Layout] = [
    inline_parens,
    bullets_colon,
    csv_table,
    lies_at,
    lines_at,
    at_sign,
    json_objects,
    arrow,
    markdown_table,
    pipes,
    yaml_list,
    json_rows,
    numbered,
    xy_equals,
    tabs,
    prose,
    square_brackets,
]

# --- labels ----------------------------------------------------------------------------------------------

LABEL_STYLES: list[list[str]] = [
    ["A", "B", "C", "D", "E", "F", "G", "H"],
    ["Bakery", "Library", "Post Office", "Town Hall", "Market", "School", "Garage", "Chapel"],
    ["Shop 1", "Shop 2", "Shop 3", "Shop 4", "Shop 5", "Shop 6", "Shop 7", "Shop 8"],
    ["Mrs Patel", "Mr Jones", "Dr Okafor", "Ms Liu", "Mrs Brown", "Mr Ahmed", "Dr Silva", "Ms Novak"],
    ["Alpha", "Bravo", "Charlie", "Delta", "Echo", "Foxtrot", "Golf", "Hotel California"],
    ["North Yard", "Old Mill", "River Gate", "Hill Farm", "East Dock", "West End", "Mill Lane", "Oak Court"],
]

# --- the depot, said once: (text before the list, text after it, whether the list itself holds the depot) ----

DepotSay = Callable[[Place], str]
DEPOT_NAMES = ["Depot", "HQ", "Warehouse", "Base", "Home"]
DEPOT_PHRASES: list[DepotSay] = [
    lambda d: f"Start from the {d[0]} at ({_num(d[1])}, {_num(d[2])}).",
    lambda d: f"The {d[0]} is at ({_num(d[1])}, {_num(d[2])}) and every route starts there.",
    lambda d: f"{d[0]}: ({_num(d[1])}, {_num(d[2])}) is where we begin.",
    lambda d: f"We set off from {d[0]}, located at ({_num(d[1])}, {_num(d[2])}).",
    lambda d: f"Routes leave from {d[0]} ({_num(d[1])}, {_num(d[2])}).",
]

RETURN_PHRASES: list[str] = [
    "Come back to the {depot} at the end.",
    "Every route ends back at the {depot}.",
    "Return to the {depot} afterwards.",
    "Finish at the {depot} again.",
]
OPEN_PHRASES: list[str] = [
    "No need to come back to the {depot}.",
    "I won't return to the {depot}; the route ends at the last stop.",
    "The route can end anywhere, we do not go back.",
    "One-way trip: don't return to the {depot}.",
    "Finish wherever the last stop is, not at the {depot}.",
]

COUNT_PHRASES: list[tuple[str, str]] = [  # (fixed count, free count) wording, {n} the count
    ("Use {n} vans.", "Use as many vans as you need."),
    ("Split it over {n} days.", "Take as many days as needed."),
    ("We have {n} vehicles, all of them should be used.", "Any number of vehicles is fine."),
    ("Plan {n} routes.", "As many routes as necessary."),
]

LIMIT_PHRASES: dict[str, list[str]] = {
    "max_route_length": [
        "No route may be longer than {v}.",
        "Each route must be at most {v} long.",
        "Keep every route under {v} in length.",
        "A route cannot exceed {v}.",
        "The maximum length of a route is {v}.",
        "{v} is the most any single route may cover.",
    ],
    "capacity": [
        "Each van carries at most {v} {unit}.",
        "Vehicle capacity is {v} {unit}.",
        "A vehicle can hold no more than {v} {unit}.",
        "Every truck takes up to {v} {unit}.",
        "The vans have a capacity of {v} {unit} each.",
        "No vehicle may load more than {v} {unit}.",
    ],
    "max_stops_per_route": [
        "No route may visit more than {v} stops.",
        "At most {v} stops per route.",
        "Each route has a maximum of {v} stops.",
        "Keep it to {v} stops or fewer on each route.",
        "A route cannot have more than {v} stops.",
    ],
    "precedence": ["Visit {a} before {b}.", "{a} must come before {b}.", "Do {b} only after {a}."],
    "assignment": ["{a} must be on day {d}.", "Put {a} on day {d}.", "{a} has to be visited on day {d}."],
    "makespan": [
        "Make the longest route as short as possible.",
        "Minimise the longest route.",
        "Balance the routes so the longest one is as short as possible.",
    ],
}

GREETINGS = ["", "Hi! ", "Hello there. ", "Good morning, ", "Hey, quick one: ", "Thanks in advance. "]
NOISE = [
    "",
    " My phone is 555-0134 if anything is unclear.",
    " This is for the 2026 spring schedule.",
    " Ticket #4821.",
    " We are a team of 12.",
]
UNITS = ["boxes", "crates", "parcels", "kg"]


# --- fresh choices: written once after the tuned ones, never looked at one by one or tuned on ----------------


def located_at(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} is located at ({x}, {y})", " - needs {d} {u}"))


def semicolon_pairs(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n}: ({x}; {y})", " qty {d}"))


def csv_semicolons(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "label;x;y" + (";demand" if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, "{n};{x};{y}", ";{d}")])


def equals_pairs(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} = ({x}, {y})", ", {d} {u}"))


def star_bullets(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "Places to visit:\n" + "\n".join(_rows(places, demands, unit, "* {n} ({x},{y})", " - {d} {u}"))


def stop_table(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "| Stop | X | Y |" + (" Demand |" if demands else "")
    rule = "|------|---|---|" + ("--------|" if demands else "")
    return "\n".join([head, rule, *_rows(places, demands, unit, "| {n} | {x} | {y} |", " {d} |")])


def json_ids(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    items = [
        {"id": n, "x": x, "y": y, **({"demand": demands[i]} if demands else {})} for i, (n, x, y) in enumerate(places)
    ]
    return json.dumps(items, indent=2)


def coordinates_word(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} at coordinates {x}, {y}", "; demand {d}"))


def paren_numbered(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{i}) {n} ({x}, {y})", " {d} {u}"))


def sentence_each(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return " ".join(_rows(places, demands, unit, "There is {n} at ({x}, {y})", ", which needs {d} {u}", "."))


@dataclass(frozen=True)
class Choices:
    """Every list a request is composed from."""

    layouts: Sequence[Layout]
    labels: Sequence[Sequence[str]]
    depot_names: Sequence[str]
    depot_phrases: Sequence[DepotSay]
    returns: Sequence[str]
    opens: Sequence[str]
    counts: Sequence[tuple[str, str]]
    limits: dict[str, list[str]]
    greetings: Sequence[str]
    noise: Sequence[str]
    units: Sequence[str]


TUNED = Choices(
    LAYOUTS,
    LABEL_STYLES,
    DEPOT_NAMES,
    DEPOT_PHRASES,
    RETURN_PHRASES,
    OPEN_PHRASES,
    COUNT_PHRASES,
    LIMIT_PHRASES,
    GREETINGS,
    NOISE,
    UNITS,
)
FRESH = Choices(
    layouts=[
        located_at,
        semicolon_pairs,
        csv_semicolons,
        equals_pairs,
        star_bullets,
        stop_table,
        json_ids,
        coordinates_word,
        paren_numbered,
        sentence_each,
    ],
    labels=[
        ["Site A", "Site B", "Site C", "Site D", "Site E", "Site F", "Site G", "Site H"],
        ["Corner Cafe", "Green Grocer", "Blue Door", "Red Barn", "Tall Tower", "Little Pub", "Big Mill", "Old Bank"],
        ["K1", "K2", "K3", "K4", "K5", "K6", "K7", "K8"],
        ["Mr Green", "Mrs White", "Dr Black", "Ms Scarlet", "Mr Plum", "Mrs Peacock", "Dr Mustard", "Ms Rose"],
        ["Ashby", "Brompton", "Carlow", "Dunmore", "Elston", "Fairley", "Glenholt", "Harwick"],
    ],
    depot_names=["Depot", "Yard", "Hub"],
    depot_phrases=[
        lambda d: f"Our {d[0]} is at ({_num(d[1])}, {_num(d[2])}); all routes start from the {d[0]}.",
        lambda d: f"Starting point: {d[0]} ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"All vans are based at the {d[0]} ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"Depart from the {d[0]} at ({_num(d[1])}, {_num(d[2])}).",
    ],
    returns=["Each route is a round trip from the {depot}.", "Then back to the {depot} at the end of the day."],
    opens=[
        "No return to the {depot} is needed.",
        "We don't go back to the {depot} afterwards.",
        "Routes end at their last stop, not at the {depot}.",
    ],
    counts=[
        ("We run {n} vans.", "As many vans as it takes."),
        ("There are {n} drivers and all of them must drive.", "Use any number of drivers."),
    ],
    limits={
        "max_route_length": [
            "Routes must stay below {v} in distance.",
            "Max route length: {v}.",
            "No route over {v} long, please.",
        ],
        "capacity": ["Capacity per van: {v} {unit}.", "Each vehicle holds {v} {unit} at most."],
        "max_stops_per_route": ["Max {v} stops per van.", "No more than {v} stops on a route."],
    },
    greetings=["", "Hello team, ", "Hiya - ", "Morning! "],
    noise=["", " Order ref 2024-117.", " Call me on 07700 900123.", " Budget code 88."],
    units=["bags", "cases", "units"],
)


# --- a second fresh set, written after the first one was fixed on, and run once before any fix -------------


def sits_at(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} sits at {x},{y}", " and wants {d} {u}"))


def unicode_arrow(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} → ({x}, {y})", " [{d} {u}]"))


def colon_xy(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n}: x={x}, y={y}", ", demand={d}"))


def keyed_parens(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} (x: {x}, y: {y})", " needs {d} {u}"))


def spaced_columns(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "name x y" + (" demand" if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, "{n} {x} {y}", " {d}")])


def json_by_name(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    if demands:
        return json.dumps({n: {"x": x, "y": y, "demand": demands[i]} for i, (n, x, y) in enumerate(places)})
    return json.dumps({n: [x, y] for n, x, y in places})


def located_bare(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "; ".join(_rows(places, demands, unit, "{n} located at {x}, {y}", " ({d} {u})"))


FRESH_2 = Choices(
    layouts=[sits_at, unicode_arrow, colon_xy, keyed_parens, spaced_columns, json_by_name, located_bare],
    labels=[
        ["Newcastle upon Tyne", "York", "New York", "Yorkshire Dales", "Bath", "Bristol", "Stoke", "Hull"],
        ["Unit 4B", "Unit 7", "Unit 12", "Unit 3A", "Unit 9", "Unit 15", "Unit 21", "Unit 2C"],
        ["St Anne's", "St John's", "Kings Arms", "Queens Park", "Bishops Gate", "Abbey Road", "Mill Hill", "Elm Row"],
        ["Ms. Lee", "Mr. Khan", "Dr. Ortiz", "Mrs. Hill", "Mr. Novak", "Ms. Grey", "Dr. Rao", "Mrs. Diaz"],
    ],
    depot_names=["Depot", "Base", "Store"],
    depot_phrases=[
        lambda d: f"Everything starts at the {d[0]} ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"The {d[0]} is our starting point, at ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"Leave the {d[0]} at ({_num(d[1])}, {_num(d[2])}) in the morning.",
    ],
    returns=["Come home to the {depot} at night.", "The vans always return to the {depot}."],
    opens=["Nobody needs to return to the {depot}.", "There's no need to get back to the {depot}."],
    counts=[
        ("{n} trucks are available and each must be used.", "Use as few or as many trucks as you like."),
        ("Spread the visits over {n} days.", "However many days it takes."),
    ],
    limits={
        "max_route_length": ["Each day's driving must not go beyond {v}.", "A single route is limited to {v}."],
        "capacity": ["Trucks carry {v} {unit} maximum.", "Load limit per truck is {v} {unit}."],
        "max_stops_per_route": ["Each truck visits {v} stops at most.", "Up to {v} stops per day."],
    },
    greetings=["", "Dear planner, ", "Quick question: "],
    noise=["", " Our office is on 5th Avenue.", " Invoice 3391 is attached."],
    units=["pallets", "sacks"],
)


# --- a third fresh set, written after the second had been fixed on, run once before any fix ---------------


def dash_bare(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} — {x}, {y}", " — {d} {u}"))


def at_xy_words(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n} at x={x} y={y}", ", load {d}"))


def bare_pipe_table(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = "Name | X | Y" + (" | Demand" if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, "{n} | {x} | {y}", " | {d}")])


def dash_bullets(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "- {n} ({x}, {y})", ", {d} {u}"))


def json_coords(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    items = [
        {"name": n, "coords": [x, y], **({"demand": demands[i]} if demands else {})}
        for i, (n, x, y) in enumerate(places)
    ]
    return json.dumps({"locations": items})


def stop_sentences(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return " ".join(_rows(places, demands, unit, "{n} is at ({x}, {y})", " and needs {d} {u}", "."))


FRESH_3 = Choices(
    layouts=[dash_bare, at_xy_words, bare_pipe_table, dash_bullets, json_coords, stop_sentences],
    labels=[
        ["Pier 1", "Pier 2", "Pier 3", "Pier 4", "Pier 5", "Pier 6", "Pier 7", "Pier 8"],
        ["The Old Forge", "The Crown", "The Swan", "The Bell", "The Anchor", "The Plough", "The Mitre", "The Ship"],
        ["North", "South", "East", "West", "Centre", "Harbour", "Airport", "Station"],
    ],
    depot_names=["Depot", "Office"],
    depot_phrases=[
        lambda d: f"Our head office is the {d[0]}: ({_num(d[1])}, {_num(d[2])}). All runs begin at the {d[0]}.",
        lambda d: f"We're based at the {d[0]}, ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"Routes originate at the {d[0]} ({_num(d[1])}, {_num(d[2])}).",
    ],
    returns=["Everyone comes back to the {depot}.", "Close each loop at the {depot}."],
    opens=["Don't come back to the {depot} at the end.", "Stop at the final customer; no return trip."],
    counts=[
        ("Book {n} vehicles.", "The number of vehicles is up to you."),
        ("Over {n} days please.", "No limit on the number of days."),
    ],
    limits={
        "max_route_length": ["Routes may be at most {v} long.", "Distance per route: max {v}."],
        "capacity": ["Van capacity {v} {unit}.", "Load per vehicle cannot exceed {v} {unit}."],
        "max_stops_per_route": ["Max. {v} stops per route.", "No route with more than {v} stops."],
    },
    greetings=["", "Hi there! ", "Good afternoon. "],
    noise=["", " Thanks, Sam (ext. 204).", " Deadline for this plan is the 14th."],
    units=["trays", "kg"],
)


# --- a fourth fresh set, with order rules, day assignments and balance, run once before any fix ------------


def numbered_colon(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{i}: {n} ({x}, {y})", " / {d} {u}"))


def comma_csv_quoted(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    head = '"place","x","y"' + (',"demand"' if demands else "")
    return "\n".join([head, *_rows(places, demands, unit, '"{n}",{x},{y}', ",{d}")])


def then_prose(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    parts = _rows(places, demands, unit, "{n} ({x}, {y}", "; {d} {u}", ")")
    return "The stops are " + ", ".join(parts[:-1]) + f", and finally {parts[-1]}."


FRESH_4 = Choices(
    layouts=[numbered_colon, comma_csv_quoted, then_prose],
    labels=[
        ["Maple", "Birch", "Cedar", "Willow", "Aspen", "Rowan", "Hazel", "Holly"],
        ["Client 1", "Client 2", "Client 3", "Client 4", "Client 5", "Client 6", "Client 7", "Client 8"],
    ],
    depot_names=["Depot", "Garage"],
    depot_phrases=[
        lambda d: f"The vans leave the {d[0]} at ({_num(d[1])}, {_num(d[2])}).",
        lambda d: f"Start point: the {d[0]}, ({_num(d[1])}, {_num(d[2])}).",
    ],
    returns=["At the end of the day they return to the {depot}.", "Each van comes back to the {depot}."],
    opens=["They do not need to return to the {depot}.", "No need to finish at the {depot}."],
    counts=[
        ("Use {n} vans in total.", "Use whatever number of vans works best."),
        ("It's a {n}-day job.", "Take as many days as you need."),
    ],
    limits={
        "max_route_length": ["A van may drive at most {v} per day.", "The distance limit per route is {v}."],
        "capacity": ["Each van fits {v} {unit}.", "Vans carry up to {v} {unit}."],
        "max_stops_per_route": ["A van can make at most {v} stops.", "Limit each route to {v} stops."],
        "precedence": ["{a} has to be visited before {b}.", "Go to {a} first, and only then {b}."],
        "assignment": ["{a} needs to be on day {d}.", "Schedule {a} for day {d}."],
        "makespan": ["Keep the routes balanced: the longest should be as short as possible.", "Minimise the makespan."],
    },
    greetings=["", "Hello, "],
    noise=["", " Room 12 is free for the briefing."],
    units=["crates", "boxes"],
)


# --- a fifth fresh set, written at the end of the session after every fix, run once and left as measured ---


def name_then_pair_words(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "Stop {n}: coordinates {x} and {y}", ", {d} {u} to drop"))


def tab_table_no_header(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "\n".join(_rows(places, demands, unit, "{n}\t({x}, {y})", "\t{d} {u}"))


def inline_semicolons(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    return "Addresses: " + "; ".join(_rows(places, demands, unit, "{n} ({x},{y})", " {d} {u}")) + "."


def yaml_inline_maps(places: Sequence[Place], demands: Sequence[float] | None, unit: str) -> str:
    rows = _rows(places, demands, unit, "  - {{name: {n}, x: {x}, y: {y}", ", demand: {d}", "}")
    return "customers:\n" + "\n".join(rows)


FRESH_5 = Choices(
    layouts=[name_then_pair_words, tab_table_no_header, inline_semicolons, yaml_inline_maps],
    labels=[
        ["Ash", "Beech", "Oak", "Elm", "Pine", "Yew", "Fir", "Larch"],
        ["R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8"],
        [
            "Greenway Farm",
            "Hilltop Café",
            "Riverside Inn",
            "Station Road",
            "Church Lane",
            "Mill House",
            "Bridge End",
            "Park View",
        ],
    ],
    depot_names=["Depot", "Warehouse"],
    depot_phrases=[
        lambda d: f"Our {d[0].lower()} sits at ({_num(d[1])}, {_num(d[2])}) and that is where the day starts.",
        lambda d: f"Begin at the {d[0]}, which is at ({_num(d[1])}, {_num(d[2])}).",
    ],
    returns=["Drivers go back to the {depot} when done.", "Every tour closes at the {depot}."],
    opens=["Drivers can go home from their last stop.", "No return leg to the {depot}."],
    counts=[
        ("Two or more is fine but use exactly {n} vans.", "Use as many vans as required."),
        ("Split this into {n} trips.", "Any number of trips."),
    ],
    limits={
        "max_route_length": ["Nobody should drive more than {v} on one route.", "Keep each trip within {v}."],
        "capacity": ["A van holds {v} {unit}.", "Vans are limited to {v} {unit}."],
        "max_stops_per_route": ["{v} stops per van at most.", "Each van handles no more than {v} stops."],
        "precedence": ["{b} cannot be visited until {a} is done.", "Visit {a} earlier than {b}."],
        "assignment": ["{a} is for day {d}.", "Day {d} must include {a}."],
        "makespan": ["Spread the work evenly across the vans.", "The busiest van should finish as early as possible."],
    },
    greetings=["", "Morning team. "],
    noise=["", " PO number 55123.", " We have 3 drivers on holiday next week."],
    units=["bags", "parcels"],
)


def _pick(rng: random.Random, name: str, options: Sequence[Any], choices: dict[str, int]) -> Any:
    index = rng.randrange(len(options))
    choices[name] = index
    return options[index]


def generate(count: int, seed: int = 0, share: Choices = TUNED) -> list[Generated]:
    """`count` requests composed from `share`'s choices (TUNED: the lists the readers were fixed on; FRESH:
    lists written once and never tuned on)."""
    rng = random.Random(seed)
    out = []
    for number in range(count):
        choices: dict[str, int] = {}
        layout = _pick(rng, "layout", share.layouts, choices)
        labels = _pick(rng, "labels", share.labels, choices)
        n = rng.randint(4, 7)
        names = rng.sample(list(labels), n)
        stops = tuple((name, float(rng.randint(0, 40)), float(rng.randint(0, 40))) for name in names)
        depot_name = _pick(rng, "depot_name", share.depot_names, choices)
        depot = (depot_name, float(rng.randint(0, 40)), float(rng.randint(0, 40)))
        while any((x, y) == depot[1:] for _, x, y in stops):
            depot = (depot_name, float(rng.randint(0, 40)), float(rng.randint(0, 40)))
        depot_say = _pick(rng, "depot_phrase", share.depot_phrases, choices)
        returns = rng.random() < 0.6
        ends = _pick(rng, "ends", share.returns if returns else share.opens, choices).format(depot=depot_name)
        kinds = [None, "max_route_length", "capacity", "max_stops_per_route"]
        kinds += [k for k in ("precedence", "assignment", "makespan") if k in share.limits]
        kind = _pick(rng, "constraint", kinds, choices)
        unit = _pick(rng, "unit", share.units, choices)
        demands = tuple(float(rng.randint(1, 6)) for _ in stops) if kind == "capacity" else None
        routes: int | None = 1
        count_text = ""
        constraint: tuple[str, Any] | None = None
        constraint_text = ""
        objective = "total_distance"
        if kind in ("precedence", "assignment", "makespan"):
            fixed, _free = _pick(rng, "count_phrase", share.counts, choices)
            phrase = _pick(rng, "limit_phrase", share.limits[kind], choices)
            first, second = rng.sample(names, 2)
            if kind == "precedence":
                constraint, constraint_text = ("precedence", (first, second)), phrase.format(a=first, b=second)
            else:
                routes = rng.randint(2, 3)
                count_text = fixed.format(n=routes)
                if kind == "assignment":
                    day = rng.randint(1, routes)
                    constraint, constraint_text = ("assignment", (first, day)), phrase.format(a=first, d=day)
                else:
                    objective, constraint_text = "longest_route", phrase
        elif kind is not None:
            fixed, free = _pick(rng, "count_phrase", share.counts, choices)
            if kind == "capacity":
                assert demands is not None
                value = float(max(max(demands), sum(demands) // 2 + 1))
                routes, count_text = None, free
            elif kind == "max_stops_per_route":
                value = float(rng.randint(2, max(2, n - 1)))
                routes, count_text = None, free
            else:  # long enough to reach every stop and come back, so the request is feasible
                reach = max(2 * math.dist(depot[1:], (x, y)) for _, x, y in stops)
                value = float(math.ceil(reach) + rng.randint(20, 80))
                routes = rng.randint(2, 3)
                count_text = fixed.format(n=routes)
            phrase = _pick(rng, "limit_phrase", share.limits[kind], choices)
            constraint_text = phrase.format(v=_num(value), unit=unit)
            constraint = (kind, value)
        greeting = _pick(rng, "greeting", share.greetings, choices)
        noise = _pick(rng, "noise", share.noise, choices)
        body = layout(stops, demands, unit)
        parts = [f"{greeting}{depot_say(depot)}", body, ends, count_text, constraint_text]
        text = "\n".join(p for p in parts if p) + noise
        truth = Truth(stops, depot, returns, routes, constraint, demands, objective)
        out.append(Generated(f"gen-{seed}-{number}", text, truth, choices, share is not TUNED))
    return out
