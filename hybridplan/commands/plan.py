"""`hybridplan plan RECIPE --ingredient NAME ...`: propose, validate, repair and report one plan.

`hybridplan plan --recipe-file FILE [-i NAME ...]` plans a recipe the knowledge base lacks:
a FOON file (one of FOON-111's, anyone's, or one `hybridplan learn` wrote), or a recipe as
text, learned first (see `learn`); without `-i`, with the recipe's own ingredients.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from domains.errors import InvalidInputError
from hybridplan.commands.common import add_request_options, checked_ingredients
from hybridplan.commands.learn import add_converter_options, check_converter_options


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan plan` to its parser."""
    p.description = __doc__
    add_request_options(p, recipe_optional=True)
    p.add_argument("--recipe-file", type=Path, metavar="FILE",
                   help="plan the recipe in FILE (a FOON file, or a recipe as text) "
                        "instead of a known one")
    add_converter_options(p)
    p.add_argument("--format", choices=("text", "md", "json"), default="text",
                   help="text for a terminal, md for Markdown, json for a PlanReport (default text)")
    p.add_argument("--motion", action=argparse.BooleanOptionalAction, default=False,
                   help="also check every step's motion on the simulated UR5e (slower)")
    p.add_argument("--model", type=Path, default=None, metavar="FILE",
                   help="the proposer's checkpoint (default: the shipped one; e.g. one that "
                        "'hybridplan learn --retrain' wrote)")
    p.add_argument("--no-repair", action="store_true", help="report the proposal's verdict without repairing")
    p.add_argument("--planner-seconds", type=float, default=0.0,
                   help="let repair call Fast Downward for up to this long (default 0: off; it takes 5-50 s)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if (args.recipe is None) == (args.recipe_file is None):
        raise InvalidInputError("give a recipe name or --recipe-file FILE (one of the two)")
    if args.recipe_file is not None:
        check_converter_options(args)
    ingredients = checked_ingredients(args, args.planner_seconds)
    import torch

    from hybridplan.pipeline import plan_and_verify, unlearned_report
    from learned.decode import load_proposer

    torch.set_num_threads(1)
    recipe = args.recipe if args.recipe_file is None else _recipe_from_file(args)
    if args.recipe_file is not None and _is_learned(recipe):  # a text the filter accepted no conversion of
        report = unlearned_report(recipe, ingredients)
    else:
        # one proposal: the eager fast path costs less than scripting the graph (same plans)
        report = plan_and_verify(recipe, ingredients, beams=args.beams, repair=not args.no_repair,
                                 motion=args.motion, time_limit=args.time_limit,
                                 planner_seconds=args.planner_seconds, verbose=args.verbose,
                                 proposer=load_proposer(args.model, compiled=False))
    if args.format == "json":
        print(report.to_json())
    elif args.format == "md":
        print(report.to_markdown())
    else:
        print(_text(report))
    return 0 if report.ok else 1


def _is_learned(recipe: object) -> bool:
    """Whether `recipe` is a Learned result; hybridplan.learning (and the lifter it loads) is
    imported only when a recipe file was read, which has imported it already."""
    from hybridplan.learning import Learned

    return isinstance(recipe, Learned)


def _recipe_from_file(args: argparse.Namespace):
    """The Recipe in `--recipe-file`: read when `learn` wrote it, else learned from its text
    now (the Learned result itself when the filter accepted no conversion)."""
    from hybridplan.foon_file import is_foon_file, read_foon_file
    from hybridplan.intake import read_recipe_texts
    from hybridplan.learning import LearnOptions, is_recipe_file, learn_recipe, read_learned, with_header

    path = args.recipe_file
    if is_recipe_file(path):
        return read_learned(path)
    if is_foon_file(path):
        recipe = read_foon_file(path)
        for warning in recipe.subgraph.warnings:  # what the reader repaired or skipped
            print(f"notice: {warning}", file=sys.stderr)
        return recipe
    texts = read_recipe_texts(path, url=args.url)
    if len(texts) != 1:
        raise InvalidInputError(f"--recipe-file {path}: holds {len(texts)} recipes; plan one at a "
                                "time, or learn them all with 'hybridplan learn'")
    from hybridplan.commands.learn import converter_from

    learned = learn_recipe(texts[0], converter_from(args), LearnOptions(attempts=args.attempts))
    return learned if learned.recipe is None else with_header(learned, str(path))


def _text(report) -> str:
    lines = [f"{report.recipe}: {report.status}" + (f" ({report.reason})" if report.reason else "")]
    for kind, match in report.resolved.items():
        lines.append(f"  {kind}: {match}")
    for index, step in enumerate(report.steps):
        s = step.subgoal
        mark = "ok " if step.valid else "BAD"
        motion = "" if step.motion is None else ("  motion ok" if step.motion["feasible"]
                                                 else f"  motion: {step.motion['reason']}")
        lines.append(f"  {index:2d} {mark} ({'+'.join(s['actions'])}, {s['object']}, {s['relation']}, "
                     f"{s['target']}){motion}")
    for edit in report.repairs:
        lines.append(f"  repair: {edit['kind']} at {edit['step']}: {edit['subgoal']} ({edit['reason']})")
    lines.append("  timings: " + ", ".join(f"{k} {v:.2f}s" for k, v in report.timings.items()))
    return "\n".join(lines)
