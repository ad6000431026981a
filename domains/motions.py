"""FOON's motion words read as the robot's skills, by what a verb means.

A motion is read in this order:

1. the phrase table (`MOTION_SKILLS`): every spelling FOON-111 uses,
   compounds included ("cook and stir" is heat and mix);
2. a wait: a motion that only lets time pass or that a UR5e cannot do (let it sit, ferment,
   rest, marinate, freeze, rise) is no robot step (`WAITS`);
3. a compound ("stir and fry", "flip and place"): its parts, each read on its own, in order;
4. a verb of the cooking lexicon (`LEXICON`), after lemmatising ("adding", "tossed");
   a verb whose meaning depends on its object (`add`: a liquid poured, a solid placed) is
   read with the unit's objects (`pours_from_vessel`);
5. an unknown verb: its nearest lexicon verb by spelling, when the two are close enough
   (`NEAREST_MIN`), and the reading says which it took.

Anything else is unsupported: the caller names the recipe and unit.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass

from domains.errors import UnsupportedMotionError
from domains.foon.model import FunctionalUnit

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


WAITS = frozenset({"sit", "let sit", "rest", "ferment", "marinate", "freeze", "rise", "proof",
                   "wait", "set aside", "cool", "let cool", "settle", "steep", "refrigerate"})

# Verbs a cook uses, each with the skills it stands for. "add" is read by its object.
LEXICON: dict[str, tuple[str, ...]] = {
    "add": ("pick-and-place",), "combine": ("mix",), "toss": ("mix",), "fold": ("mix",),
    "whisk": ("mix",), "beat": ("mix",), "stir": ("mix",), "mix": ("mix",), "blend": ("mix",),
    "knead": ("mix",), "mash": ("mix",), "drizzle": ("pour",), "crack": ("pour",),
    "pour": ("pour",), "strain": ("pour",), "drain": ("pour",), "squeeze": ("pour",),
    "break": ("cut",), "chop": ("cut",), "cut": ("cut",), "slice": ("cut",), "dice": ("cut",),
    "grate": ("cut",), "peel": ("cut",), "mince": ("cut",), "tear": ("cut",),
    "season": ("sprinkle",), "garnish": ("sprinkle",), "sprinkle": ("sprinkle",),
    "shake": ("sprinkle",), "dust": ("sprinkle",), "sift": ("sprinkle",),
    "roll": ("spread",), "spread": ("spread",), "brush": ("spread",), "coat": ("spread",),
    "shape": ("pick-and-place",), "flip": ("pick-and-place",), "stack": ("pick-and-place",),
    "place": ("pick-and-place",), "put": ("pick-and-place",), "move": ("pick-and-place",),
    "serve": ("pick-and-place",), "transfer": ("pick-and-place",), "layer": ("pick-and-place",),
    "arrange": ("pick-and-place",), "chill": ("pick-and-place",), "tuck": ("open",),
    "wrap": ("open",), "cover": ("open",), "open": ("open",), "close": ("open",),
    "scoop": ("scoop",), "ladle": ("scoop",), "spoon": ("scoop",),
    "cook": ("heat",), "fry": ("heat",), "bake": ("heat",), "boil": ("heat",),
    "simmer": ("heat",), "toast": ("heat",), "grill": ("heat",), "roast": ("heat",),
    "saute": ("heat",), "steam": ("heat",), "melt": ("heat",), "heat": ("heat",),
    "sear": ("heat",), "broil": ("heat",), "warm": ("heat",), "microwave": ("heat",),
    "preheat": ("switch",),
}
# A verb whose skill is decided by what it moves: poured out of a vessel, else placed.
BY_OBJECT = {"add": ("pour", "pick-and-place")}
NEAREST_MIN = 0.8
_COMPOUND = re.compile(r"\s*(?:\band\b|&|,|\bthen\b)\s*")


@dataclass(frozen=True)
class MotionReading:
    """What a motion means to the robot. `skills` is empty for a wait; `nearest` names the
    lexicon verb an unknown word was read as."""

    motion: str
    skills: tuple[str, ...]
    wait: bool = False
    nearest: str | None = None


def lemma(word: str) -> str:
    """A verb's lexicon form: "adding" -> "add", "tossed" -> "toss", "slices" -> "slice"."""
    if word in LEXICON or word in WAITS:
        return word
    for suffix, restore in (("ing", ""), ("ing", "e"), ("ed", ""), ("ed", "e"), ("d", ""),
                            ("es", ""), ("s", "")):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            stem = word[:-len(suffix)] + restore
            if stem in LEXICON or stem in WAITS:
                return stem
            if len(stem) > 2 and stem[-1] == stem[-2] and stem[:-1] in LEXICON:
                return stem[:-1]  # "chopped" -> "chopp" -> "chop"
    return word


def read_motion(motion: str, pours_from_vessel: bool = False) -> MotionReading | None:
    """The reading of one motion (see the module's docstring), or None when nothing fits.
    `pours_from_vessel` says whether the unit's moving ingredient comes out of a vessel,
    for the verbs read by their object."""
    name = normalise_motion(motion)
    if name in MOTION_SKILLS:
        return MotionReading(name, tuple(sorted(MOTION_SKILLS[name])))
    if name in WAITS or lemma(name) in WAITS:
        return MotionReading(name, (), wait=True)
    parts = [p for p in _COMPOUND.split(name) if p]
    if len(parts) > 1:
        readings = [read_motion(p, pours_from_vessel) for p in parts]
        if any(r is None for r in readings):
            return None
        skills = {s for r in readings if r is not None for s in r.skills}
        nearest = next((r.nearest for r in readings if r is not None and r.nearest), None)
        return MotionReading(name, tuple(sorted(skills)), wait=not skills, nearest=nearest)
    return _read_verb(name, pours_from_vessel)


def _read_verb(name: str, pours_from_vessel: bool) -> MotionReading | None:
    words = name.split()
    verb = lemma(words[0]) if words else ""
    nearest = None
    if verb not in LEXICON:
        close = difflib.get_close_matches(verb, list(LEXICON), n=1, cutoff=NEAREST_MIN)
        if not close:
            return None
        verb = nearest = close[0]
    if verb in BY_OBJECT:
        poured, placed = BY_OBJECT[verb]
        return MotionReading(name, (poured if pours_from_vessel else placed,), nearest=nearest)
    return MotionReading(name, tuple(sorted(LEXICON[verb])), nearest=nearest)


def skills_for(motion: str, where: str = "") -> tuple[str, ...]:
    """The robot skills a FOON motion maps onto, read without its unit's objects; () for a
    wait. Raises UnsupportedMotionError (naming `where`) if nothing fits."""
    reading = read_motion(motion)
    if reading is None:
        raise UnsupportedMotionError(motion, where)
    return reading.skills


def unit_skills(unit: FunctionalUnit, where: str = "") -> tuple[str, ...]:
    """The skills of one unit's motion, read with its objects; () for a wait."""
    reading = read_motion(unit.motion, pours_from_vessel(unit))
    if reading is None:
        raise UnsupportedMotionError(unit.motion, where)
    return reading.skills


def pours_from_vessel(unit: FunctionalUnit) -> bool:
    """The unit's moving ingredient comes out of something it lies in (milk in its carton,
    oil in a cup), or the moving thing holds food: what is added from there is poured."""
    return any(node.moves and (node.contents or (node.location and node.location[0] == "in"))
               for node in unit.inputs)
