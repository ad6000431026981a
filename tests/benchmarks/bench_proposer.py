"""Proposer latency: loading the shipped checkpoint, and a 30-step proposal on one thread.

Run: python tests/benchmarks/bench_proposer.py  (prints the figures; acceptance: load under
2 s, median 30-step greedy proposal under 50 ms after loading). The request is chicken
noodle soup, whose plan is 32 steps, so the figure is for a proposal of at least 30.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import torch

from learned.decode import load_proposer


def _host_probe() -> Callable[[], float]:
    """A fixed workload like a decoding step's (fp32 matrix-vector products, 3 MB of weights
    each), timed between requests: this shared machine's speed moves by a third from minute
    to minute, and a proposal's time over the probe's moves much less."""
    weights, vector = torch.randn(1536, 512), torch.randn(1, 512)

    def run() -> float:
        began = time.perf_counter()
        for _ in range(100):
            torch.nn.functional.linear(vector, weights)
        return time.perf_counter() - began
    return run


def main(repeats: int = 30) -> dict:
    torch.set_num_threads(1)
    began = time.perf_counter()
    proposer = load_proposer()
    load_s = time.perf_counter() - began
    recipe = "chicken noodle soup"
    ingredients = ["butter", "shallot", "carrot", "celery", "chicken", "chicken broth", "egg noodles",
                   "salt", "pepper", "parsley"]
    proposer.propose(recipe, ingredients)  # warm-up: embeds "shallot" once if new
    probe = _host_probe()
    times, probes, steps = [], [], 0
    for _ in range(repeats):
        began = time.perf_counter()
        [best] = proposer.propose(recipe, ingredients, max_steps=40)
        times.append(time.perf_counter() - began)
        steps = len(best.subgoals)
        probes.append(probe())
    beam = []
    for _ in range(5):
        began = time.perf_counter()
        proposer.propose(recipe, ingredients, beams=4, max_steps=40)
        beam.append(time.perf_counter() - began)
    over_probe = statistics.median(t / p for t, p in zip(times, probes, strict=True))
    figures = {"load_s": round(load_s, 3), "greedy_steps": steps,
               "greedy_median_ms": round(1000 * statistics.median(times), 1),
               "greedy_min_ms": round(1000 * min(times), 1),
               "greedy_ms_per_step": round(1000 * statistics.median(times) / max(1, steps), 2),
               "greedy_p90_ms": round(1000 * sorted(times)[int(0.9 * len(times))], 1),
               "beam4_median_ms": round(1000 * statistics.median(beam), 1),
               "host_probe_ms": round(1000 * statistics.median(probes), 1),
               "greedy_over_probe": round(over_probe, 2)}
    print(figures)
    return figures


if __name__ == "__main__":
    main()
