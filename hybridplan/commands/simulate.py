"""`hybridplan simulate RECIPE --ingredient ... --out DIR`: plan a recipe, run every step on
the simulated UR5e and save a PNG of the scene after each step, beside the report."""

from __future__ import annotations

import argparse
from pathlib import Path

from hybridplan.suite import write_atomic


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan simulate` to its parser."""
    p.description = __doc__
    p.add_argument("recipe", help='a recipe name, e.g. "chocolate brownie"; unknown names use '
                                  'the nearest known recipe')
    p.add_argument("--ingredient", "-i", action="append", default=[], metavar="NAME",
                   help="an ingredient at hand (repeat)")
    p.add_argument("--out", type=Path, required=True, help="folder for step_NN.png and report.md/json")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import torch

    from hybridplan.pipeline import plan_and_verify

    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    report = plan_and_verify(args.recipe, args.ingredient, motion=True, snapshots=args.out)
    write_atomic(args.out / "report.md", report.to_markdown())
    write_atomic(args.out / "report.json", report.to_json())
    print(f"{report.recipe}: {report.status}" + (f" ({report.reason})" if report.reason else "")
          + f"; pictures and report in {args.out}")
    return 0 if report.ok else 1
