"""Shipments: "collect the parcel at the post office and bring it to Mrs Lee", "pick up 3 boxes at A and
deliver them to B", "carry a crate from P2 to D2": a load picked up at one place and delivered at another,
by the same vehicle, pickup first.

The pairs are the ones app/interpret/pickups.py finds (the ordering reader makes each a precedence rule);
in a fleet problem (app/interpret/fleet_spec.py) each becomes a `pickup_delivery` constraint instead, which
also keeps both ends on one vehicle and carries the load in between.
"""

from __future__ import annotations

from app.interpret.facts import Facts, Prose
from app.interpret.mentions import find_mentions
from app.interpret.ordering import _pairs
from app.interpret.pickups import pickup_pairs


def read_shipments(prose: Prose) -> Facts:
    """(pickup, delivery) for each load the prose says is moved from one place to another."""
    text = prose.text
    pairs = _pairs(text, find_mentions(text, prose.book))
    found = [(a.place.label, b.place.label) for a, b in pickup_pairs(text, pairs)]
    return Facts(shipments=list(dict.fromkeys(found)))
