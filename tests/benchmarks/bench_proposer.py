"""Proposer latency: loading the shipped checkpoint, and a 32-step proposal on one thread,
on the compiled graph (learned/compiled_decode.py) and, for comparison, the eager fast path.

Run: python tests/benchmarks/bench_proposer.py [CHECKPOINT]  (default: the shipped one;
prints the figures; acceptance: load under 2 s, a greedy proposal in at most 2.5 host
probes, a beam of 4 in at most 2.5 greedy proposals). The request is chicken noodle soup,
whose plan is 32 steps. `load_s` includes scripting the graph; `first_call_ms` is the first
proposal after loading.
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import torch
from host_probe import HostProbe

from learned.decode import load_proposer

RECIPE = "chicken noodle soup"
INGREDIENTS = ["butter", "shallot", "carrot", "celery", "chicken", "chicken broth", "egg noodles",
               "salt", "pepper", "parsley"]


def _timed(run: Callable[[], object], repeats: int, probe: HostProbe) -> tuple[list[float], float]:
    """Seconds of each run, and their median over the probe timed after each."""
    times, probes = [], []
    for _ in range(repeats):
        began = time.perf_counter()
        run()
        times.append(time.perf_counter() - began)
        probes.append(probe())
    return times, statistics.median(t / p for t, p in zip(times, probes, strict=True))


def main(repeats: int = 30, checkpoint: Path | None = None) -> dict:
    torch.set_num_threads(1)
    began = time.perf_counter()
    proposer = load_proposer(checkpoint)
    load_s = time.perf_counter() - began
    proposer.inputs([RECIPE], [INGREDIENTS])  # embeds "shallot" once if new: the encoder is not timed
    began = time.perf_counter()
    [best] = proposer.propose(RECIPE, INGREDIENTS, max_steps=40)
    first_s = time.perf_counter() - began
    probe = HostProbe()
    inputs = proposer.inputs([RECIPE], [INGREDIENTS])
    greedy, greedy_ratio = _timed(lambda: proposer.propose(RECIPE, INGREDIENTS, max_steps=40), repeats, probe)
    beam, beam_ratio = _timed(lambda: proposer.propose(RECIPE, INGREDIENTS, beams=4, max_steps=40), 7, probe)
    eager, eager_ratio = _timed(lambda: proposer.greedy_eager(inputs, 40), 10, probe)
    eager_beam, eager_beam_ratio = _timed(lambda: proposer.beam_eager(inputs, 4, 40), 5, probe)
    ms = lambda seconds: round(1000 * statistics.median(seconds), 1)  # noqa: E731
    figures = {"load_s": round(load_s, 3), "first_call_ms": round(1000 * first_s, 1),
               "greedy_steps": len(best.subgoals),
               "greedy_median_ms": ms(greedy), "greedy_min_ms": round(1000 * min(greedy), 1),
               "greedy_p90_ms": round(1000 * sorted(greedy)[int(0.9 * len(greedy))], 1),
               "beam4_median_ms": ms(beam), "host_probe_ms": round(probe.median_ms(), 1),
               "greedy_over_probe": round(greedy_ratio, 2), "beam4_over_probe": round(beam_ratio, 2),
               "beam4_over_greedy": round(beam_ratio / greedy_ratio, 2),
               "eager_greedy_median_ms": ms(eager), "eager_greedy_over_probe": round(eager_ratio, 2),
               "eager_beam4_median_ms": ms(eager_beam), "eager_beam4_over_probe": round(eager_beam_ratio, 2)}
    print(figures)
    return figures


if __name__ == "__main__":
    main(checkpoint=Path(sys.argv[1]) if len(sys.argv) > 1 else None)
