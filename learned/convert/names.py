"""Noun phrases to names: which ingredient, product or kitchen object a cook's words mean.

A phrase meets a name by its words (singular, stop words dropped, `learned.convert.words`):
the whole name spelled out wins ("brown sugar" over "sugar"), then the most shared words
where the head noun of one is among the words of the other ("the oil" is the olive oil,
"the chicken" the chicken thighs). Ties go to a name not used yet, then to the first one
listed, so that "the cheese" after the parmesan names the mozzarella.

Kitchen objects are read through `KITCHEN_SYNONYMS`, longest phrase first, over the
phrase's words with sizes kept ("medium bowl" is the large bowl).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from domains.cooking.catalogue import CATALOGUE, Ingredient
from domains.kinds import is_tool_label
from learned.convert.kitchen_words import KITCHEN_SYNONYMS, MAX_PHRASE, SERVING_PLURALS
from learned.convert.words import name_words, singular

# Words that name a product a cook made, not one ingredient.
PRODUCT_WORDS = frozenset("""mixture batter dough sauce dressing filling glaze frosting icing
marinade paste soup stew topping streusel syrup custard""".split())
# A cook's word for a kind of ingredient ("cook the pasta", "add the herbs") -> the
# catalogue kind it names.
KIND_WORDS = {"pasta": "pasta", "noodle": "pasta", "meat": "meat", "fish": "fish",
              "herb": "herb", "spice": "spice", "vegetable": "vegetable", "veggie": "vegetable",
              "veg": "vegetable", "fruit": "fruit", "nut": "nut"}
# Words that name a place on a thing, not a thing: "the centre of the pan" is the pan.
PLACE_WORDS = frozenset("top center centre middle side bottom edge surface half".split())
EXACT, WHOLE_NAME, SHARED, HEAD = 1000, 100, 10, 5


def score(phrase: Sequence[str], name: Sequence[str]) -> int:
    """How well phrase words meet a name's words; 0 when they do not."""
    if not phrase or not name:
        return 0
    if tuple(phrase) == tuple(name):
        return EXACT + len(name)
    n = len(name)
    if any(tuple(phrase[i:i + n]) == tuple(name) for i in range(len(phrase) - n + 1)):
        return WHOLE_NAME + n
    shared = set(phrase) & set(name)
    if not shared or (phrase[-1] not in name and name[-1] not in phrase):
        return 0
    return SHARED * len(shared) + HEAD


def best_name(phrase: Sequence[str], names: Iterable[str], used: set[str],
              aliases: Mapping[str, str] | None = None) -> tuple[str, int] | None:
    """The name `phrase` (name words) most likely means, with its score; None if none fits.
    A name's alias (the catalogue entry an ingredient is typed as) names it too: the text
    calls the "navel end brisket" of its list "the beef"."""
    best: tuple[int, int, int, str] | None = None
    aliases = aliases or {}
    for order, name in enumerate(names):
        found = score(phrase, name_words(name))
        if name in aliases:
            found = max(found, score(phrase, name_words(aliases[name])))
        if found and (best is None or (found, name not in used, -order) > best[:3]):
            best = (found, name not in used, -order, name)
    return (best[3], best[0]) if best else None


def kitchen_object(words: Sequence[str], kitchen: Sequence[str]) -> tuple[str, bool] | None:
    """The kitchen object the words name (raw tokens, sizes kept), and whether only the
    bare word "pan" named it (the caller reads that by what the recipe is doing); None
    when they name none. Tools are no places: "a spoonful" names no spoon."""
    places = [k for k in kitchen if not is_tool_label(k)]
    for word in words:
        if word in SERVING_PLURALS and SERVING_PLURALS[word] in places:
            return SERVING_PLURALS[word], False
    plain = [singular(w) for w in words if w.isalpha()]
    for length in range(min(MAX_PHRASE, len(plain)), 0, -1):
        for i in range(len(plain) - length + 1):
            phrase = tuple(plain[i:i + length])
            for candidate in KITCHEN_SYNONYMS.get(phrase, ()):
                if candidate in places:
                    return candidate, phrase == ("pan",)
    joined = f" {' '.join(plain)} "
    for name in places:  # a kitchen of the caller's own, named in full
        if f" {name} " in joined:
            return name, False
    return None


