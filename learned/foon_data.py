"""FOON-111 recipes as proposer data: the paper's FOON column.

Every subgraph of a FOON folder that compiles to a planning problem becomes a `FoonRecipe`:
its raw ingredients, its gold subgoals (derived from its reading, as `hybridplan foon
check` derives them), the names its reading defines (products, vessels, tools, places:
every label that is no ingredient, and the table where FOON places nothing), which the
proposer may choose beside the fixed candidates, and its roles for object replacement,
drawn from the catalogue since FOON names no substitutes: the few alternatives of each
ingredient's kind nearest its name, as an author would name them (a bean for a bean). A
role open to its whole kind would let the same names stand in for every vegetable of a
recipe, and nothing would tell the model which one a stand-in replaced. The FOON split
(`domains.foon.split`) decides which recipes may be trained on: DEVELOP ones give training
samples and unseen-ingredient test samples, HELD_OUT ones are never trained on.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Container, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import torch

from domains.cooking.catalogue import CATALOGUE
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.substitutions import stand_in_needs
from domains.core import Subgoal
from domains.errors import HybridPlanError, InvalidInputError
from domains.foon.format import read_subgraph
from domains.foon.model import Subgraph
from domains.foon.split import split_names
from domains.kinds import TABLE
from domains.pddl.compile import compile_recipe
from domains.recipe import UNSEEN, Recipe
from learned.augment import ALTERNATIVES
from learned.dataset import Sample

# (names, choices) -> a (len(names), len(choices)) tensor of similarities, higher nearer:
# `hybridplan.resolve.NameResolver.similarities`, the name resolver's text encoder
Similarities = Callable[[Sequence[str], Sequence[str]], torch.Tensor]


@dataclass(frozen=True)
class FoonRecipe:
    name: str                                  # "whipped cream"
    file: str                                  # "0001-whipped_cream.txt"
    part: str                                  # DEVELOP or HELD_OUT
    ingredients: tuple[str, ...]
    subgoals: tuple[Subgoal, ...]
    defined: tuple[str, ...]                   # the names the reading defines, no ingredient among them
    roles: Mapping[str, tuple[str, ...]]       # ingredient -> catalogue alternatives

    def sample(self, split: str = "foon") -> Sample:
        """The recipe as it is written, for evaluation."""
        return Sample(self.name, self.ingredients, self.subgoals, split, (), self.defined)


@dataclass(frozen=True)
class Skipped:
    recipe: str
    reason: str


def foon_recipe_name(subgraph_name: str) -> str:
    """A FOON-111 subgraph's dish, as a request names it: "0001-whipped_cream" and
    "ACT-0024-tuna_sandwich-1" are "whipped cream" and "tuna sandwich" (the catalogue code
    and the variant's number are no part of the dish's name)."""
    name = re.sub(r"^(?:[A-Za-z]+-)?\d+[-_ ]*", "", subgraph_name)
    name = re.sub(r"-\d+$", "", name)
    return " ".join(name.replace("_", " ").split())


def subgraph_files(foon_dir: Path) -> list[Path]:
    """DIR/subgraphs/*.txt (or DIR/*.txt), sorted; InvalidInputError naming DIR when none."""
    folder = Path(foon_dir)
    if not folder.is_dir():
        raise InvalidInputError(f"FOON folder not found: {str(folder)!r}")
    folder = folder / "subgraphs" if (folder / "subgraphs").is_dir() else folder
    paths = sorted(folder.glob("*.txt"))
    if not paths:
        raise InvalidInputError(f"FOON folder {str(foon_dir)!r} has no subgraphs/*.txt")
    return paths


def read_foon(foon_dir: Path, similarities: Similarities) -> tuple[list[FoonRecipe], list[Skipped]]:
    """Every recipe of the folder that compiles, and why each other one was skipped; roles
    drawn by `similarities` (`catalogue_roles`)."""
    paths = subgraph_files(foon_dir)
    parts = split_names(path.name for path in paths)
    recipes, skipped = [], []
    for path in paths:
        try:
            recipes.append(foon_recipe(read_subgraph(path), path.name, parts[path.name], similarities))
        except HybridPlanError as error:
            skipped.append(Skipped(path.stem, str(error).splitlines()[0]))
    return recipes, skipped


def foon_recipe(subgraph: Subgraph, file: str, part: str, similarities: Similarities) -> FoonRecipe:
    """One subgraph as proposer data; HybridPlanError where it does not compile or leaves no
    subgoal or ingredient."""
    recipe = Recipe(foon_recipe_name(subgraph.name), subgraph, split=UNSEEN)
    compile_recipe(recipe, DEFAULT_KITCHEN)
    subgoals = recipe.subgoals
    ingredients = tuple(dict.fromkeys(i for i in recipe.ingredients if i.strip()))
    if not subgoals or not ingredients:
        raise InvalidInputError(f"recipe {recipe.name!r} gives no subgoal or no ingredient")
    return FoonRecipe(recipe.name, file, part, ingredients, subgoals, defined_names(recipe, ingredients),
                      catalogue_roles(recipe, ingredients, reading_labels(recipe), similarities))


def reading_labels(recipe: Recipe) -> set[str]:
    """Every name `recipe`'s reading gives (its ingredients, products, vessels, tools and
    places), and the table."""
    return recipe.reading.subgraph.labels() | {TABLE}


def defined_names(recipe: Recipe, ingredients: Sequence[str]) -> tuple[str, ...]:
    """The names `recipe`'s reading defines beyond `ingredients`: a request's candidates
    after its ingredients."""
    return tuple(sorted(reading_labels(recipe) - set(ingredients)))


def catalogue_roles(recipe: Recipe, ingredients: Iterable[str], labels: set[str],
                    similarities: Similarities) -> dict[str, tuple[str, ...]]:
    """Each catalogue ingredient of the recipe -> its `nearest_stand_ins`: what the recipe
    does to it asked of them as far as the ingredient itself affords it (`stand_in_needs`),
    none already named in the recipe (`labels`). Held-out names may be among them: those
    draws are FOON's unseen-ingredient tests."""
    roles: dict[str, tuple[str, ...]] = {}
    for name in ingredients:
        entry = CATALOGUE.get(name)
        if entry is None:
            continue
        needs = stand_in_needs(recipe, name, entry.affordances)
        alternatives = nearest_stand_ins(name, entry.kind, needs, labels, similarities)
        if alternatives:
            roles[name] = tuple(sorted(alternatives))
    return roles


def nearest_stand_ins(name: str, kind: str, needs: frozenset[str], excluded: Container[str],
                      similarities: Similarities, limit: int = ALTERNATIVES) -> tuple[str, ...]:
    """The `limit` catalogue ingredients of `kind` that afford `needs`, none in `excluded`,
    whose names are nearest `name`, nearest first (broth stands in for broth, not coffee)."""
    fits = sorted(other for other, entry in CATALOGUE.items()
                  if entry.kind == kind and needs <= entry.affordances and other not in excluded)
    if not fits:
        return ()
    nearest = similarities([name], fits)[0].argsort(descending=True)[:limit]
    return tuple(fits[int(k)] for k in nearest)
