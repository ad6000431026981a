"""A study's workloads, each a list of cases (`CaseSpec`) in waves.

- `recipes`: the knowledge base's recipes as written, with their own ingredients;
- `variants`: each recipe with one ingredient swapped for a held-out substitute (one the
  proposer never saw in training), a case per seed: the proposer's strength, as it needs
  only names where a symbolic planner needs the typed domain the resolver fits;
- `foon`: the FOON-111 subgraphs (`../shared/foon`) that compile;
- `horizon`: multi-dish meals (`hybridplan.meals`) of about 20 to 320 steps, a meal per
  size and seed.

A wave is run to its end before the next starts: the horizon's sizes are waves, smallest
first, so that an approach that ran out of time on every meal of a size is not run on
larger ones (`hybridplan.study.runner`).
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from domains.cooking.recipes import get_recipe, load_recipes
from domains.cooking.substitutions import HELD_OUT, ROLES
from domains.errors import HybridPlanError, InvalidInputError
from domains.recipe import Recipe
from hybridplan.meals import draw_meal
from hybridplan.study.cases import CaseSpec

RECIPES, VARIANTS, FOON, HORIZON = "recipes", "variants", "foon", "horizon"
WORKLOADS = (RECIPES, VARIANTS, FOON, HORIZON)
SIZES = (20, 40, 80, 160, 320)
FOON_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "foon"


def check_workloads(names: Sequence[str]) -> None:
    unknown = [n for n in names if n not in WORKLOADS]
    if unknown:
        raise InvalidInputError(f"unknown workload {unknown[0]!r}: one of {', '.join(WORKLOADS)}")


def waves(workload: str, seeds: int, recipes: Sequence[str] | None = None,
          sizes: Sequence[int] = SIZES, foon_dir: Path = FOON_DIR) -> list[list[CaseSpec]]:
    """The cases of `workload`, in waves. `recipes` limits the recipes and variants
    workloads to those recipes (UnknownNameError for a name that is none)."""
    check_workloads([workload])
    if workload == RECIPES:
        return [[CaseSpec(RECIPES, r.name, 0, r.name, r.ingredients) for r in _recipes(recipes)]]
    if workload == VARIANTS:
        return [[spec for r in _recipes(recipes) for spec in variant_cases(r, seeds)]]
    if workload == FOON:
        return [foon_cases(foon_dir)]
    if any(size < 1 for size in sizes):
        raise InvalidInputError(f"meal sizes must be positive, not {list(sizes)}")
    return [[CaseSpec(HORIZON, f"meal of {size}", seed, dishes=draw_meal(size, seed).dishes, size=size)
             for seed in range(seeds)] for size in sorted(sizes)]


def _recipes(names: Sequence[str] | None) -> list[Recipe]:
    if not names:
        return load_recipes()
    return [get_recipe(name) for name in dict.fromkeys(names)]


def variant_cases(recipe: Recipe, seeds: int) -> list[CaseSpec]:
    """Up to `seeds` variants of `recipe`, each with one ingredient swapped for a held-out
    substitute of its role (seed k: the k-th such swap)."""
    swaps = [(own, alternative) for own in recipe.ingredients
             for alternative in ROLES.get(recipe.name, {}).get(own, ()) if alternative in HELD_OUT]
    return [CaseSpec(VARIANTS, f"{recipe.name}: {own} -> {alternative}", seed, recipe.name,
                     tuple(alternative if i == own else i for i in recipe.ingredients))
            for seed, (own, alternative) in enumerate(swaps[:seeds])]


def foon_cases(folder: Path) -> list[CaseSpec]:
    """One case per subgraph in `folder`/subgraphs that compiles; none, with a message on
    stderr, when the folder is absent."""
    from hybridplan.foon_file import read_foon_file

    paths = sorted((folder / "subgraphs").glob("*.txt"))
    if not paths:
        print(f"study: no FOON-111 subgraphs in {folder}/subgraphs: the foon workload is skipped",
              file=sys.stderr)
        return []
    cases = []
    for path in paths:
        try:
            read_foon_file(path)
        except HybridPlanError:
            continue  # the foon check reports why; a study compares planners on what compiles
        cases.append(CaseSpec(FOON, path.stem, 0, str(path)))
    return cases
