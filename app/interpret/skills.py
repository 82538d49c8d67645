"""Skills: "only the refrigerated van can take the fish", "the pharmacy needs the chilled truck", "Ann is the
only one who can do the boiler at Hill Farm", "the fish must go on Van B".

Each rule says which vehicle (words naming it: a name, "the refrigerated van") may serve what (a place, or
goods at a place: "the fish" at the fish market). Both are resolved when the spec is built
(app/interpret/fleet_spec.py): the stop requires a skill only that vehicle has, and a vehicle or stop the
words do not find is asked about, never guessed.
"""

from __future__ import annotations

import re

from app.interpret.facts import Facts, Prose, SkillWords
from app.interpret.fleet_vehicles import VEHICLE

_VEH = (
    rf"(?<![\w-])(?P<veh>(?:(?!(?:can|may|one|only)\b)[a-z][a-z-]*\s+){{0,2}}?(?i:{VEHICLE}|driver)\b(?:\s+(?:[A-Z]\b|\d{{1,3}}\b))?|"
    rf"(?i:van|truck|lorry|car|bike)\s+(?:[A-Z]|\d{{1,3}})\b|[A-Z][a-z]+\b)"
)
_VERB = (
    r"(?i:take|carry|serve|visit|deliver(?:\s+to)?|do|handle|go\s+to|reach|transport|bring|get\s+to|supply|"
    r"look\s+after|see\s+to)"
)
_TARGET = r"(?P<target>[^.;,\n()]{1,60}?)(?=\s*(?:[.;,\n()]|$|\s+(?i:and|but|because|since|as|so)\s))"
_RULES = (
    re.compile(
        rf"\b(?i:only)\s+(?i:the\s+|our\s+)?{_VEH}\s+(?i:can|may|is\s+(?:able|allowed)\s+to|could)\s+{_VERB}\s+"
        rf"{_TARGET}"
    ),
    re.compile(
        rf"\b(?i:the\s+)?{_VEH}\s+(?i:is|'s)\s+(?i:the\s+only\s+(?:one|vehicle|van|truck|driver))\s+(?i:that|who|"
        rf"which)\s+(?i:can|may|could)\s+{_VERB}\s+{_TARGET}"
    ),
    re.compile(
        rf"(?P<target2>(?i:the\s+)?[\w' -]{{1,40}}?)\s+(?i:needs|requires|must\s+go\s+(?:on|in|with|by)|"
        rf"has\s+to\s+go\s+(?:on|in|with|by)|can\s+only\s+go\s+(?:on|in|with|by)|(?:is|are)\s+(?:only\s+)?for)\s+(?i:the\s+|our\s+)?"
        rf"{_VEH}(?=\s*(?:[.;,\n]|$|\s+(?i:and|but|because|since|as|so)\s))"
    ),
)
_BY = re.compile(
    rf"(?P<target2>(?i:the\s+)?[\w' -]{{1,40}}?)\s+(?i:can|may|must|should|is\s+to|are\s+to)\s+(?i:only\s+)?be\s+"
    rf"(?i:only\s+)?(?i:served|visited|done|delivered|reached|handled|taken|carried)\s+(?i:only\s+)?by\s+"
    rf"(?i:the\s+|our\s+)?{_VEH}(?=\s*(?:[.;,\n]|$|\s+(?i:and|but|because|since|as|so)\s))"
)  # "the Dairy can only be served by Van A"
_NOT_GOODS = re.compile(r"^(?:it|they|this|that|everything|each|every|all|which|who)\b", re.IGNORECASE)


def read_skills(prose: Prose) -> Facts:
    """Each rule saying that only one vehicle may serve a stop (or the goods of one)."""
    text, facts = prose.text, Facts()
    for pattern in (*_RULES, _BY):
        for match in pattern.finditer(text):
            target = match.groupdict().get("target") or match.group("target2")
            target = re.sub(r"^(?:the|a|an|our|my)\s+", "", " ".join(target.split()), flags=re.IGNORECASE)
            vehicle = re.sub(r"^(?:the|our)\s+", "", " ".join(match.group("veh").split()), flags=re.IGNORECASE)
            if not target or _NOT_GOODS.match(target):
                continue
            if re.fullmatch(rf"{VEHICLE}\s+\d+", vehicle, re.IGNORECASE):
                continue  # "Builders Yard has to go on van 2": route 2, the ordering reader's assignment
            start = max(text.rfind(c, 0, match.start()) for c in ".;\n") + 1
            end = min([i for i in (text.find(c, match.end()) for c in ".;\n") if i >= 0] or [len(text)])
            rule = SkillWords(vehicle=vehicle, target=target, sentence=" ".join(text[start:end].split()))
            if rule not in facts.skill_rules:
                facts.skill_rules.append(rule)
    return facts
