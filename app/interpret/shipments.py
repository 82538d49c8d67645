"""Shipments: "collect the parcel at the post office and bring it to Mrs Lee", "pick up 3 boxes at A and
deliver them to B", "carry a crate from P2 to D2": a load picked up at one place and delivered at another,
by the same vehicle, pickup first.

The pairs are the ones app/interpret/pickups.py finds (the ordering reader makes each a precedence rule);
in a fleet problem (app/interpret/fleet_spec.py) each becomes a `pickup_delivery` constraint instead, which
also keeps both ends on one vehicle and carries the load in between.
"""

from __future__ import annotations

import re

from app.interpret.facts import Facts, Prose
from app.interpret.mentions import find_mentions
from app.interpret.ordering import _pairs
from app.interpret.pickups import pickup_pairs

_AMOUNT = re.compile(
    r"\b(?P<n>\d+(?:\.\d+)?)\s*(?:boxes|crates?|pallets?|parcels?|packages?|items?|bags?|cases?|kg|tons?|tonnes?|"
    r"litres?|liters?|units?|cylinders?|sacks?)\b[^.;!?\n\d]{0,40}$",
    re.IGNORECASE,
)  # "pick up 3 boxes at A": how much the shipment carries, said before its pickup


def read_shipments(prose: Prose) -> Facts:
    """(pickup, delivery) for each load the prose says is moved from one place to another, and its amount
    when a number of boxes, crates ... is said between the sentence's start and the pickup."""
    text, facts = prose.text, Facts()
    pairs = _pairs(text, find_mentions(text, prose.book))
    for a, b in pickup_pairs(text, pairs):
        pair = (a.place.label, b.place.label)
        if pair in facts.shipments:
            continue
        facts.shipments.append(pair)
        start = max(text.rfind(c, 0, a.start) for c in ".;!?\n") + 1
        amount = _AMOUNT.search(text, start, a.start)
        if amount is not None:
            facts.shipment_amounts[pair] = float(amount.group("n"))
    return facts
