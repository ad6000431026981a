"""`hybridplan report SUITE`: plan and verify a suite of cases and write CI reports.

Exits 1 when the verified-or-repaired rate of the makeable cases is below --min-verified,
a case that cannot be made is reported as made, or a plan called verified or repaired has
a step the sense check objects to."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tqdm import tqdm

from hybridplan.commands.common import add_worker_options, writable_file
from hybridplan.realistic import REALISTIC_SUITE
from hybridplan.suite import DEFAULT_SUITE, load_suite, run_suite, write_atomic
from hybridplan.workers import WorkerOptions


def register(p: argparse.ArgumentParser) -> None:
    """Add the options of `hybridplan report` to its parser."""
    p.description = __doc__
    p.add_argument("suite", nargs="?", default=DEFAULT_SUITE,
                   help=f'a JSON file of cases, "{DEFAULT_SUITE}" (the built-in suite) or '
                        f'"{REALISTIC_SUITE}" (requests as people make them, generated with a fixed seed)')
    p.add_argument("--md", type=Path, help="write the Markdown report here")
    p.add_argument("--junit", type=Path, help="write the JUnit XML report here")
    p.add_argument("--json", type=Path, help="write the JSON summary here")
    p.add_argument("--min-verified", type=float, default=0.98,
                   help="lowest acceptable verified-or-repaired rate (default 0.98)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_worker_options(p, workers=1)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    for flag, path in (("--md", args.md), ("--junit", args.junit), ("--json", args.json)):
        writable_file(path, flag)  # before the suite runs: minutes of work must not be lost
    workers = WorkerOptions(args.backend, args.workers, args.address)
    import torch

    from hybridplan.pipeline import plan_and_verify

    torch.set_num_threads(1)
    cases = load_suite(args.suite)
    summary = run_suite(cases, plan_and_verify, workers=workers,
                        progress=lambda results, total: tqdm(results, total=total, desc="cases",
                                                             unit="case", disable=args.quiet))
    data = summary.to_dict()
    for path, text in ((args.md, summary.to_markdown()), (args.junit, summary.to_junit_xml()),
                       (args.json, json.dumps(data, indent=2))):
        if path is not None:
            write_atomic(path, text)
    rate = data["verified_or_repaired_rate"] or 0.0
    print(f"{data['cases']} cases: verified or repaired {rate:.1%} of {data['makeable']} makeable "
          f"({data['verified']} verified, {data['repaired']} repaired); "
          f"cannot-be-made rejected {data['unmakeable_rejected']}/{data['unmakeable']}; "
          f"sense-flagged verified or repaired: {data['sense_flagged']}")
    unmakeable_ok = data["unmakeable_rejected"] == data["unmakeable"]
    return 0 if rate >= args.min_verified and unmakeable_ok and not data["sense_flagged"] else 1
