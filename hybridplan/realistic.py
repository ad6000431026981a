"""The realistic suite: requests as people make them, generated from the knowledge base.

The default suite swaps one catalogue substitute at a time; people shop otherwise. Each
case here is drawn with `random.Random(seed)` from the recipes, the substitution table and
the catalogue, and its expected outcome (makeable or not, and why) is written down from
the knowledge base before anything is planned. The families:

- missing: one to three ingredients that are not a main one left out -> makeable;
- main missing: one main ingredient left out -> not makeable (the dish is not that dish);
- extras: the recipe as written plus one or two catalogue ingredients it has no role for
  -> makeable (they go into the dish or are reported left out);
- loose names: the recipe's ingredients in mixed case, with stray spaces, plurals and
  brand-style names ("hellmann's mayonnaise") -> makeable;
- near title: a title that is no recipe's but near one ("turkey sandwich") -> makeable,
  resolved to that recipe;
- kitchen without: the recipe as written in a kitchen without one object it uses -> not
  makeable;
- cannot be made: only ingredients of kinds the recipe has none of -> not makeable (a
  stand-in must be of the same kind, and nothing of the recipe's is left).

The main ingredients of a dish (`domains.cooking.mains`): those its title names (a word of the
ingredient, singular or plural, is a word of the title: "banana" in "banana bread",
"cheddar cheese" in "grilled cheese sandwich"); for a title that names none, the ones a
cook would name (`MAINS_UNNAMED`); and a sandwich's bread.
"""

from __future__ import annotations

import random

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.mains import main_ingredients
from domains.cooking.recipes import load_recipes
from domains.cooking.substitutions import ROLES
from domains.recipe import Recipe
from hybridplan.request import normal_name
from hybridplan.suite import Case

REALISTIC_SUITE = "realistic"
DEFAULT_SEED = 15

MISSING, MAIN_MISSING, EXTRAS, LOOSE, NEAR_TITLE, KITCHEN, CANNOT = (
    "missing", "main missing", "extras", "loose names", "near title", "kitchen without",
    "cannot be made")
FAMILIES = (MISSING, MAIN_MISSING, EXTRAS, LOOSE, NEAR_TITLE, KITCHEN, CANNOT)

# Brand-style names as a shopping list spells them, for catalogue ingredients.
BRANDED: dict[str, str] = {
    "mayonnaise": "hellmann's mayonnaise", "peanut butter": "jif peanut butter",
    "soy sauce": "kikkoman soy sauce", "cheddar cheese": "tillamook cheddar cheese",
    "parmesan cheese": "kraft parmesan cheese", "vanilla wafers": "nilla vanilla wafers",
    "condensed milk": "eagle brand condensed milk", "brownie mix": "betty crocker brownie mix",
    "chocolate chips": "nestle chocolate chips", "tomato sauce": "hunt's tomato sauce",
    "spaghetti": "barilla spaghetti", "chicken broth": "swanson chicken broth",
    "vegetable broth": "swanson vegetable broth", "mustard": "french's mustard",
    "jelly": "smucker's jelly", "yogurt": "chobani yogurt", "maple syrup": "log cabin maple syrup",
    "macaroni": "barilla macaroni", "cocoa powder": "hershey's cocoa powder",
}

# Kinds one buys by the piece, so that a shopping list names them in the plural ("eggs").
COUNTABLE = frozenset({"vegetable", "fruit", "egg", "nut"})

# Titles that are no recipe's, each with the recipe a cook would take it for.
NEAR_TITLES: tuple[tuple[str, str], ...] = (
    ("turkey sandwich", "club sandwich"), ("cheese omelette", "omelette"),
    ("ham and cheese omelette", "omelette"), ("chocolate brownies", "chocolate brownie"),
    ("cream of tomato soup", "tomato soup"), ("chicken soup", "chicken noodle soup"),
    ("mac and cheese", "macaroni and cheese"), ("strawberry banana smoothie", "strawberry smoothie"),
    ("blueberry pancakes", "pancakes"), ("egg fried rice", "fried rice"),
    ("scrambled egg on toast", "scrambled eggs"), ("pb and j sandwich", "peanut butter and jelly sandwich"),
    ("spaghetti marinara", "spaghetti with tomato sauce"), ("banana cream pudding", "banana pudding"),
)


def realistic_suite(seed: int = DEFAULT_SEED) -> list[Case]:
    """Every family's cases for every recipe, then the near titles; the same for a seed."""
    rng = random.Random(seed)
    cases: list[Case] = []
    for recipe in load_recipes():
        cases += _missing(recipe, rng)
        for make in (_main_missing, _extras, _loose, _kitchen_without, _cannot):
            case = make(recipe, rng)
            if case is not None:
                cases.append(case)
    recipes = {r.name: r for r in load_recipes()}
    cases += [_near_title(title, recipes[name], rng) for title, name in NEAR_TITLES]
    return cases


