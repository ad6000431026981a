"""`hybridplan simulate RECIPE --ingredient ... --out DIR`: plan a recipe, run every step on
the simulated UR5e and save a PNG of the scene after each step, beside the report."""

from __future__ import annotations

import argparse
from pathlib import Path

import torch

from hybridplan.pipeline import plan_and_verify
from hybridplan.suite import write_atomic


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("simulate", help="run a recipe's plan on the simulated arm and save pictures",
                              description=__doc__)
    p.add_argument("recipe")
    p.add_argument("--ingredient", "-i", action="append", default=[], metavar="NAME")
    p.add_argument("--out", type=Path, required=True, help="folder for step_NN.png and report.md/json")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    torch.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    report = plan_and_verify(args.recipe, args.ingredient, motion=True, snapshots=args.out)
    write_atomic(args.out / "report.md", report.to_markdown())
    write_atomic(args.out / "report.json", report.to_json())
    print(f"{report.recipe}: {report.status}" + (f" ({report.reason})" if report.reason else "")
          + f"; pictures and report in {args.out}")
    return 0 if report.ok else 1
