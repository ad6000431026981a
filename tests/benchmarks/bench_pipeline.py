"""Benchmark: plan_and_verify without motion on a ~20-step recipe, after warm-up, with the
time per stage. Target: median under 300 ms. Run: python tests/benchmarks/bench_pipeline.py"""

from __future__ import annotations

import statistics
import sys
import time

import torch

from domains.cooking.recipes import get_recipe
from hybridplan.pipeline import plan_and_verify


def main(recipe_name: str = "chocolate chip cookies", repeats: int = 7) -> None:
    torch.set_num_threads(1)
    recipe = get_recipe(recipe_name)
    ingredients = list(recipe.ingredients)
    plan_and_verify(recipe_name, ingredients)  # warm-up: model, encoder, caches
    totals, stages = [], {}
    for _ in range(repeats):
        start = time.perf_counter()
        report = plan_and_verify(recipe_name, ingredients)
        totals.append(time.perf_counter() - start)
        for stage, seconds in report.timings.items():
            stages.setdefault(stage, []).append(seconds)
    print(f"{recipe_name}: {len(recipe.subgoals)} gold steps, status {report.status}, "
          f"{len(report.steps)} steps")
    print(f"median plan_and_verify: {statistics.median(totals) * 1000:.0f} ms over {repeats} runs")
    for stage, values in stages.items():
        print(f"  {stage:9s} median {statistics.median(values) * 1000:7.1f} ms")


if __name__ == "__main__":
    main(*sys.argv[1:2])
