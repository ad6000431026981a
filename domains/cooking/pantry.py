"""Where, and in which state, an ingredient waits before a recipe starts.

A recipe written as step lines (`domains.steps`) names its ingredients, not their
packages: the lifter (`domains.cooking.lift`) takes both from here. An ingredient comes in
its catalogue package (the project's recipes all follow it: sugar in a bag, salt in a
shaker, an egg in a carton), and in the form its kind and affordances give it (milk is
liquid, flour a powder, butter a stick, a tomato whole).

An ingredient the catalogue lacks is typed by its name: the catalogue entry whose name
ends like it ("smoked paprika" is a paprika, "goat milk" a milk), else the entry of its
last word that the catalogue has anywhere ("chili sauce" is typed by "soy sauce"), else a
whole vegetable in a basket. A caller with a better typing (the text encoder's nearest
catalogue name) passes its own `Typing`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from domains.cooking.catalogue import CATALOGUE, Ingredient

# A name -> the catalogue entry that says what it is (under the name asked for).
Typing = Callable[[str], Ingredient]

# An ingredient nothing types: produce, loose in a basket, that the robot may do anything to.
UNTYPED = Ingredient("", "vegetable", frozenset({"cuttable", "heatable", "mixable", "stackable"}),
                     "basket")


def catalogue_typing(name: str) -> Ingredient:
    """The catalogue's entry for `name`, else one typed by its name's words (see the
    module's docstring), renamed to `name`."""
    found = CATALOGUE.get(name)
    if found is not None:
        return found
    words = name.split()
    for start in range(1, len(words)):
        tail = " ".join(words[start:])
        if tail in CATALOGUE:
            return replace(CATALOGUE[tail], name=name)
    last = words[-1] if words else ""
    alike = sorted(entry for entry in CATALOGUE if entry.split()[-1] == last)
    return replace(CATALOGUE[alike[0]] if alike else UNTYPED, name=name)


def start_state(ingredient: Ingredient) -> str:
    """The form an ingredient is in when it comes out of its package, by its kind and
    affordances: what pours as liquid is liquid, a granular baking good a powder, a
    granular sweet or salt granulated, a spice ground, a cheese a block, butter a stick, what
    spreads and is not cut creamy; herbs are leaves, grain and pasta uncooked, meat raw,
    bread sliced; anything else whole."""
    kind, affords = ingredient.kind, ingredient.affordances
    if "liquid" in affords:
        return "liquid"
    if kind == "liquid":
        return "frozen"  # a liquid that does not pour is ice
    if "granular" in affords and ingredient.name.split()[-1:] == ["salt"]:
        return "granulated"  # salt is a mineral's crystals, not a ground seed or bark
    if "granular" in affords and kind in _GRANULAR_FORMS:
        return _GRANULAR_FORMS[kind]
    if kind == "dairy" and "sprinklable" in affords:
        return "block"
    if "spreadable" in affords:
        return "stick" if "cuttable" in affords else "creamy"
    return _KIND_FORMS.get(kind, "whole")


_GRANULAR_FORMS = {"baking": "powder", "sweet": "granulated", "spice": "ground"}
_KIND_FORMS = {"herb": "leaf", "grain": "uncooked", "pasta": "uncooked", "meat": "raw",
               "fish": "raw", "bread": "sliced"}
