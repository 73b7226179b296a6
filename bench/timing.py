"""Timing helpers the benchmark scripts share: medians of repeated calls, in microseconds
(a median, since the shared machine's noise comes in bursts)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Iterable


def median_us(fn: Callable[[], object], n: int = 500, warmup: int = 0) -> float:
    """The median time of ``n`` calls of ``fn``, after ``warmup`` untimed ones."""
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts) * 1e6


def median_update_us(agent, batches: Iterable[tuple]) -> float:
    """The median time of ``agent.update(*batch)`` over ``batches``, one call each."""
    it = iter(batches)
    return median_us(lambda: agent.update(*next(it)), n=len(batches))
