"""`hybridplan recipes`: the cooking knowledge base, and whether each recipe plans.

`hybridplan recipes` lists every recipe with its size, split, whether its gold subgoal
sequence validates and whether Fast Downward finds a plan the validator accepts;
`hybridplan recipes show NAME` prints one recipe's subgoals, numbered.
"""

from __future__ import annotations

import argparse
import json
import sys

from tqdm import tqdm

from domains.cooking.catalogue import ingredient_names
from domains.cooking.kitchen import DEFAULT_KITCHEN
from domains.cooking.recipes import get_recipe, load_recipes
from domains.errors import InvalidInputError
from domains.pddl.compile import compile_recipe
from domains.recipe import Recipe
from domains.skills import SKILLS
from hybridplan.commands.foon import mark, plan_check
from verify.symbolic import validate

DEFAULT_TIME_LIMIT = 5.0


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan recipes` to its parser."""
    p.description = __doc__
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--no-plan", action="store_true", help="skip planning (planned is null)")
    p.add_argument("--no-check", action="store_true",
                   help="skip validation and planning (gold_valid and planned are null)")
    p.add_argument("--time-limit", type=float, default=DEFAULT_TIME_LIMIT, metavar="S",
                   help=f"Fast Downward seconds per recipe (default {DEFAULT_TIME_LIMIT:g})")
    p.set_defaults(run=run_list)
    actions = p.add_subparsers(dest="recipes_command", metavar="ACTION", title="actions",
                              description="without an action: list every recipe")
    show = actions.add_parser("show", help="print one recipe's subgoals, numbered")
    show.add_argument("name", metavar="NAME", help='a known recipe\'s name, e.g. "chocolate brownie"')
    show.set_defaults(run=run_show)


def run_show(args: argparse.Namespace) -> int:
    recipe = get_recipe(args.name)
    print(f"{recipe.name} ({recipe.split}, {recipe.category}): {len(recipe.subgoals)} subgoals")
    for index, subgoal in enumerate(recipe.subgoals, start=1):
        print(f"{index:3d}. {subgoal}")
    return 0


def run_list(args: argparse.Namespace) -> int:
    if args.time_limit <= 0:
        raise InvalidInputError(f"--time-limit must be positive, not {args.time_limit}")
    recipes = load_recipes()
    time_limit = None if args.no_plan or args.no_check else args.time_limit
    entries = [entry(recipe, check=not args.no_check, time_limit=time_limit)
               for recipe in tqdm(recipes, desc="recipes", unit="recipe", file=sys.stderr)]
    listing = {"recipes": entries, "ingredients": len(ingredient_names()), "skills": len(SKILLS)}
    print(json.dumps(listing, indent=2) if args.json else render(listing))
    return 0


def entry(recipe: Recipe, check: bool, time_limit: float | None) -> dict:
    """One recipe's row; gold_valid is None unless checked, planned None unless planned."""
    row = {"name": recipe.name, "units": len(recipe.subgraph.units),
           "ingredients": list(recipe.ingredients), "split": recipe.split,
           "gold_valid": None, "planned": None}
    if check:
        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        row["gold_valid"] = validate(compiled, recipe.subgoals).valid
        if time_limit is not None:
            row["planned"] = plan_check(compiled, time_limit)[0]
    return row


def render(listing: dict) -> str:
    rows = listing["recipes"]
    width = max(len(r["name"]) for r in rows)
    lines = [f"{'recipe':{width}s}  split   units ingredients gold  planned"]
    for r in rows:
        lines.append(f"{r['name']:{width}s}  {r['split']:7s} {r['units']:5d} {len(r['ingredients']):11d} "
                     f"{mark(r['gold_valid']):5s} {mark(r['planned'])}")
    lines.append(f"{len(rows)} recipes, {listing['ingredients']} catalogue ingredients, "
                 f"{listing['skills']} skills")
    return "\n".join(lines)

