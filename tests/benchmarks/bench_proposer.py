"""Proposer latency: loading the shipped checkpoint, and a 30-step proposal on one thread.

Run: python tests/benchmarks/bench_proposer.py  (prints the figures; acceptance: load under
2 s, median 30-step greedy proposal under 50 ms after loading). The request is chicken
noodle soup, whose plan is 32 steps, so the figure is for a proposal of at least 30.
"""

from __future__ import annotations

import statistics
import time

import torch

from learned.decode import load_proposer


def main(repeats: int = 30) -> dict:
    torch.set_num_threads(1)
    began = time.perf_counter()
    proposer = load_proposer()
    load_s = time.perf_counter() - began
    recipe = "chicken noodle soup"
    ingredients = ["butter", "shallot", "carrot", "celery", "chicken", "chicken broth", "egg noodles",
                   "salt", "pepper", "parsley"]
    proposer.propose(recipe, ingredients)  # warm-up: embeds "shallot" once if new
    times, steps = [], 0
    for _ in range(repeats):
        began = time.perf_counter()
        [best] = proposer.propose(recipe, ingredients, max_steps=40)
        times.append(time.perf_counter() - began)
        steps = len(best.subgoals)
    beam = []
    for _ in range(5):
        began = time.perf_counter()
        proposer.propose(recipe, ingredients, beams=4, max_steps=40)
        beam.append(time.perf_counter() - began)
    figures = {"load_s": round(load_s, 3), "greedy_steps": steps,
               "greedy_median_ms": round(1000 * statistics.median(times), 1),
               "greedy_min_ms": round(1000 * min(times), 1),
               "greedy_ms_per_step": round(1000 * statistics.median(times) / max(1, steps), 2),
               "greedy_p90_ms": round(1000 * sorted(times)[int(0.9 * len(times))], 1),
               "beam4_median_ms": round(1000 * statistics.median(beam), 1)}
    print(figures)
    return figures


if __name__ == "__main__":
    main()
