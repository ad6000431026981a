"""The host probe every benchmark prints beside its figures.

This shared machine's speed moves by a third from minute to minute, and more when others
run; a figure over the probe, timed in the same minute, moves much less. The probe is a
fixed workload like a decoding step's: 100 fp32 products of a 1536 by 512 matrix (3 MB,
which stays in the cache) and a vector, on one thread. About 9 to 10 ms on a quiet AMD EPYC
core; docs/performance.md gives each target as a ratio to it.
"""

from __future__ import annotations

import statistics
import time

import torch


class HostProbe:
    """Times the probe on demand and keeps every time, so that a benchmark can time it
    between its own runs and report ratios run by run."""

    def __init__(self) -> None:
        torch.set_num_threads(1)
        self.weights, self.vector = torch.randn(1536, 512), torch.randn(1, 512)
        self.times: list[float] = []
        self()  # warm-up, not kept
        self.times.clear()

    def __call__(self) -> float:
        began = time.perf_counter()
        for _ in range(100):
            torch.nn.functional.linear(self.vector, self.weights)
        seconds = time.perf_counter() - began
        self.times.append(seconds)
        return seconds

    def median_ms(self, at_least: int = 5) -> float:
        """The median probe in ms, timing more probes first if fewer than `at_least` ran."""
        while len(self.times) < at_least:
            self()
        return 1000 * statistics.median(self.times)

    def ratio(self, seconds: list[float]) -> float:
        """The median, run by run, of each time over the probe timed after it (or the median
        probe where there are fewer probes than times)."""
        if len(self.times) >= len(seconds):
            return statistics.median(t / p for t, p in zip(seconds, self.times[-len(seconds):], strict=True))
        return statistics.median(seconds) / (self.median_ms() / 1000)
