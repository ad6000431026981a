"""Benchmark: plan_and_verify without motion on a ~20-step recipe, after warm-up (the same
request again: its compiled problem and fitted recipe are reused), with the time per stage
and the host probe beside (tests/benchmarks/host_probe.py). Target: median 50 ms warm.
Run: python tests/benchmarks/bench_pipeline.py [RECIPE]"""

from __future__ import annotations

import statistics
import sys
import time

import torch
from host_probe import HostProbe

from domains.cooking.recipes import get_recipe
from hybridplan.pipeline import plan_and_verify


def main(recipe_name: str = "chocolate chip cookies", repeats: int = 7) -> None:
    torch.set_num_threads(1)
    recipe = get_recipe(recipe_name)
    ingredients = list(recipe.ingredients)
    start = time.perf_counter()
    plan_and_verify(recipe_name, ingredients)  # warm-up: model, encoder, caches
    first = time.perf_counter() - start
    probe = HostProbe()
    totals, stages = [], {}
    for _ in range(repeats):
        start = time.perf_counter()
        report = plan_and_verify(recipe_name, ingredients)
        totals.append(time.perf_counter() - start)
        probe()
        for stage, seconds in report.timings.items():
            stages.setdefault(stage, []).append(seconds)
    print(f"{recipe_name}: {len(recipe.subgoals)} gold steps, status {report.status}, "
          f"{len(report.steps)} steps")
    print(f"median plan_and_verify: {statistics.median(totals) * 1000:.0f} ms over {repeats} runs "
          f"(first call, model loaded: {first:.2f} s); host probe {probe.median_ms():.1f} ms: "
          f"{probe.ratio(totals):.2f} probes")
    for stage, values in stages.items():
        print(f"  {stage:9s} median {statistics.median(values) * 1000:7.1f} ms")


if __name__ == "__main__":
    main(*sys.argv[1:2])
