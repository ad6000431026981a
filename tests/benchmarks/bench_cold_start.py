"""Cold start: a new process's `hybridplan plan` against the bare import of its dependencies.

Run: python tests/benchmarks/bench_cold_start.py [--pairs 5]  (prints the figures; targets:
a cold `hybridplan plan "club sandwich" -i ...` in at most 1.5 times `python -c "import
torch, transformers, unified_planning"`, median of 5 pairs, and the first call on a fresh
machine, with no embedding cache, within 10 s).

The bare import is this benchmark's host probe: the two commands alternate, so a busy
minute slows both, and the ratio is the figure to compare across machines. The first-call
figures point HYBRIDPLAN_CACHE_DIR at an empty folder: a known request, and one with a name
outside the catalogue (which starts MiniLM to embed it), each in a new process.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BARE = [sys.executable, "-c", "import torch, transformers, unified_planning"]
CLUB = ["bread", "turkey", "ham", "bacon", "lettuce", "tomato", "cheddar cheese", "mayonnaise"]
# "brie" is in neither the catalogue nor the shipped vectors: the resolver and the proposer
# must embed it, so MiniLM loads.
NEW_NAME = ["bread", "turkey", "ham", "bacon", "lettuce", "tomato", "brie", "mayonnaise"]
TIMEOUT_S = 120


def plan_command(ingredients: list[str]) -> list[str]:
    flags = [word for name in ingredients for word in ("-i", name)]
    return [sys.executable, "-m", "hybridplan.cli", "plan", "club sandwich", *flags]


def timed(command: list[str], env: dict[str, str]) -> float:
    """Seconds `command` took in a new process; it must succeed (exit 0: a verified or
    repaired plan)."""
    began = time.perf_counter()
    subprocess.run(command, cwd=ROOT, env=env, check=True, stdout=subprocess.DEVNULL, timeout=TIMEOUT_S)
    return time.perf_counter() - began


def main(pairs: int = 5) -> dict:
    env = {**os.environ, "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    with tempfile.TemporaryDirectory() as fresh:
        first_env = {**env, "HYBRIDPLAN_CACHE_DIR": fresh}
        first_known = timed(plan_command(CLUB), first_env)
        first_new = timed(plan_command(NEW_NAME), first_env)
        again_new = timed(plan_command(NEW_NAME), first_env)  # brie now in the disk cache
    timed(plan_command(CLUB), env)  # the ordinary cache and the OS's file cache warm
    bare, plan = [], []
    for _ in range(pairs):
        bare.append(timed(BARE, env))
        plan.append(timed(plan_command(CLUB), env))
    figures = {"bare_import_median_s": round(statistics.median(bare), 2),
               "plan_median_s": round(statistics.median(plan), 2),
               "plan_over_bare": round(statistics.median(plan) / statistics.median(bare), 2),
               "pair_ratios": [round(p / b, 2) for p, b in zip(plan, bare, strict=True)],
               "first_call_known_s": round(first_known, 2),
               "first_call_new_name_s": round(first_new, 2),
               "second_call_new_name_s": round(again_new, 2)}
    print(figures)
    return figures


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=5)
    main(parser.parse_args().pairs)
