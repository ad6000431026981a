"""`hybridplan study`: the hybrid against pure symbolic planning on the knowledge base."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tqdm import tqdm

from hybridplan.suite import write_atomic


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan study` to its parser."""
    p.description = __doc__
    p.add_argument("--recipe", action="append", help="only these recipes (repeat); default all")
    p.add_argument("--time-limit", type=float, default=60.0,
                   help="seconds per recipe and planner (default 60)")
    p.add_argument("--md", type=Path, help="write the Markdown table here")
    p.add_argument("--json", type=Path, help="write the JSON results here")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import torch

    from hybridplan.study import run_study, summary, to_markdown

    torch.set_num_threads(1)
    rows = run_study(args.time_limit, args.recipe, progress=lambda items: tqdm(items, desc="recipes"))
    text = to_markdown(rows)
    if args.md:
        write_atomic(args.md, text)
    if args.json:
        write_atomic(args.json, json.dumps(summary(rows), indent=2))
    print(text)
    return 0
