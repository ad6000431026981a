"""FOON-111 recipes as proposer data: the paper's FOON column.

Every subgraph of a FOON folder that compiles to a planning problem becomes a `FoonRecipe`:
its raw ingredients, its gold subgoals (derived from its reading, as `hybridplan foon
check` derives them), the names its reading defines (products, vessels, tools, places:
every label that is no ingredient, and the table where FOON places nothing), which the
proposer may choose beside the fixed candidates, and its roles for object replacement,
drawn from the catalogue since FOON names no substitutes. The FOON split
(`domains.foon.split`) decides which recipes may be trained on: DEVELOP ones give training
samples and unseen-ingredient test samples, HELD_OUT ones are never trained on.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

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
from learned.dataset import Sample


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


def read_foon(foon_dir: Path) -> tuple[list[FoonRecipe], list[Skipped]]:
    """Every recipe of the folder that compiles, and why each other one was skipped."""
    paths = subgraph_files(foon_dir)
    parts = split_names(path.name for path in paths)
    recipes, skipped = [], []
    for path in paths:
        try:
            recipes.append(foon_recipe(read_subgraph(path), path.name, parts[path.name]))
        except HybridPlanError as error:
            skipped.append(Skipped(path.stem, str(error).splitlines()[0]))
    return recipes, skipped


def foon_recipe(subgraph: Subgraph, file: str, part: str) -> FoonRecipe:
    """One subgraph as proposer data; HybridPlanError where it does not compile or leaves no
    subgoal or ingredient."""
    recipe = Recipe(foon_recipe_name(subgraph.name), subgraph, split=UNSEEN)
    compile_recipe(recipe, DEFAULT_KITCHEN)
    subgoals = recipe.subgoals
    ingredients = tuple(dict.fromkeys(i for i in recipe.ingredients if i.strip()))
    if not subgoals or not ingredients:
        raise InvalidInputError(f"recipe {recipe.name!r} gives no subgoal or no ingredient")
    labels = recipe.reading.subgraph.labels() | {TABLE}
    return FoonRecipe(recipe.name, file, part, ingredients, subgoals, defined_names(recipe, ingredients),
                      catalogue_roles(recipe, ingredients, labels))


def defined_names(recipe: Recipe, ingredients: Sequence[str]) -> tuple[str, ...]:
    """The names `recipe`'s reading defines beyond `ingredients` (its products, vessels,
    tools and places, and the table): a request's candidates after its ingredients."""
    labels = recipe.reading.subgraph.labels() | {TABLE}
    return tuple(sorted(labels - set(ingredients)))


def catalogue_roles(recipe: Recipe, ingredients: Iterable[str],
                    labels: set[str]) -> dict[str, tuple[str, ...]]:
    """Each catalogue ingredient of the recipe -> the catalogue ingredients of its kind that
    afford what the recipe does to it, as far as the ingredient itself does (`stand_in_needs`),
    none already in the recipe: the same rule the project's own roles follow, with the kind
    standing in for an author."""
    roles: dict[str, tuple[str, ...]] = {}
    for name in ingredients:
        entry = CATALOGUE.get(name)
        if entry is None:
            continue
        needs = stand_in_needs(recipe, name, entry.affordances)
        alternatives = tuple(sorted(other.name for other in CATALOGUE.values()
                                    if other.kind == entry.kind and other.name not in labels
                                    and needs <= other.affordances))
        if alternatives:
            roles[name] = alternatives
    return roles