def _minor(recipe: Recipe) -> list[str]:
    mains = set(main_ingredients(recipe))
    return [i for i in recipe.ingredients if i not in mains]


# Cases per recipe that leave out minor ingredients, each leaving out others.
MISSING_PER_RECIPE = 2


def _missing(recipe: Recipe, rng: random.Random) -> list[Case]:
    minor = _minor(recipe)
    drawn: list[list[str]] = []
    while len(drawn) < MISSING_PER_RECIPE:
        # At least one of the minor ones stays: the dish keeps more than its main ingredient.
        gone = rng.sample(minor, rng.randint(1, min(3, len(minor) - 1)))
        if sorted(gone) not in [sorted(d) for d in drawn]:
            drawn.append(gone)
    return [Case(f"{recipe.name}: without {', '.join(gone)}", recipe.name,
                 tuple(i for i in recipe.ingredients if i not in gone), family=MISSING,
                 why=f"left out {', '.join(gone)}, none of them a main ingredient") for gone in drawn]


def _main_missing(recipe: Recipe, rng: random.Random) -> Case | None:
    mains = main_ingredients(recipe)
    if not mains:
        return None
    gone = rng.choice(mains)
    kept = tuple(i for i in recipe.ingredients if i != gone)
    return Case(f"{recipe.name}: without its {gone}", recipe.name, kept, makeable=False,
                family=MAIN_MISSING, why=f"{gone} is a main ingredient of {recipe.name}")


def _no_role(recipe: Recipe) -> list[str]:
    """Catalogue ingredients that are not the recipe's and that no role of it takes."""
    taken = set(recipe.ingredients) | {a for alts in ROLES.get(recipe.name, {}).values() for a in alts}
    return sorted(set(CATALOGUE) - taken)


def _extras(recipe: Recipe, rng: random.Random) -> Case:
    added = rng.sample(_no_role(recipe), rng.randint(1, 2))
    return Case(f"{recipe.name}: plus {', '.join(added)}", recipe.name,
                (*recipe.ingredients, *added), family=EXTRAS,
                why=f"every ingredient at hand, and {', '.join(added)} that no role takes")


def _loose(recipe: Recipe, rng: random.Random) -> Case:
    names = tuple(_loosely(i, rng) for i in recipe.ingredients)
    return Case(f"{recipe.name}: as typed", recipe.name, names, family=LOOSE,
                why="every ingredient at hand, spelt as people type: case, spaces, plural, brand")


def _loosely(name: str, rng: random.Random) -> str:
    """`name` as someone might type it: its brand-style name, or (for what is bought by
    the piece) its plural where the normaliser reads it back, in some case and with stray spaces."""
    if name in BRANDED and rng.random() < 0.7:
        name = BRANDED[name]
    elif CATALOGUE[name].kind in COUNTABLE and normal_name(name + "s") == name and rng.random() < 0.5:
        name = name + "s"
    name = rng.choice((str.lower, str.upper, str.title, str.capitalize))(name)
    return rng.choice(("{}", " {}", "{}  ", "  {} ")).format(name.replace(" ", rng.choice((" ", "  "))))


def _kitchen_without(recipe: Recipe, rng: random.Random) -> Case:
    used = sorted({n.label for unit in recipe.subgraph.units for n in (*unit.inputs, *unit.outputs)}
                  & set(DEFAULT_KITCHEN.names()))
    gone = rng.choice(used)
    return Case(f"{recipe.name} without a {gone}", recipe.name, recipe.ingredients, makeable=False,
                kitchen_without=(gone,), family=KITCHEN, why=f"the recipe uses the {gone}")


def _cannot(recipe: Recipe, rng: random.Random) -> Case:
    kinds = {CATALOGUE[i].kind for i in recipe.ingredients}
    unlike = [i for i in _no_role(recipe) if CATALOGUE[i].kind not in kinds]
    given = tuple(rng.sample(unlike, rng.randint(2, 3)))
    return Case(f"{recipe.name} from {', '.join(given)}", recipe.name, given, makeable=False,
                family=CANNOT, why="none of these is of a kind the recipe has, nor in its roles")


def _near_title(title: str, recipe: Recipe, rng: random.Random) -> Case:
    minor = _minor(recipe)
    kept = set(main_ingredients(recipe)) | set(rng.sample(minor, (len(minor) + 1) // 2))
    given = tuple(i for i in recipe.ingredients if i in kept)
    return Case(f"{title!r} with {len(given)} of {recipe.name}'s ingredients", title, given,
                family=NEAR_TITLE, resolves_to=recipe.name,
                why=f"the nearest recipe is {recipe.name}, its main ingredients at hand")
