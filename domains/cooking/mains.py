"""A dish's main ingredients: the ones without which it is not that dish.

The rule: the ingredients its title names (a word of the ingredient, singular or plural, is
a word of the title: "banana" in "banana bread", "cheddar cheese" in "grilled cheese
sandwich"); for a title that names none, the ones a cook would name (`MAINS_UNNAMED`, the
project's own recipes; a recipe from elsewhere whose title names none has none); and a
sandwich's bread. A request that lacks one is refused: a brownie without its brownie mix is
no brownie, whatever else is at hand.
"""

from __future__ import annotations

from domains.recipe import Recipe

# Dishes whose title names none of their ingredients: what a cook would say the dish is
# made of. A fruit salad is any fruits: no one of them is main.
MAINS_UNNAMED: dict[str, tuple[str, ...]] = {
    "blt sandwich": ("bacon", "lettuce", "tomato"),
    "caesar salad": ("romaine lettuce",),
    "caprese salad": ("tomato", "mozzarella"),
    "club sandwich": (),
    "fruit salad": (),
    "greek salad": ("cucumber", "tomato", "feta cheese"),
    "hot chocolate": ("cocoa powder", "milk"),
    "omelette": ("egg",),
    "pancakes": ("flour",),
    "vegetable frittata": ("egg",),
}


def main_ingredients(recipe: Recipe) -> tuple[str, ...]:
    """The ingredients without which the dish is not itself (see the module's rule)."""
    words = set(recipe.name.split())
    named = [i for i in recipe.ingredients if any(_forms(w) & words for w in i.split())]
    mains = named or list(MAINS_UNNAMED.get(recipe.name, ()))
    if recipe.category == "sandwich" and "bread" in recipe.ingredients:
        mains.append("bread")
    return tuple(dict.fromkeys(mains))


def _forms(word: str) -> set[str]:
    """`word`, its simple plurals and its simple singulars ("tomatoes" -> "tomato")."""
    forms = {word, word + "s", word + "es"}
    if word.endswith("s"):
        forms.add(word[:-1])
    if word.endswith("es"):
        forms.add(word[:-2])
    return forms
