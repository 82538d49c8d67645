"""The largest numbers a problem may carry, so that every engine's arithmetic stays exact.

PyVRP and OR-Tools work on int64 after scaling by up to 1000, the C tour engine on float64 sums, the exact
DP on float64 labels. With every distance, amount and clock reading at most MAX_MAGNITUDE, a leg scaled by
1000 is at most 1e12 and a route of 10,000 such legs 1e16: far inside int64 (9.2e18), and a float64 sum of
such values keeps integers exact to 2**53 (9.0e15) for the sizes the engines see. Beyond these bounds a
request is refused with the field named, never solved with wrapped or overflowed numbers.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

MAX_MAGNITUDE = 1e9  # distances, demands, capacities, route limits, prizes, times and windows
MAX_COORDINATE = 1e8  # x/y: the longest euclidean leg, 2.9e8, stays under MAX_MAGNITUDE
MIN_SPEED = 1e-3  # travel time is distance / speed: at most 1e12, still exact in int64 after scaling
MAX_SPEED = 1e9

Amount = Annotated[float, Field(ge=0, le=MAX_MAGNITUDE, allow_inf_nan=False)]
PositiveAmount = Annotated[float, Field(gt=0, le=MAX_MAGNITUDE, allow_inf_nan=False)]
Clock = Annotated[float, Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE, allow_inf_nan=False)]
Speed = Annotated[float, Field(ge=MIN_SPEED, le=MAX_SPEED, allow_inf_nan=False)]
MAX_COUNT = 10_000  # routes, stops per route, a day's number, "exactly k": as many as a spec has locations
