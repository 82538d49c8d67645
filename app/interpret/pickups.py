"""Pickups and deliveries: "pick up parcel 1 at P1 and deliver it to D1", "collect at A, drop it off at B",
"pick up the samples at A and drop them at B",
"carry a parcel from P2 to D2". Goods must be picked up before they can be delivered, so each such pair is
a precedence rule (pickup before delivery) even when no sentence says "before".
"""

from __future__ import annotations

import re

from app.interpret.mentions import Mention

_PICKUP = re.compile(
    r"\b(?:pick(?:s|ing|ed)?\s+(?:\w+\s+){0,3}?up|pick-?ups?|collect(?:s|ing|ed)?|fetch(?:es|ing|ed)?|load(?:s|ing)?)\b"
    r"[^.;!?\n]{0,40}$",
    re.IGNORECASE,
)
_DELIVERY = re.compile(
    r"\b(?:deliver(?:s|ing|ed)?|drop(?:s|ping|ped)?(?:\s+(?:it|them|\w+))?(?:\s+off)?|bring(?:s|ing)?|"
    r"tak(?:e|es|ing)|carr(?:y|ies|ying)|unload(?:s|ing)?|hand(?:s|ing)?(?:\s+(?:it|them))?(?:\s+(?:in|over))?|"
    r"giv(?:e|es|ing)|leav(?:e|es|ing)\s+(?:it|them)|return(?:s|ing)?\s+(?:it|them))\b[^.;!?\n]{0,40}\b(?:to|at)\s+"
    r"(?:the\s+)?$",
    re.IGNORECASE,
)
_GOODS_FROM = re.compile(
    r"\b(?:parcels?|packages?|items?|goods|loads?|orders?|shipments?|boxes|crates?|passengers?|deliver\w*|"
    r"carr(?:y|ies|ying)|bring(?:s|ing)?|transport\w*|mov(?:e|es|ing)|ship(?:s|ping)?)\b[^.;!?\n]{0,30}"
    r"\bfrom\s+(?:the\s+)?$",
    re.IGNORECASE,
)
_TO = re.compile(r"^\s*(?:\([^)]*\)\s*)?,?\s*(?:to|->|→)\s+(?:the\s+)?$", re.IGNORECASE)


def pickup_pairs(text: str, pairs: list[tuple[Mention, Mention, str]]) -> list[tuple[Mention, Mention]]:
    """(pickup, delivery) for consecutive mentions that a sentence pairs as goods moved from one to the
    other; `pairs` are consecutive mentions within one sentence with the words between them."""
    found: list[tuple[Mention, Mention]] = []
    last: tuple[Mention, Mention] | None = None
    for a, b, between in pairs:
        # only the words since the place before count: in "pick up at A, deliver to B and to C", B is no pickup
        start = a.start - 60 if last is None or last[1] is not a else max(last[0].end, a.start - 60)
        before = text[max(0, start) : a.start]
        last = (a, b)
        picked = _PICKUP.search(before) and _DELIVERY.search(between)
        moved = _GOODS_FROM.search(before) and _TO.match(between)
        if (picked or moved) and a.place.label != b.place.label:
            found.append((a, b))
    return found
