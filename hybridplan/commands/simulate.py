"""`hybridplan simulate RECIPE --ingredient ... --out DIR`: plan a recipe, run every step on
the simulated UR5e and save a PNG of the scene after each step, beside the report."""

from __future__ import annotations

import argparse
from pathlib import Path

from hybridplan.commands.common import add_request_options, checked_ingredients, writable_folder
from hybridplan.suite import write_atomic


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan simulate` to its parser."""
    p.description = __doc__
    add_request_options(p)
    p.add_argument("--out", type=Path, required=True,
                   help="folder for step_NN.png and report.md/json (made if need be)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    ingredients = checked_ingredients(args)
    writable_folder(args.out, "--out")  # before planning: a bad folder must not cost a run
    import torch

    from hybridplan.pipeline import plan_and_verify

    torch.set_num_threads(1)
    report = plan_and_verify(args.recipe, ingredients, beams=args.beams, time_limit=args.time_limit,
                             motion=True, snapshots=args.out, verbose=args.verbose)
    write_atomic(args.out / "report.md", report.to_markdown())
    write_atomic(args.out / "report.json", report.to_json())
    print(f"{report.recipe}: {report.status}" + (f" ({report.reason})" if report.reason else "")
          + f"; pictures and report in {args.out}")
    return 0 if report.ok else 1
