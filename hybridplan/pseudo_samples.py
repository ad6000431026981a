"""Pseudo recipes as the proposer's training data: learned FOON files, with object replacement.

A folder that `python -m hybridplan.pseudo` (or `hybridplan learn`) wrote holds verified
recipes. Each becomes a training recipe, sampled as the project's own are: object
replacement (a random subset of its ingredient roles swapped for alternatives) and order
replacement (independent neighbours swapped).
The project's recipes have hand-written roles (`domains.cooking.substitutions.ROLES`); a
pseudo recipe's roles come from the catalogue: for each ingredient, the catalogue entries
of the same kind that afford everything the recipe's motions do to it
(`required_affordances`), never a held-out substitute (those stay for the test split) and
never a name already in the recipe. An ingredient that is itself held out is renamed to
its first alternative first (or the recipe is left out when it has none), so that no
training sample holds one.

Like a FOON recipe, a pseudo recipe names things of its own (its products: "chicken
filling"), so its samples carry the names its reading defines, which a request offers
beside the fixed candidates, and are drawn as FOON recipes are (`learned.dataset.foon_draws`).
Pseudo recipes are many (hundreds) and each is one converter's reading, so each gets
`SAMPLES_PER_RECIPE` draws, a tenth of a project recipe's. The training side's hook, once
the project's dataset is built and before the model is fitted:

    dataset = add_pseudo(dataset, folder)
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.pantry import catalogue_typing
from domains.cooking.substitutions import HELD_OUT, rename_ingredients, required_affordances
from domains.errors import HybridPlanError, InvalidInputError
from domains.foon.split import DEVELOP
from domains.recipe import TRAIN, Recipe
from hybridplan.learning import is_recipe_file, learned_typing, read_learned
from hybridplan.resolve import NameResolver
from learned.augment import ALTERNATIVES
from learned.dataset import Dataset, DatasetOptions, Sample, build_vocab, foon_draws
from learned.foon_data import FoonRecipe, defined_names, nearest_stand_ins

# A pseudo recipe is one of many: fewer draws each than a project recipe's 1,000.
SAMPLES_PER_RECIPE = 100


@dataclass(frozen=True)
class PseudoBudget:
    """How the shipped model was retrained on pseudo-data (and Table I's models are, for
    its Pseudo column): fine-tuned from the model before, `per_recipe` draws of each
    pseudo recipe beside `replay` of the project's own samples, for `epochs`."""

    per_recipe: int = 40
    replay: int = 10000
    epochs: int = 3


def read_pseudo(folder: Path, taken: Sequence[str] = ()) -> list[Recipe]:
    """The recipe files of `folder`, as training recipes, in file-name order; a name met
    before (or in `taken`, the project's recipes) is left out, and so is a file that does
    not read. InvalidInputError when `folder` is not a folder."""
    folder = Path(folder)
    if not folder.is_dir():
        raise InvalidInputError(f"{folder}: no such folder of learned recipes")
    seen = set(taken)
    recipes = []
    for path in sorted(folder.glob("*.txt")):
        if not is_recipe_file(path):
            continue
        try:
            recipe = read_learned(path)
            recipe.subgoals  # noqa: B018 - a recipe whose subgoals cannot be derived is no sample
        except HybridPlanError:
            continue
        if recipe.name not in seen and recipe.subgoals:
            seen.add(recipe.name)
            recipes.append(replace(recipe, split=TRAIN))
    return recipes


def catalogue_roles(recipe: Recipe, resolver: NameResolver | None = None,
                    limit: int = ALTERNATIVES) -> dict[str, tuple[str, ...]]:
    """Each ingredient of `recipe` -> the `limit` catalogue alternatives of its kind that
    afford what the recipe does to it (none held out, none already in the recipe) whose
    names are nearest its own in the text encoder (broth stands in for broth, not coffee)."""
    typed = learned_typing(recipe)
    excluded = set(recipe.ingredients) | HELD_OUT
    resolver = resolver or NameResolver()
    roles = {}
    for ingredient in recipe.ingredients:
        entry = CATALOGUE.get(typed.get(ingredient, ingredient)) or catalogue_typing(ingredient)
        needs = required_affordances(recipe, ingredient)
        alternatives = nearest_stand_ins(ingredient, entry.kind, needs, excluded, resolver.similarities,
                                         limit)
        if alternatives:
            roles[ingredient] = alternatives
    return roles


def without_held_out(recipe: Recipe, resolver: NameResolver | None = None) -> Recipe | None:
    """`recipe` with each held-out ingredient renamed to its nearest catalogue alternative;
    None when one has none."""
    held = [i for i in recipe.ingredients if i in HELD_OUT]
    if not held:
        return recipe
    roles = catalogue_roles(recipe, resolver)
    if any(i not in roles for i in held):
        return None
    return rename_ingredients(recipe, {i: roles[i][0] for i in held})


def pseudo_recipes(folder: Path, taken: Sequence[str] = ()) -> list[FoonRecipe]:
    """The folder's recipes, free of held-out ingredients, as training recipes that name
    things of their own: the names each reading defines (its products, vessels, places),
    which a request offers beside the fixed candidates, and its catalogue roles."""
    resolver = NameResolver()
    freed = (without_held_out(r, resolver) for r in read_pseudo(folder, taken))
    return [FoonRecipe(r.name, r.name, DEVELOP, r.ingredients, r.subgoals, defined_names(r, r.ingredients),
                       catalogue_roles(r, resolver))
            for r in freed if r is not None]


def pseudo_samples(folder: Path, per_recipe: int = SAMPLES_PER_RECIPE, seed: int = 0,
                   taken: Sequence[str] = ()) -> list[Sample]:
    """`per_recipe` draws of each of the folder's recipes (less those named in `taken`),
    with object and order replacement, drawn by `seed`; every sample's split is "train"."""
    recipes = pseudo_recipes(folder, taken)
    if not recipes:
        raise InvalidInputError(f"{folder}: no learned recipe file to sample")
    options = DatasetOptions(seed=seed, foon_per_recipe=per_recipe, test_fraction=0.0)
    samples = list(foon_draws(recipes, HELD_OUT, options, random.Random(seed)))
    assert all(s.split == TRAIN for s in samples), "a pseudo sample holds a held-out ingredient"
    return samples


def add_pseudo(dataset: Dataset, folder: Path | None, per_recipe: int = SAMPLES_PER_RECIPE) -> Dataset:
    """`dataset` with the folder's pseudo samples added to its train split (drawn with the
    dataset's seed) and its vocabulary rebuilt from that split (their products are their
    own, offered per request, not fixed candidates); unchanged when `folder` is None. The
    test and unseen splits stay the project's."""
    if folder is None:
        return dataset
    taken = sorted({s.recipe for samples in dataset.splits.values() for s in samples})
    train = [*dataset.splits["train"], *pseudo_samples(folder, per_recipe, dataset.options.seed, taken)]
    return Dataset(dataset.options, build_vocab(train), {**dataset.splits, "train": train})
