"""`hybridplan study`: the hybrid against pure symbolic planning, on the same compiled
problems, workload by workload; rows in DIR/study.json (resumed when it exists), tables
in DIR/study.md, figures as PNG and SVG."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

from hybridplan.commands.common import add_worker_options

WORKLOAD_NAMES = ("recipes", "variants", "foon", "horizon")
APPROACH_NAMES = "hybrid, proposer, fd-lama, fd-ff, pyperplan, lpg"


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan study` to its parser."""
    p.description = __doc__
    p.add_argument("--workload", action="append", metavar="NAME",
                   help=f"a workload (repeat): {', '.join(WORKLOAD_NAMES)}; default recipes and horizon")
    p.add_argument("--approaches", metavar="LIST",
                   help=f"comma-separated, of {APPROACH_NAMES}; default every one available")
    p.add_argument("--recipe", action="append", metavar="NAME",
                   help="only these recipes in the recipes and variants workloads (repeat)")
    p.add_argument("--seeds", type=int, default=3, metavar="N",
                   help="meals per horizon size, variants per recipe (default 3)")
    p.add_argument("--sizes", metavar="LIST", help="horizon meal sizes in steps (default 20,40,80,160,320)")
    p.add_argument("--time-limit", type=float, default=60.0, metavar="S",
                   help="seconds per approach and case (default 60)")
    add_worker_options(p, workers=2)
    p.add_argument("--foon-dir", type=Path, help="the FOON-111 folder (default ../shared/foon)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="where the study is written")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from domains.errors import InvalidInputError
    from hybridplan.study import DEFAULT_WORKLOADS, StudyPlan, run_study
    from hybridplan.study.runner import StudyOptions
    from hybridplan.study.workloads import FOON_DIR, SIZES

    try:
        sizes = tuple(int(s) for s in args.sizes.split(",")) if args.sizes else SIZES
    except ValueError:
        raise InvalidInputError(f"--sizes must be numbers separated by commas, not {args.sizes!r}") from None
    approaches = tuple(a.strip() for a in args.approaches.split(",") if a.strip()) if args.approaches else ()
    plan = StudyPlan(tuple(args.workload or DEFAULT_WORKLOADS), approaches, args.seeds,
                     tuple(args.recipe or ()), sizes, args.foon_dir or FOON_DIR)
    options = StudyOptions(args.time_limit, args.workers, args.backend, args.address)
    bar: list[tqdm] = []

    def progress(total: int, done: int):
        bar.append(tqdm(total=total, initial=done, desc="study", unit="task", file=sys.stderr))
        return lambda: bar[0].update(1)

    try:
        rows = run_study(plan, args.out, options, progress)
    finally:
        for b in bar:
            b.close()
    print(f"{len(rows)} rows in {args.out / 'study.json'}; summary in {args.out / 'study.md'}")
    return 0
