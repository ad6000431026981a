"""Which ingredients of each recipe can be replaced, by what, and the rename that does it.

A role is an ingredient of one recipe; its alternatives are catalogue ingredients that
afford everything the recipe's motions do to it (a cut role needs something cuttable, a
sprinkled role something sprinklable; see `required_affordances`). The proposer's data
augmentation swaps roles for alternatives ("object replacement"); `HELD_OUT` names the
alternatives kept out of training entirely, so that the test split holds ingredients the
model never saw. Because packages have generic names (R1), a swap is a pure rename.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from types import MappingProxyType

from domains.cooking.catalogue import get_ingredient
from domains.errors import InvalidInputError
from domains.foon.model import FunctionalUnit, ObjectNode, State
from domains.motions import unit_skills
from domains.recipe import Recipe

_ROLES: dict[str, dict[str, tuple[str, ...]]] = {
    "banana bread": {
        "banana": ("zucchini", "pumpkin", "pear", "sweet potato"),
        "butter": ("margarine", "almond butter", "peanut butter"),
        "sugar": ("brown sugar", "coconut sugar", "maple syrup", "honey"),
        "egg": ("duck egg", "quail egg"),
        "vanilla extract": ("almond extract", "peppermint extract", "maple syrup"),
        "flour": ("whole wheat flour", "almond flour", "oat flour"),
        "cinnamon": ("nutmeg", "ginger powder", "cocoa powder"),
    },
    "banana pudding": {
        "banana": ("peach", "mango", "kiwi", "pear"),
        "vanilla wafers": ("graham crackers", "ladyfingers", "shortbread cookies"),
        "vanilla pudding mix": ("chocolate pudding mix", "cake mix", "cornstarch"),
        "milk": ("almond milk", "oat milk", "soy milk", "half and half"),
        "whipped cream": ("greek yogurt", "cream cheese", "ricotta"),
        "condensed milk": ("heavy cream", "coconut milk", "cream"),
        "vanilla extract": ("almond extract", "maple syrup", "peppermint extract"),
    },
    "blt sandwich": {
        "bacon": ("ham", "turkey", "chorizo", "salami"),
        "bread": ("sourdough bread", "whole wheat bread", "brioche", "english muffin"),
        "tomato": ("avocado", "cucumber", "pickles"),
        "mayonnaise": ("aioli", "mustard", "hummus", "guacamole"),
        "lettuce": ("romaine lettuce", "spinach", "arugula", "iceberg lettuce"),
        "pepper": ("paprika", "chili flakes", "sea salt"),
    },
    "caesar salad": {
        "chicken": ("shrimp", "salmon", "pork", "cod"),
        "romaine lettuce": ("lettuce", "kale", "iceberg lettuce", "spinach"),
        "garlic": ("shallot", "onion", "ginger"),
        "mayonnaise": ("greek yogurt", "sour cream", "aioli"),
        "lemon juice": ("lime juice", "vinegar", "apple cider vinegar"),
        "croutons": ("pine nut", "sunflower seeds", "chia seeds"),
        "parmesan cheese": ("pecorino", "gouda", "swiss cheese"),
        "olive oil": ("avocado oil", "canola oil", "sunflower oil"),
    },
    "caprese salad": {
        "tomato": ("cucumber", "peach", "beet", "avocado"),
        "mozzarella": ("provolone", "goat cheese", "feta cheese", "gouda"),
        "basil": ("mint", "arugula", "parsley", "spinach"),
        "olive oil": ("avocado oil", "sunflower oil", "honey"),
        "balsamic vinegar": ("red wine vinegar", "lemon juice", "honey"),
        "pepper": ("chili flakes", "oregano", "sea salt"),
    },
    "chicken noodle soup": {
        "chicken": ("turkey", "beef", "pork"),
        "egg noodles": ("rice noodles", "macaroni", "farfalle", "barley"),
        "carrot": ("sweet potato", "butternut squash", "zucchini"),
        "onion": ("shallot", "red onion", "garlic"),
        "chicken broth": ("vegetable broth", "beef broth", "water"),
        "parsley": ("dill", "thyme", "cilantro", "chives"),
        "butter": ("margarine", "cream cheese", "ricotta"),
    },
    "chocolate brownie": {
        "butter": ("margarine", "almond butter", "peanut butter"),
        "water": ("milk", "coffee", "almond milk"),
        "brownie mix": ("cake mix", "cocoa powder", "chocolate pudding mix"),
        "egg yolk": ("egg white", "yogurt", "sour cream"),
        "sugar": ("brown sugar", "coconut sugar", "powdered sugar"),
        "vanilla extract": ("lemon", "orange", "almond extract", "peppermint extract"),
        "walnut": ("pecan", "hazelnut", "almond", "pistachio"),
    },
    "chocolate chip cookies": {
        "butter": ("margarine", "cream cheese", "almond butter"),
        "brown sugar": ("coconut sugar", "powdered sugar", "maple syrup"),
        "egg": ("duck egg", "quail egg"),
        "flour": ("whole wheat flour", "almond flour", "oat flour"),
        "chocolate chips": ("white chocolate chips", "raisins", "dried cranberries",
                            "hazelnut"),
        "vanilla extract": ("almond extract", "peppermint extract", "lemon juice"),
        "baking soda": ("baking powder", "cornstarch", "yeast"),
    },
    "club sandwich": {
        "ham": ("chicken", "salami", "roast beef", "pastrami"),
        "turkey": ("chicken", "roast beef", "prosciutto", "smoked salmon"),
        "mayonnaise": ("mustard", "aioli", "hummus", "guacamole"),
        "cheddar cheese": ("swiss cheese", "provolone", "american cheese", "gouda"),
        "tomato": ("cucumber", "avocado", "pickles", "radish"),
        "lettuce": ("romaine lettuce", "spinach", "arugula", "kale"),
        "bread": ("whole wheat bread", "sourdough bread", "brioche", "rye bread"),
    },
    "fried rice": {
        "rice": ("brown rice", "jasmine rice", "basmati rice", "quinoa"),
        "carrot": ("zucchini", "sweet potato", "beet", "potato"),
        "peas": ("corn", "green beans", "bean sprouts"),
        "egg": ("duck egg", "quail egg"),
        "soy sauce": ("teriyaki sauce", "oyster sauce", "fish sauce"),
        "vegetable oil": ("sesame oil", "canola oil", "sunflower oil"),
        "green onion": ("chives", "cilantro", "shallot"),
        "garlic": ("ginger", "shallot", "onion"),
    },
    "fruit salad": {
        "strawberry": ("raspberry", "blackberry", "cherry", "grape"),
        "banana": ("pear", "peach", "pineapple", "mango"),
        "apple": ("pear", "watermelon", "melon", "peach"),
        "kiwi": ("mango", "melon", "pineapple"),
        "blueberry": ("raspberry", "grape", "blackberry"),
        "honey": ("maple syrup", "agave syrup", "caramel sauce"),
        "orange juice": ("apple juice", "pineapple juice", "lime juice"),
        "mint": ("basil", "thyme", "chives"),
    },
    "greek salad": {
        "cucumber": ("zucchini", "celery", "radish"),
        "tomato": ("cherry tomato", "avocado", "beet"),
        "red onion": ("onion", "shallot", "garlic"),
        "bell pepper": ("jalapeno", "radish", "carrot"),
        "olives": ("cherry tomato", "corn", "grape"),
        "feta cheese": ("goat cheese", "mozzarella", "ricotta"),
        "red wine vinegar": ("balsamic vinegar", "lemon juice", "apple cider vinegar"),
        "oregano": ("italian seasoning", "paprika", "pepper"),
    },
    "grilled cheese sandwich": {
        "bread": ("sourdough bread", "rye bread", "whole wheat bread", "brioche"),
        "butter": ("margarine", "mayonnaise", "pesto"),
        "cheddar cheese": ("gouda", "swiss cheese", "mozzarella", "american cheese"),
        "tomato": ("ham", "pickles", "apple", "turkey"),
        "pepper": ("paprika", "smoked paprika", "oregano", "garlic powder"),
    },
    "hot chocolate": {
        "milk": ("oat milk", "almond milk", "soy milk", "coconut milk"),
        "cocoa powder": ("instant coffee", "matcha powder", "chocolate pudding mix"),
        "sugar": ("brown sugar", "coconut sugar", "maple syrup", "honey"),
        "vanilla extract": ("peppermint extract", "almond extract", "caramel sauce"),
        "cream": ("half and half", "heavy cream", "coconut milk"),
        "marshmallows": ("graham crackers", "shortbread cookies", "vanilla wafers"),
        "cinnamon": ("nutmeg", "sprinkles", "ginger powder"),
    },
    "macaroni and cheese": {
        "macaroni": ("penne", "fusilli", "farfalle", "rigatoni"),
        "cheddar cheese": ("gouda", "monterey jack", "swiss cheese", "parmesan cheese"),
        "milk": ("cream", "oat milk", "half and half", "soy milk"),
        "butter": ("margarine", "olive oil", "vegetable oil"),
        "flour": ("cornstarch", "whole wheat flour", "oat flour"),
        "salt": ("garlic powder", "smoked paprika", "pepper"),
    },
    "mango lassi": {
        "mango": ("peach", "banana", "pineapple", "kiwi"),
        "yogurt": ("greek yogurt", "sour cream", "ricotta"),
        "milk": ("almond milk", "coconut milk", "oat milk"),
        "sugar": ("honey", "maple syrup", "agave syrup"),
        "cinnamon": ("nutmeg", "ginger powder", "turmeric"),
        "ice": ("water", "coconut water", "sparkling water"),
    },
    "mushroom risotto": {
        "mushroom": ("asparagus", "zucchini", "butternut squash", "broccoli"),
        "arborio rice": ("rice", "barley", "quinoa", "brown rice"),
        "white wine": ("chicken broth", "apple juice", "water"),
        "vegetable broth": ("chicken broth", "beef broth", "water"),
        "onion": ("shallot", "red onion", "garlic"),
        "parmesan cheese": ("pecorino", "gouda", "cheddar cheese"),
        "butter": ("cream cheese", "margarine", "ricotta"),
    },
    "omelette": {
        "egg": ("duck egg", "quail egg"),
        "ham": ("bacon", "chorizo", "smoked salmon", "mushroom"),
        "bell pepper": ("onion", "zucchini", "spinach", "tomato"),
        "cheddar cheese": ("swiss cheese", "gouda", "monterey jack", "parmesan cheese"),
        "vegetable oil": ("olive oil", "canola oil", "avocado oil"),
        "pepper": ("chili flakes", "paprika", "chives"),
    },
    "pancakes": {
        "flour": ("whole wheat flour", "oat flour", "almond flour", "pancake mix"),
        "milk": ("almond milk", "oat milk", "soy milk"),
        "egg": ("duck egg", "quail egg"),
        "butter": ("margarine", "vegetable oil", "cream cheese"),
        "blueberry": ("raspberry", "strawberry", "blackberry", "chocolate chips"),
        "maple syrup": ("honey", "agave syrup", "chocolate syrup", "caramel sauce"),
        "sugar": ("brown sugar", "coconut sugar", "powdered sugar"),
    },
    "peanut butter and jelly sandwich": {
        "peanut butter": ("almond butter", "nutella", "cream cheese", "hummus"),
        "jelly": ("strawberry jam", "apricot jam", "nutella", "cream cheese"),
        "bread": ("whole wheat bread", "brioche", "rye bread", "bagel"),
        "banana": ("apple", "pear", "peach", "kiwi"),
        "honey": ("maple syrup", "agave syrup", "chocolate syrup"),
    },
    "pesto pasta": {
        "penne": ("spaghetti", "fusilli", "farfalle", "linguine"),
        "pesto": ("tomato sauce", "alfredo sauce", "marinara sauce"),
        "cherry tomato": ("olives", "grape", "cherry"),
        "pine nut": ("walnut", "almond", "cashew"),
        "parmesan cheese": ("pecorino", "gouda", "mozzarella"),
    },
    "potato leek soup": {
        "leek": ("shallot", "celery", "green onion"),
        "potato": ("sweet potato", "butternut squash", "pumpkin"),
        "cream": ("heavy cream", "milk", "coconut milk", "half and half"),
        "vegetable broth": ("chicken broth", "beef broth", "water"),
        "chives": ("parsley", "dill", "green onion"),
        "butter": ("margarine", "cream cheese", "ricotta"),
    },
    "potato salad": {
        "potato": ("sweet potato", "beet", "butternut squash", "carrot"),
        "celery": ("cucumber", "radish", "red onion", "bell pepper"),
        "mayonnaise": ("greek yogurt", "sour cream", "aioli"),
        "mustard": ("dijon mustard", "relish", "tahini"),
        "paprika": ("smoked paprika", "cayenne pepper", "curry powder"),
        "green onion": ("chives", "dill", "parsley"),
    },
    "scrambled eggs": {
        "egg": ("duck egg", "quail egg"),
        "milk": ("cream", "half and half", "oat milk"),
        "butter": ("margarine", "cream cheese", "ricotta"),
        "bread": ("sourdough bread", "english muffin", "bagel", "rye bread"),
        "chives": ("green onion", "parsley", "dill"),
        "pepper": ("paprika", "chili flakes", "white pepper"),
    },
    "spaghetti with tomato sauce": {
        "spaghetti": ("linguine", "fettuccine", "penne", "farfalle"),
        "tomato sauce": ("marinara sauce", "crushed tomatoes", "alfredo sauce"),
        "garlic": ("shallot", "onion", "red onion"),
        "olive oil": ("vegetable oil", "canola oil", "sunflower oil"),
        "parmesan cheese": ("pecorino", "mozzarella", "gouda"),
        "salt": ("sea salt", "italian seasoning", "oregano"),
    },
    "strawberry smoothie": {
        "strawberry": ("raspberry", "blueberry", "mango", "peach"),
        "banana": ("mango", "pear", "pineapple", "kiwi"),
        "yogurt": ("greek yogurt", "ricotta", "peanut butter"),
        "milk": ("almond milk", "oat milk", "orange juice", "coconut water"),
        "honey": ("maple syrup", "agave syrup", "chocolate syrup"),
        "ice": ("water", "apple juice", "coconut water"),
    },
    "tomato soup": {
        "crushed tomatoes": ("tomato sauce", "marinara sauce", "coconut milk"),
        "onion": ("shallot", "red onion", "carrot"),
        "vegetable broth": ("chicken broth", "beef broth", "water"),
        "cream": ("coconut milk", "milk", "heavy cream", "half and half"),
        "basil": ("parsley", "thyme", "dill", "cilantro"),
        "olive oil": ("vegetable oil", "avocado oil", "sunflower oil"),
        "garlic": ("shallot", "ginger", "red onion"),
    },
    "vegetable frittata": {
        "egg": ("duck egg", "quail egg"),
        "spinach": ("kale", "arugula", "asparagus", "broccoli"),
        "onion": ("shallot", "red onion", "garlic", "zucchini"),
        "feta cheese": ("goat cheese", "cheddar cheese", "mozzarella", "gouda"),
        "milk": ("cream", "half and half", "oat milk"),
        "olive oil": ("vegetable oil", "avocado oil", "canola oil"),
    },
}

ROLES: Mapping[str, Mapping[str, tuple[str, ...]]] = MappingProxyType(
    {recipe: MappingProxyType(roles) for recipe, roles in _ROLES.items()})

# Alternatives no training sample may contain: the unseen-ingredient test split draws on them.
HELD_OUT: frozenset[str] = frozenset({
    "lemon", "duck egg", "quail egg", "sourdough bread", "rye bread", "salami", "pastrami",
    "prosciutto", "chorizo", "smoked salmon", "gouda", "pecorino", "goat cheese", "kale",
    "arugula", "radish", "asparagus", "shallot", "zucchini", "butternut squash", "pear",
    "peach", "pineapple", "raspberry", "cashew", "almond butter", "agave syrup", "oat milk",
    "quinoa", "farfalle", "sunflower oil", "smoked paprika", "coconut sugar", "dill",
    "pumpkin", "peppermint extract", "brioche", "almond flour", "linguine", "pistachio",
    "apricot jam", "matcha powder", "beet", "cod", "ladyfingers", "monterey jack",
})

# What each skill needs of the ingredient it acts on; crack and peel are narrower.
_SKILL_NEEDS = {"pour": "pourable", "scoop": "scoopable", "sprinkle": "sprinklable",
                "spread": "spreadable", "cut": "cuttable", "heat": "heatable"}
_MOTION_NEEDS = {"crack": "crackable", "peel": "peelable"}
_MIX_SKILL = "mix"


def required_affordances(recipe: Recipe, ingredient: str) -> frozenset[str]:
    """What the recipe's motions ask of `ingredient`: the affordance of every skill applied
    to it as the moving object, `mixable` when it is mixed into something, `stackable`
    when something else is placed on it. Pouring a melted ingredient needs nothing more."""
    needs: set[str] = set()
    for unit in recipe.subgraph.units:
        needs |= _unit_needs(unit, ingredient)
    return frozenset(needs)


def stand_in_needs(recipe: Recipe, ingredient: str, affords: frozenset[str]) -> frozenset[str]:
    """What a stand-in for `ingredient` must afford: what the recipe's motions ask of it
    (`required_affordances`), as far as `ingredient` itself affords it (`affords`, its
    catalogue record). A reading may ask more of an ingredient than the catalogue grants
    it (FOON pours the lemon it squeezed, heats the lemon it dressed the broccoli with);
    the original is the bar a stand-in is held to, never more, or such a role has none."""
    return required_affordances(recipe, ingredient) & affords


def _unit_needs(unit: FunctionalUnit, ingredient: str) -> set[str]:
    skills = unit_skills(unit)
    mover = next((n for n in unit.inputs if n.moves), None)
    needs: set[str] = set()
    if _MIX_SKILL in skills and any(n.label == ingredient for n in unit.inputs):
        needs.add("mixable")
    if mover is not None and mover.label == ingredient:
        motion = unit.motion_name.lower()
        melted = "melted" in mover.state_names()
        for skill in skills:
            need = _MOTION_NEEDS.get(motion, _SKILL_NEEDS.get(skill))
            if need and not (melted and skill in ("pour", "scoop")):
                needs.add(need)
    out = next((n for n in unit.outputs if n.moves), None)
    placed_on = out is not None and out.location == ("on", ingredient)
    if placed_on and "pick-and-place" in skills:
        needs.add("stackable")
    return needs


def substitute(recipe: Recipe, mapping: Mapping[str, str]) -> Recipe:
    """The recipe with each role ingredient renamed to its stand-in, everywhere it occurs:
    object labels, `[x]` places and `{...}` contents. Keys must be roles of the recipe;
    values any catalogue ingredient not already in it (a clash would merge two objects)."""
    roles = ROLES.get(recipe.name, {})
    labels = recipe.subgraph.labels()
    for old, new in mapping.items():
        if old not in roles:
            raise InvalidInputError(f"{old!r} is not a replaceable ingredient of "
                                    f"{recipe.name!r} (roles: {', '.join(sorted(roles))})")
        get_ingredient(new)
        if new in labels and new != old:
            raise InvalidInputError(f"cannot replace {old!r} by {new!r}: {new!r} is already "
                                    f"in {recipe.name!r}")
    targets = [mapping[k] for k in mapping]
    if len(set(targets)) != len(targets):
        raise InvalidInputError(f"two ingredients replaced by the same one: {dict(mapping)}")
    rename = dict(mapping)
    return rename_ingredients(recipe, rename)


def rename_ingredients(recipe: Recipe, rename: Mapping[str, str]) -> Recipe:
    """The recipe with labels renamed everywhere, unchecked: `substitute` checks."""
    units = tuple(_rename_unit(unit, dict(rename)) for unit in recipe.subgraph.units)
    return replace(recipe, subgraph=replace(recipe.subgraph, units=units))


def _rename_unit(unit: FunctionalUnit, rename: dict[str, str]) -> FunctionalUnit:
    return replace(unit, inputs=tuple(_rename_node(n, rename) for n in unit.inputs),
                   outputs=tuple(_rename_node(n, rename) for n in unit.outputs))


def _rename_node(node: ObjectNode, rename: dict[str, str]) -> ObjectNode:
    states = tuple(_rename_state(s, rename) for s in node.states)
    return replace(node, label=rename.get(node.label, node.label), states=states)


def _rename_state(state: State, rename: dict[str, str]) -> State:
    relative = rename.get(state.relative, state.relative) if state.relative else None
    contents = tuple(rename.get(c, c) for c in state.contents)
    return replace(state, relative=relative, contents=contents)


def alternatives(recipe_name: str) -> frozenset[str]:
    """Every alternative of one recipe's roles."""
    return frozenset(a for alts in ROLES.get(recipe_name, {}).values() for a in alts)


def all_alternatives() -> frozenset[str]:
    return frozenset(a for name in ROLES for a in alternatives(name))


def training_alternatives(recipe_name: str) -> dict[str, tuple[str, ...]]:
    """A recipe's roles with the held-out alternatives removed: what training may use."""
    return {role: tuple(a for a in alts if a not in HELD_OUT)
            for role, alts in ROLES.get(recipe_name, {}).items()}