# Words that say how a thing is added: poured, sprinkled, cracked, or placed.
_POURED_WORDS = frozenset("""oil milk water broth stock juice cream sauce vinegar wine syrup
extract honey buttermilk yogurt puree flour sugar rice oat oats cornstarch cocoa beer
liqueur rum brandy coconut cornmeal breadcrumb quinoa lentil bean chickpea""".split())
_SPRINKLED_WORDS = frozenset("""salt pepper powder spice flake flakes cumin paprika oregano
thyme cinnamon nutmeg seasoning chili chilli cayenne turmeric coriander parsley basil
cilantro dill rosemary sage chive zest seed sprinkle""".split())
_SPRINKLED_KINDS = frozenset({"spice", "herb"})


def entry_of(name: str, typed: str | None = None) -> Ingredient | None:
    """What `name` is: its catalogue entry, else the entry it is typed as (`typed`, the
    task's `typed_as`), else None."""
    return CATALOGUE.get(name) or (CATALOGUE.get(typed) if typed else None)


# The affordance a moving or cutting skill asks of a raw ingredient (a product affords
# them all; a cracked egg and a heated solid pour, a heated solid scoops).
SKILL_AFFORDANCE = {"pour": "pourable", "sprinkle": "sprinklable", "cut": "cuttable",
                    "spread": "spreadable", "scoop": "scoopable"}


def affords(skill: str, entry: Ingredient | None, cracked: bool = False, heated: bool = False) -> bool:
    """Whether an ingredient typed as `entry` can undergo `skill` (True for a skill that
    asks nothing, and for a name the catalogue does not type: nothing says it cannot)."""
    wanted = SKILL_AFFORDANCE.get(skill)
    if wanted is None or entry is None or entry.affords(wanted):
        return True
    if skill == "pour" and (cracked or heated or entry.affords("crackable")):
        return True
    return skill == "scoop" and heated


def add_verb(name: str, is_product: bool, cracked: bool, typed: str | None = None,
             melted: bool = False) -> str:
    """How a cook's "add" moves `name`: crack an egg not yet cracked, sprinkle a spice or
    herb, pour what pours (a melted butter too), place anything else (the kind and
    affordances of its catalogue entry or of the entry it is `typed` as, else the name's
    words)."""
    if melted:
        return "pour"
    entry = None if is_product else entry_of(name, typed)
    if entry is not None:
        if entry.affords("crackable") and not cracked:
            return "crack"
        if entry.kind in _SPRINKLED_KINDS and entry.affords("sprinklable"):
            return "sprinkle"
        return "pour" if entry.affords("pourable") else "place"
    if is_product:
        return "pour"
    words = set(name_words(name))
    if "egg" in words and not cracked:
        return "crack"
    if words & _SPRINKLED_WORDS:
        return "sprinkle"
    return "pour" if words & _POURED_WORDS else "place"


def is_seasoning(name: str, typed: str | None = None) -> bool:
    """A spice or herb (sprinkled), by the catalogue or the name's words."""
    entry = entry_of(name, typed)
    if entry is not None:
        return entry.kind in _SPRINKLED_KINDS and entry.affords("sprinklable")
    return bool(set(name_words(name)) & _SPRINKLED_WORDS)


def is_dry(name: str, typed: str | None = None) -> bool:
    """A dry ingredient of baking: granular or powdered (flour, sugar, salt, baking soda)."""
    entry = entry_of(name, typed)
    if entry is not None:
        return entry.affords("granular") or entry.kind in ("baking", "spice")
    return bool(set(name_words(name)) & {"flour", "sugar", "salt", "powder", "soda", "cocoa",
                                          "cornstarch", "spice", "cinnamon", "oat", "oats"})
