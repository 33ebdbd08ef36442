"""Frequency chunking over processes: no oversubscription, chunks independent of n_jobs, progress."""

from __future__ import annotations

import numpy as np
from joblib import Parallel, delayed

from railfw.sweep import MEMORY_BUDGET, effective_jobs, frequency_chunks, map_chunks


def _square(values):
    return values**2


def test_chunks_cover_the_axis_and_respect_the_memory_budget():
    chunks = frequency_chunks(1451, bytes_per_frequency=1e6)
    assert chunks[0].start == 0 and chunks[-1].stop == 1451
    assert all(a.stop == b.start for a, b in zip(chunks, chunks[1:], strict=False))
    assert max(c.stop - c.start for c in chunks) * 1e6 <= MEMORY_BUDGET
    assert len(frequency_chunks(1451, 1.0)) >= 8  # progress granularity


def test_inner_sweeps_inside_a_worker_run_serially():
    assert effective_jobs(2) == min(2, __import__("os").cpu_count())
    inner = Parallel(n_jobs=2)(delayed(effective_jobs)(2) for _ in range(2))
    assert inner == [1, 1]


def test_map_chunks_is_ordered_and_identical_for_any_job_count(capsys):
    values = np.arange(100.0)
    chunks = frequency_chunks(values.size, 1.0)
    one = np.concatenate(map_chunks(_square, values, chunks, n_jobs=1, progress=True))
    two = np.concatenate(map_chunks(_square, values, chunks, n_jobs=2))
    np.testing.assert_array_equal(one, values**2)
    np.testing.assert_array_equal(two, one)
