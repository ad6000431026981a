"""Equipment a recipe's text may call for that a kitchen may lack: a grill, a stand mixer.

A recipe that needs one is refused before any conversion, with the equipment named: no
amount of planning makes a frying pan into a smoker. Each entry is a kitchen fact (what the
appliance is called in recipes), matched as whole words in the instructions. Equipment the
default kitchen has an honest stand-in for is not listed: a hand mixer's work is done with
the whisk, a food processor's with the blender, a broiler is the oven's top element, and a
refrigerator or freezer step is a wait (`domains.motions.WAITS`).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from domains.cooking.kitchen import Kitchen

# Equipment name -> the phrases recipes use for it (regular expressions over lower case).
EQUIPMENT_PHRASES: dict[str, tuple[str, ...]] = {
    # A grill pan is a pan, and "grilled cheese" is made in one; the grill itself is
    # lit, preheated, oiled, or food goes on or over it.
    "grill": (r"\b(?:preheat|heat|light|prepare|oil|clean)\s+(?:an?\s+|the\s+|your\s+)?"
              r"(?:outdoor\s+|charcoal\s+|gas\s+)?grill\b(?!\s+pan)",
              r"\b(?:on|onto|over|off)\s+(?:the\s+|a\s+)?(?:hot\s+)?grill\b(?!\s+pan)",
              r"\bgrill\s+(?:grates?|rack)\b", r"\bcharcoal\b",
              r"\b(?:barbecue|bbq)\b(?!\s+(?:sauce|seasoning|rub|spice))"),  # bbq sauce is a sauce
    "stand mixer": (r"\bstand\s+mixer\b", r"\bdough\s+hook\b", r"\bpaddle\s+attachment\b"),
    "slow cooker": (r"\bslow\s+cooker\b", r"\bcrock[\s-]?pot\b"),
    "pressure cooker": (r"\bpressure\s+cooker\b", r"\binstant\s+pot\b"),
    "deep fryer": (r"\bdeep[\s-]fryer\b",),
    "air fryer": (r"\bair[\s-]fryer\b",),
    "smoker": (r"\bsmoker\b",),
    "waffle iron": (r"\bwaffle\s+(?:iron|maker)\b",),
    "ice cream maker": (r"\bice\s+cream\s+(?:maker|machine)\b",),
    "rice cooker": (r"\brice\s+cooker\b",),
    "bread machine": (r"\bbread\s+(?:machine|maker)\b",),
    "dehydrator": (r"\bdehydrator\b",),
    "sous vide": (r"\bsous[\s-]vide\b",),
    "pasta machine": (r"\bpasta\s+(?:machine|roller)\b",),
    "skewers": (r"\bskewers?\b",),
    "juicer": (r"\bjuicer\b",),
    "spiralizer": (r"\bspiral(?:izer|iser)\b",),
    "pizza stone": (r"\bpizza\s+stone\b",),
    "kitchen torch": (r"\b(?:kitchen|blow|cooking)\s*torch\b",),
    "fire": (r"\bcampfire\b", r"\bopen\s+fire\b"),
}
# An equipment word this many words from an "or" is one of two ways ("a slow cooker or a
# heavy pot"): the kitchen may have the other.
ALTERNATIVE_REACH = 4
_COMPILED = {name: tuple(re.compile(p) for p in phrases) for name, phrases in EQUIPMENT_PHRASES.items()}


def equipment_needed(instructions: Iterable[str]) -> tuple[str, ...]:
    """The listed equipment the instructions call for, in the table's order; equipment
    named as one of two ways ("... or ...") is not needed."""
    text = " ".join(instructions).lower()
    return tuple(name for name, patterns in _COMPILED.items()
                 if any(not _an_alternative(text, m) for p in patterns for m in p.finditer(text)))


def _an_alternative(text: str, match: re.Match[str]) -> bool:
    before, after = text[:match.start()].split(), text[match.end():].split()
    around = before[-ALTERNATIVE_REACH:] + after[:ALTERNATIVE_REACH]
    return "or" in (word.strip(".,;:()") for word in around)


def missing_equipment(instructions: Iterable[str], kitchen: Kitchen) -> tuple[str, ...]:
    """The equipment the instructions call for that `kitchen` has no object of that name for."""
    return tuple(name for name in equipment_needed(instructions) if name not in kitchen)
