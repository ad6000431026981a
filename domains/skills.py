"""The robot's skills. FOON's motions are read as these by `domains.motions`; a motion
that combines two (for example "cook and stir") maps onto both, which is why a subgoal
carries a set of actions.
"""

from __future__ import annotations

SKILLS: tuple[str, ...] = (
    "pick-and-place",  # move an ingredient, a container or a tool to a place
    "pour",            # tip an ingredient out of its container into a target
    "scoop",           # move an ingredient with a spoon or ladle
    "sprinkle",        # shake a granular ingredient out of a shaker or a pinch onto a target
    "mix",             # stir, whisk or beat what a vessel holds with a utensil
    "cut",             # knife (or grater, peeler) work on a cutting board
    "spread",          # spread a soft ingredient over another with a knife
    "heat",            # cook what a vessel holds on or in a switched-on heat source
    "switch",          # turn an appliance on or off
    "open",            # open, close, cover or uncover a container
)

# Skills that carry the object to the target (the rest work it where it lies).
MOVING_SKILLS = frozenset({"pick-and-place", "pour", "scoop", "sprinkle", "spread"})
# Skills the robot needs a tool in hand for.
TOOL_SKILLS = ("cut", "mix", "scoop", "spread")
