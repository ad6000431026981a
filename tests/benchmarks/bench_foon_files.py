"""Benchmark: FOON files from elsewhere planned as written, as `hybridplan plan --recipe-file`
plans them.

Every FOON-111 subgraph (`../shared/foon`, or the folder given) is read with
`hybridplan.foon_file.read_foon_file` and planned by `plan_and_verify` with its own
ingredients, the shipped model proposing; counted per part of the FOON split (develop:
rules were written looking at these; held-out: never looked at):

- `verified`, `repaired`, `failed`, `refused` (a file the reader or the compiler refuses);
- `failures`: how many failed for each reason (its first words);
- `asked`: plans whose recipe asked more of an ingredient than the catalogue grants
  (the report's `resolved.recipe_asks`);
- `median_s`: seconds a file, reading and compiling included.

    python tests/benchmarks/bench_foon_files.py [FOON_DIR]

Prints one JSON object, part -> figures.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

import torch

from domains.errors import HybridPlanError, InvalidInputError
from domains.foon.split import split_names
from hybridplan.foon_file import read_foon_file
from hybridplan.pipeline import plan_and_verify
from learned.foon_data import subgraph_files

FOON_DIR = Path(__file__).resolve().parents[2].parent / "shared" / "foon"


def plan_files(folder: Path) -> dict[str, dict]:
    files = subgraph_files(folder)
    parts = split_names(f.name for f in files)
    counts: dict[str, Counter] = defaultdict(Counter)
    failures: dict[str, Counter] = defaultdict(Counter)
    seconds: dict[str, list[float]] = defaultdict(list)
    for path in files:
        part, began = parts[path.name], time.perf_counter()
        try:
            recipe = read_foon_file(path)
            report = plan_and_verify(recipe)
        except HybridPlanError as error:
            counts[part]["refused"] += 1
            failures[part][f"refused: {str(error)[:60]}"] += 1
            continue
        seconds[part].append(time.perf_counter() - began)
        counts[part][report.status] += 1
        counts[part]["asked"] += "recipe_asks" in report.resolved
        if not report.ok:
            failures[part][(report.reason or "").split(":")[0][:60]] += 1
    return {part: {"files": sum(counts[part][k] for k in ("verified", "repaired", "failed", "refused")),
                   **counts[part], "failures": dict(failures[part]),
                   "median_s": round(statistics.median(seconds[part]), 2) if seconds[part] else None}
            for part in sorted(counts)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("foon_dir", nargs="?", type=Path, default=FOON_DIR)
    args = parser.parse_args()
    torch.set_num_threads(1)
    try:
        print(json.dumps(plan_files(args.foon_dir), indent=1))
    except InvalidInputError as error:  # no such folder, or no subgraphs in it
        print(f"bench_foon_files: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
