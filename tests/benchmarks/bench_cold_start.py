"""Cold start: a new process's `hybridplan plan` against the bare import of its dependencies.

Run: python tests/benchmarks/bench_cold_start.py [--pairs 5]  (prints the figures; targets:
a cold `hybridplan plan "club sandwich" -i ...` in at most 1.5 times `python -c "import
torch, transformers, unified_planning"`, median of 5 pairs, and the first call on a fresh
machine, with no embedding cache, within 10 s).

The bare import is this benchmark's host probe: the two commands alternate, so a busy
minute slows both, and the ratio is the figure to compare across machines. The first-call
figures point HYBRIDPLAN_CACHE_DIR at an empty folder: the club sandwich, the README's
brownie with lemon, and a request with a name outside the catalogue (which starts MiniLM to
embed it), each in a new process, then that last one again (its name now cached).
`--against CHECKOUT` also times another checkout's plan command in the same rounds (the
code before a change, say: `git archive COMMIT | tar -x -C DIR`).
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


# the README's main job: lemon, which the recipe never had, stands in for the vanilla
BROWNIE = ["butter", "water", "brownie mix", "egg yolk", "sugar", "lemon"]


def plan_command(ingredients: list[str], recipe: str = "club sandwich") -> list[str]:
    flags = [word for name in ingredients for word in ("-i", name)]
    return [sys.executable, "-m", "hybridplan.cli", "plan", recipe, *flags]


def timed(command: list[str], env: dict[str, str], root: Path = ROOT) -> float:
    """Seconds `command` took in a new process started in `root`; it must succeed (exit 0:
    a verified or repaired plan)."""
    began = time.perf_counter()
    subprocess.run(command, cwd=root, env=env, check=True, stdout=subprocess.DEVNULL, timeout=TIMEOUT_S)
    return time.perf_counter() - began


def checkout_env(root: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": f"{root}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}


def main(pairs: int = 5, against: Path | None = None) -> dict:
    env = checkout_env(ROOT)
    with tempfile.TemporaryDirectory() as fresh:
        first_env = {**env, "HYBRIDPLAN_CACHE_DIR": fresh}
        first_known = timed(plan_command(CLUB), first_env)
        first_readme = timed(plan_command(BROWNIE, "chocolate brownie"), first_env)
        first_new = timed(plan_command(NEW_NAME), first_env)
        again_new = timed(plan_command(NEW_NAME), first_env)  # brie now in the disk cache
    timed(plan_command(CLUB), env)  # the ordinary cache and the OS's file cache warm
    bare, plan, other = [], [], []
    for _ in range(pairs):
        bare.append(timed(BARE, env))
        plan.append(timed(plan_command(CLUB), env))
        if against is not None:
            other.append(timed(plan_command(CLUB), checkout_env(against), against))
    figures = {"bare_import_median_s": round(statistics.median(bare), 2),
               "plan_median_s": round(statistics.median(plan), 2),
               "plan_over_bare": round(statistics.median(plan) / statistics.median(bare), 2),
               "pair_ratios": [round(p / b, 2) for p, b in zip(plan, bare, strict=True)],
               "first_call_known_s": round(first_known, 2),
               "first_call_readme_s": round(first_readme, 2),
               "first_call_new_name_s": round(first_new, 2),
               "second_call_new_name_s": round(again_new, 2)}
    if against is not None:
        figures["against_plan_median_s"] = round(statistics.median(other), 2)
        figures["against_over_bare"] = round(statistics.median(other) / statistics.median(bare), 2)
    print(figures)
    return figures


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=5)
    parser.add_argument("--against", type=Path, default=None, metavar="CHECKOUT",
                        help="also time the plan command of another checkout, in the same rounds")
    args = parser.parse_args()
    main(args.pairs, args.against)
