"""Shared timing helper of the benchmark scripts (run from this folder or as ``python benchmarks/X.py``)."""

from __future__ import annotations

import time
from collections.abc import Callable

__all__ = ["best_of"]


def best_of(repeat: int, func: Callable[[], object], before: Callable[[], object] | None = None) -> float:
    """Best wall time (s) of ``repeat`` calls of ``func``; ``before`` runs untimed before each call."""
    times = []
    for _ in range(repeat):
        if before is not None:
            before()
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)
