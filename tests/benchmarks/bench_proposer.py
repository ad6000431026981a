"""Proposer latency: loading the shipped checkpoint, and a 30-step proposal on one thread.

Run: python tests/benchmarks/bench_proposer.py  (prints the figures; acceptance: load under
2 s, median 30-step greedy proposal under 50 ms after loading).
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
    ingredients = ["bread", "bacon", "tomato", "gouda", "mayonnaise", "lettuce", "turkey", "ham"]
    proposer.propose("club sandwich", ingredients)  # warm-up: embeds "gouda" once if new
    times, steps = [], 0
    for _ in range(repeats):
        began = time.perf_counter()
        [best] = proposer.propose("club sandwich", ingredients, max_steps=30)
        times.append(time.perf_counter() - began)
        steps = len(best.subgoals)
    beam = []
    for _ in range(5):
        began = time.perf_counter()
        proposer.propose("club sandwich", ingredients, beams=4, max_steps=30)
        beam.append(time.perf_counter() - began)
    figures = {"load_s": round(load_s, 3), "greedy_steps": steps,
               "greedy_median_ms": round(1000 * statistics.median(times), 1),
               "greedy_p90_ms": round(1000 * sorted(times)[int(0.9 * len(times))], 1),
               "beam4_median_ms": round(1000 * statistics.median(beam), 1)}
    print(figures)
    return figures


if __name__ == "__main__":
    main()
