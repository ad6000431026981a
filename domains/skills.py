"""The robot's skills and the one table that maps FOON's motions onto them.

FOON names well over a hundred motions; the robot has ten skills. A FOON motion that
combines two (for example "cook and stir") maps onto both, which is why a subgoal carries
a set of actions.
"""

from __future__ import annotations

from domains.errors import UnsupportedMotionError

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

# Every FOON motion spelling we support, lower case, without FOON's `*`.
MOTION_SKILLS: dict[str, tuple[str, ...]] = {}


def _map(skills: tuple[str, ...], *motions: str) -> None:
    for motion in motions:
        MOTION_SKILLS[motion] = skills


_map(("pick-and-place",), "pick-and-place", "pick and place", "place", "put", "put inside",
     "insert", "remove", "take out", "move", "transfer", "flip", "turn over", "dip", "attach",
     "detach", "throw away", "discard", "tear and place", "stack", "serve", "wash", "rinse",
     "soak", "chill", "shape", "press", "fill with water", "fold and pinch")
_map(("pour",), "pour", "pour and scrape", "scrape and pour", "scrape", "fill", "drain",
     "measure", "squeeze", "squeeze and scrape", "crack", "empty", "strain", "drizzle",
     "drip", "pour and strain")
_map(("scoop",), "scoop", "scoop and pour", "ladle", "spoon", "skim", "scoop and place")
_map(("sprinkle",), "sprinkle", "spray", "shake", "season", "dust", "sift", "salt", "rim")
_map(("mix",), "mix", "stir", "beat", "whisk", "fold", "blend", "knead", "mash", "combine",
     "toss", "whip", "cream", "muddle", "mix and mash")
_map(("cut",), "cut", "chop", "slice", "dice", "mince", "peel", "grate", "grind", "core",
     "cut open", "cut off ends", "tear", "tear apart", "halve", "quarter", "cube", "julienne",
     "pull apart", "shred", "zest", "crush", "pit", "trim", "take apart", "divide",
     "make slits", "cut off skin", "break apart", "shave", "cut with slits", "poke", "cut in half")
_map(("spread",), "spread", "brush", "coat", "roll", "smear", "butter", "flatten", "rub",
     "glaze", "frost")
_map(("heat",), "cook", "heat", "bake", "boil", "fry", "simmer", "toast", "grill", "roast",
     "microwave", "melt", "saute", "sauté", "steam", "broil", "poach", "scramble", "warm",
     "press and cook", "defrost")
_map(("switch",), "turn on", "turn off", "preheat", "light", "switch on", "switch off")
_map(("open",), "open", "close", "cover", "uncover", "unwrap", "wrap", "rip open", "seal",
     "unseal", "unscrew", "screw", "tear and cover")
_map(("heat", "mix"), "cook and stir", "stir fry", "stir-fry")
_map(("mix", "pour"), "pour and stir", "pour and mix", "pour and blend", "mix and pour")
_map(("pour", "spread"), "pour and spread")
_map(("pick-and-place", "spread"), "place and spread")
_map(("heat", "pick-and-place"), "cook and flip")
_map(("scoop", "spread"), "scoop and spread")
_map(("cut", "sprinkle"), "grind and sprinkle", "grate and sprinkle")
_map(("cut", "pour"), "grind and pour")


def normalise_motion(motion: str) -> str:
    """FOON's motion spelling without `*`, extra blanks or case."""
    return " ".join(motion.replace("*", " ").lower().split())


def skills_for(motion: str, where: str = "") -> tuple[str, ...]:
    """The robot skills a FOON motion maps onto; raises UnsupportedMotionError if none."""
    skills = MOTION_SKILLS.get(normalise_motion(motion))
    if skills is None:
        raise UnsupportedMotionError(motion, where)
    return tuple(sorted(skills))


def is_supported(motion: str) -> bool:
    return normalise_motion(motion) in MOTION_SKILLS
