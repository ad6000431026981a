"""`hybridplan recipes`: the cooking knowledge base, and whether each recipe plans.

`hybridplan recipes` lists every recipe with its size, split and ingredients, at once;
`--check` also validates each gold subgoal sequence, and `--plan` also asks Fast Downward
for a plan the validator accepts (minutes: a time limit per recipe);
`hybridplan recipes show NAME` prints one recipe's subgoals, numbered.
"""

from __future__ import annotations

import argparse
import json
import sys

from domains.cooking.catalogue import ingredient_names
from domains.cooking.recipes import get_recipe, load_recipes
from domains.errors import InvalidInputError
from domains.recipe import Recipe
from domains.skills import SKILLS

# The figure in the README was planned with 60 s a recipe; 5 s found no plan for any.
DEFAULT_TIME_LIMIT = 60.0


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan recipes` to its parser."""
    p.description = __doc__
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--check", action="store_true",
                   help="also validate each recipe's gold subgoals (gold_valid; loads the validator)")
    p.add_argument("--plan", action="store_true",
                   help="also validate, and plan each recipe with Fast Downward (planned; minutes)")
    p.add_argument("--time-limit", type=float, default=None, metavar="S",
                   help=f"with --plan: Fast Downward seconds per recipe (default {DEFAULT_TIME_LIMIT:g})")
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
    time_limit = _time_limit(args)
    found = listing(check=args.check or args.plan, time_limit=time_limit)
    print(json.dumps(found, indent=2) if args.json else render(found))
    return 0


def listing(check: bool, time_limit: float | None) -> dict:
    """Every recipe's entry, and the knowledge base's sizes (`hybridplan recipes --json`,
    and the service's GET /recipes)."""
    recipes = load_recipes()
    if check:
        from tqdm import tqdm  # a progress bar only where there is something to wait for

        recipes = tqdm(recipes, desc="recipes", unit="recipe", file=sys.stderr)
    entries = [entry(recipe, check=check, time_limit=time_limit) for recipe in recipes]
    return {"recipes": entries, "ingredients": len(ingredient_names()), "skills": len(SKILLS)}


def _time_limit(args: argparse.Namespace) -> float | None:
    """Fast Downward's seconds per recipe with --plan, None without; InvalidInputError
    for a limit that is not positive or given without --plan."""
    if args.time_limit is None:
        return DEFAULT_TIME_LIMIT if args.plan else None
    if not 0 < args.time_limit < float("inf"):
        raise InvalidInputError(f"--time-limit {args.time_limit:g}: give a positive number of seconds")
    if not args.plan:
        raise InvalidInputError(f"--time-limit {args.time_limit:g}: give it with --plan")
    return args.time_limit


def entry(recipe: Recipe, check: bool, time_limit: float | None) -> dict:
    """One recipe's row; gold_valid is None unless checked, planned None unless planned."""
    row = {"name": recipe.name, "units": len(recipe.subgraph.units),
           "ingredients": list(recipe.ingredients), "split": recipe.split,
           "gold_valid": None, "planned": None}
    if check:
        # Imported here: unified-planning alone takes seconds to load.
        from domains.cooking.kitchen import DEFAULT_KITCHEN
        from domains.pddl.compile import compile_recipe
        from hybridplan.commands.foon import plan_check
        from verify.symbolic import validate

        compiled = compile_recipe(recipe, DEFAULT_KITCHEN)
        row["gold_valid"] = validate(compiled, recipe.subgoals).valid
        if time_limit is not None:
            row["planned"] = plan_check(compiled, time_limit)[0]
    return row


def mark(value: bool | None) -> str:
    """A yes/no/- cell for the text table."""
    return "-" if value is None else ("yes" if value else "no")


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

