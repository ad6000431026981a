"""The project's own recipes: FOON text files in `recipes/`, one per dish, read into Recipes.

Each file starts with header comments that say what FOON's format has no field for:

    # recipe: club sandwich
    # split: train            (or unseen: reserved for evaluation, never trained on)
    # category: sandwich

The files ship inside the package so that planning, training and the tests work on a
fresh machine without the public FOON data beside the checkout.
"""

from __future__ import annotations

import difflib
import re
from collections import Counter
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

from domains.errors import FoonFormatError, UnknownNameError
from domains.foon.format import read_subgraph
from domains.motions import normalise_motion
from domains.recipe import TRAIN, UNSEEN, Recipe

RECIPE_DIR = Path(__file__).resolve().parent / "recipes"
HEADER_FIELDS = ("recipe", "split", "category")
_HEADER = re.compile(r"#\s*(\w+)\s*:\s*(.*\S)\s*$")


def read_recipe(path: Path | str) -> Recipe:
    """One recipe file; FoonFormatError (naming the file) if its header is incomplete."""
    path = Path(path)
    subgraph = read_subgraph(path, strict=True)
    header = _header(subgraph.comments)
    missing = [key for key in HEADER_FIELDS if key not in header]
    if missing:
        raise FoonFormatError(str(path), 1, f"recipe header lacks {', '.join(missing)}")
    if header["split"] not in (TRAIN, UNSEEN):
        raise FoonFormatError(str(path), 1, f"split must be {TRAIN} or {UNSEEN}, "
                                            f"not {header['split']!r}")
    named = replace(subgraph, name=header["recipe"])
    return Recipe(header["recipe"], named, header["split"], header["category"])


def _header(comments: tuple[str, ...]) -> dict[str, str]:
    fields: dict[str, str] = {}
    for comment in comments:
        match = _HEADER.match(comment)
        if match and match.group(1) in HEADER_FIELDS:
            fields.setdefault(match.group(1), match.group(2))
    return fields


@lru_cache(maxsize=1)
def _load() -> tuple[Recipe, ...]:
    recipes = sorted((read_recipe(p) for p in RECIPE_DIR.glob("*.txt")), key=lambda r: r.name)
    names = [r.name for r in recipes]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise FoonFormatError(str(RECIPE_DIR), 1, f"recipes named twice: {twice}")
    return tuple(recipes)


def load_recipes() -> list[Recipe]:
    """Every shipped recipe, sorted by name (a fresh list; the Recipes are immutable)."""
    return list(_load())


@lru_cache(maxsize=1)
def motion_vocabulary() -> frozenset[str]:
    """Every motion name the shipped recipes' units use ("pick-and-place", "pour", "halve",
    "turn on"): the knowledge base's own words for what the robot does."""
    return frozenset(normalise_motion(unit.motion_name) for recipe in _load()
                     for unit in recipe.subgraph.units)


@lru_cache(maxsize=1)
def starting_forms() -> dict[str, tuple[str, ...]]:
    """Each ingredient's form as the shipped recipes take it out of its package (bacon
    sliced and raw, garlic in cloves, lettuce in leaves, feta crumbled): the physical
    states of its first node in a recipe, the form most recipes give it (the first
    recipe by name on a tie)."""
    seen: dict[str, Counter[tuple[str, ...]]] = {}
    for recipe in _load():
        first: dict[str, tuple[str, ...]] = {}
        for unit in recipe.subgraph.units:
            for node in unit.inputs:
                if node.label in recipe.ingredients and node.label not in first:
                    first[node.label] = tuple(s.name for s in node.states
                                              if s.relative is None and not s.contents)
        for label, form in first.items():
            if form:
                seen.setdefault(label, Counter())[form] += 1
    return {label: forms.most_common(1)[0][0] for label, forms in seen.items()}


def recipe_names() -> tuple[str, ...]:
    return tuple(r.name for r in _load())


def get_recipe(name: str) -> Recipe:
    """The shipped recipe called `name`; UnknownNameError naming it and the closest names."""
    for recipe in _load():
        if recipe.name == name:
            return recipe
    close = difflib.get_close_matches(str(name), recipe_names(), n=3, cutoff=0.4)
    hint = f"; closest: {', '.join(map(repr, close))}" if close else ""
    raise UnknownNameError(f"unknown recipe {name!r}{hint}")
