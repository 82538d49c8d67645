"""How the trip travels: "by road", "driving distance", "on the roads" ask for the road engine's distances
(metric 'road' on real places); "by bike", "cycling", "on foot", "walking" name its profile; "as the crow
flies", "straight line", "great circle" keep straight lines even where road tiles are configured.
"""

from __future__ import annotations

import re

from app.interpret.facts import Facts, Prose

_BY_ROAD = re.compile(
    r"\b(?:by\s+road|road\s+distances?|driving\s+(?:distances?|times?|kilomet(?:er|re)s|km|miles)|"
    r"(?:real|actual)\s+(?:road|driving)\s+(?:distances?|km|miles|routes?)|on\s+the\s+(?:actual\s+)?roads|"
    r"along\s+the\s+(?:roads|streets)|street\s+distances?|by\s+car\s+on\s+the\s+roads)\b",
    re.IGNORECASE,
)
_STRAIGHT = re.compile(
    r"\b(?:as\s+the\s+crow\s+flies|straight[- ]line|great[- ]circle|haversine|bird'?s[- ]eye|beeline)\b", re.IGNORECASE
)
_PROFILES = (
    (
        "bicycle",
        re.compile(r"\b(?:by\s+(?:bike|bicycle|cycle)|cycling|on\s+(?:a\s+|my\s+)?(?:bike|bicycle)|cyclists?)\b", re.I),
    ),
    ("foot", re.compile(r"\b(?:on\s+foot|walking|by\s+foot|walk(?:s|ed)?\s+(?:it|there|round))\b", re.I)),
)


def read_travel(prose: Prose) -> Facts:
    """by_road (True for the road engine, False for straight lines said outright) and the profile."""
    text = prose.text
    facts = Facts()
    if _BY_ROAD.search(text) and not _STRAIGHT.search(text):
        facts.by_road = True
        facts.profile = next((name for name, cue in _PROFILES if cue.search(text)), None)
    elif _STRAIGHT.search(text):
        facts.by_road = False
    return facts
