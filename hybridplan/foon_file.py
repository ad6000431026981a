"""A FOON file from elsewhere (one of FOON-111's, or anyone's) as a recipe to plan.

`hybridplan plan --recipe-file FILE` and `plan_and_verify(read_foon_file(FILE))` plan it
as written: named after its dish ("0001-whipped_cream.txt" is "whipped cream"), planned
with its own ingredients unless told otherwise, and judged in its own terms where it asks
more of an ingredient than the catalogue grants (`hybridplan.pipeline.affordance_lookup`).
"""

from __future__ import annotations

from pathlib import Path

from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.foon.format import read_subgraph
from domains.pddl.compile import compile_recipe
from domains.recipe import UNSEEN, Recipe
from learned.foon_data import foon_recipe_name

FOON_TAGS = ("O", "S", "M")


def is_foon_file(path: Path) -> bool:
    """Whether `path` reads as FOON: its first line that is no comment or blank is an
    object, state or motion line, or a unit's end."""
    try:
        with path.open(encoding="utf-8-sig", errors="replace") as handle:
            first = next((line.strip() for line in handle if line.strip() and not line.startswith("#")), "")
    except OSError:
        return False
    tag = first.split(maxsplit=1)[0] if first else ""
    return first.startswith("//") or (tag in FOON_TAGS and first[len(tag):len(tag) + 1] in ("\t", " "))


def foon_file_recipe(path: Path) -> Recipe:
    """The recipe in the FOON file at `path`, named after its dish; FoonFormatError naming
    the file where it does not read."""
    subgraph = read_subgraph(path)
    return Recipe(foon_recipe_name(subgraph.name), subgraph, UNSEEN)


def read_foon_file(path: Path) -> Recipe:
    """`foon_file_recipe`, compiled once so that a file that cannot be planned is refused
    here with its reason (FoonFormatError, CompileError, UnsupportedMotionError, each
    naming it)."""
    recipe = foon_file_recipe(path)
    compile_recipe(recipe, DEFAULT_KITCHEN)
    return recipe
