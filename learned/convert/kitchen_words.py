"""Kitchen words: what a cook calls the kitchen's objects.

`KITCHEN_SYNONYMS` maps a cook's word for a vessel or an appliance onto the kitchen objects
that serve for it, best first ("skillet" is the frying pan; "dutch oven" a pot, not the
oven); a converter takes the first one the task's kitchen has.
These are kitchen facts, not any one recipe's wording. (Equipment the kitchen lacks, a
grill or a stand mixer, is `domains.cooking.equipment`'s: the learning filter refuses such
a recipe before any converter runs.)
"""

from __future__ import annotations

from domains.cooking.kitchen import DEFAULT_KITCHEN

# word (singular, as `learned.convert.words.name_words` spells it) -> kitchen objects.
KITCHEN_SYNONYMS: dict[tuple[str, ...], tuple[str, ...]] = {
    # frying pans
    ("skillet",): ("frying pan",), ("frying", "pan"): ("frying pan",),
    ("frypan",): ("frying pan",), ("fry", "pan"): ("frying pan",), ("wok",): ("frying pan",),
    ("saute", "pan"): ("frying pan",), ("grill", "pan"): ("frying pan",),
    ("griddle", "pan"): ("frying pan",), ("nonstick", "pan"): ("frying pan",),
    ("pan",): ("frying pan", "saucepan"),
    # oven vessels
    ("sheet", "pan"): ("baking pan",), ("baking", "sheet"): ("baking pan",),
    ("cookie", "sheet"): ("baking pan",), ("baking", "tray"): ("baking pan",),
    ("baking", "pan"): ("baking pan",), ("roasting", "pan"): ("baking pan",),
    ("loaf", "pan"): ("baking pan",), ("cake", "pan"): ("baking pan",),
    ("square", "pan"): ("baking pan",), ("springform", "pan"): ("baking pan",),
    ("muffin", "tin"): ("baking pan",), ("muffin", "pan"): ("baking pan",),
    ("tray",): ("baking pan",), ("sheet",): ("baking pan",),
    ("casserole", "dish"): ("baking dish",), ("baking", "dish"): ("baking dish",),
    ("gratin", "dish"): ("baking dish",), ("pie", "dish"): ("baking dish",),
    ("pie", "plate"): ("baking dish",), ("casserole",): ("baking dish",),
    ("ramekin",): ("baking dish",),
    # pots
    ("saucepan",): ("saucepan",), ("sauce", "pan"): ("saucepan",),
    ("small", "pot"): ("saucepan",), ("pot",): ("pot",), ("dutch", "oven"): ("pot",),
    ("stockpot",): ("pot",), ("stock", "pot"): ("pot",), ("soup", "pot"): ("pot",),
    # bowls, cups, plates, boards
    ("bowl",): ("mixing bowl", "large bowl"), ("mixing", "bowl"): ("mixing bowl",),
    ("medium", "bowl"): ("large bowl", "mixing bowl"),
    ("large", "bowl"): ("large bowl", "mixing bowl"),
    ("big", "bowl"): ("large bowl", "mixing bowl"), ("small", "bowl"): ("small bowl",),
    ("salad", "bowl"): ("salad bowl",), ("serving", "bowl"): ("salad bowl", "small bowl"),
    ("soup", "bowl"): ("small bowl",), ("ramekin", "bowl"): ("small bowl",),
    ("measuring", "cup"): ("measuring cup",), ("jug",): ("measuring cup",),
    ("pitcher",): ("measuring cup",), ("glass",): ("glass",), ("mug",): ("mug",),
    ("plate",): ("plate",), ("platter",): ("serving plate",),
    ("serving", "plate"): ("serving plate",), ("serving", "platter"): ("serving plate",),
    ("serving", "dish"): ("serving plate",),
    ("cutting", "board"): ("cutting board",), ("chopping", "board"): ("cutting board",),
    ("board",): ("cutting board",), ("work", "surface"): ("cutting board",),
    ("surface",): ("cutting board",), ("counter",): ("cutting board",),
    # appliances
    ("oven",): ("oven",), ("stove",): ("stove",), ("stovetop",): ("stove",),
    ("burner",): ("stove",), ("hob",): ("stove",), ("microwave",): ("microwave",),
    ("toaster",): ("toaster",), ("blender",): ("blender",),
    ("food", "processor"): ("blender",), ("processor",): ("blender",),
    ("immersion", "blender"): ("blender",), ("stick", "blender"): ("blender",),
}
# The most words a kitchen phrase has (the matcher tries the longest first).
MAX_PHRASE = max(len(k) for k in KITCHEN_SYNONYMS)
# Plural vessels a dish is shared out into: one person's bowl is a small bowl.
SERVING_PLURALS = {"bowls": "small bowl", "plates": "plate", "glasses": "glass", "mugs": "mug"}

# The kind of vessel a kitchen object is, by the default kitchen, else by its words.
_CATEGORY_WORDS = (("board", "board"), ("plate", "plate"), ("platter", "plate"),
                   ("bowl", "bowl"), ("cup", "cup"), ("glass", "cup"), ("mug", "cup"),
                   ("saucepan", "pot"), ("pot", "pot"), ("skillet", "pan"), ("pan", "pan"),
                   ("tray", "tray"), ("dish", "tray"), ("oven", "oven"), ("stove", "stove"),
                   ("microwave", "microwave"), ("toaster", "toaster"), ("blender", "blender"))
HEATED_ON_STOVE = frozenset({"pan", "pot"})
HEATED_IN_OVEN = frozenset({"tray"})
# Appliances that heat what lies in them, with no vessel of their own: a toaster.
HEATED_INSIDE = frozenset({"toaster"})
APPLIANCES = frozenset({"oven", "stove", "microwave", "toaster", "blender"})
# Appliances food is put into and worked in as in a bowl: what is added next goes in too.
WORKED_IN = frozenset({"blender"})
# Things lie on these; everything else holds them in.
ON_CATEGORIES = frozenset({"board", "plate", "stove"})


def category(name: str) -> str:
    """The vessel or appliance category of a kitchen object ("baking pan" -> "tray")."""
    if name in DEFAULT_KITCHEN:
        return DEFAULT_KITCHEN.get(name).category
    words = name.split()
    for word, found in _CATEGORY_WORDS:
        if word in words:
            return found
    return "container"


def relation_to(name: str) -> str:
    """"on" a board, a plate or the stove; "in" anything else."""
    return "on" if category(name) in ON_CATEGORIES else "in"
