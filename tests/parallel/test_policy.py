"""The one chunk/serial rule of every study's map (railfw.parallel.policy)."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import railfw.parallel.policy as policy
import railfw.parallel.sweep as sweep
from railfw.parallel.policy import frequency_chunks, per_item_seconds, plan_map


@pytest.fixture
def two_cores(monkeypatch):
    monkeypatch.setattr(sweep, "effective_jobs", lambda n_jobs: 1 if n_jobs == 1 else 2)


@pytest.mark.parametrize("warm", [False, True])
def test_short_maps_stay_in_this_process(two_cores, monkeypatch, warm):
    monkeypatch.setattr(sweep, "pool_is_warm", lambda jobs: warm)
    threshold = policy.SERIAL_BELOW if warm else policy.COLD_POOL_BELOW
    short = plan_map(100, per_item_seconds(0.99 * threshold / 100), n_jobs=2)
    assert short.jobs == 1 and short.chunks == [slice(0, 100)]  # serial: one chunk
    long = plan_map(100, per_item_seconds(1.01 * threshold / 100), n_jobs=2)
    assert long.jobs == 2 and len(long.chunks) == policy.CHUNKS_PER_PROCESS * 2


def test_long_maps_are_cut_for_progress_and_warned_about(two_cores, monkeypatch, caplog):
    monkeypatch.setattr(sweep, "pool_is_warm", lambda jobs: True)
    per_process = plan_map(1000, per_item_seconds(2.1 * policy.PROGRESS_CHUNKS_AFTER / 1000), n_jobs=2)
    assert len(per_process.chunks) == policy.PROGRESS_CHUNKS_PER_PROCESS * 2
    serial = plan_map(1000, per_item_seconds(1.1 * policy.PROGRESS_CHUNKS_AFTER / 1000), n_jobs=1)
    assert serial.jobs == 1 and len(serial.chunks) == policy.PROGRESS_CHUNKS_PER_PROCESS
    with caplog.at_level(logging.WARNING, logger="railfw.parallel.policy"):
        warned = plan_map(40, per_item_seconds(2.0 * policy.LONG_RUN_WARNING / 40), n_jobs=1, description="big",
                          unit="samples")
    assert warned.seconds == pytest.approx(2.0 * policy.LONG_RUN_WARNING)
    assert any(r.getMessage().startswith("big, 40 samples in 10 chunks") for r in caplog.records)


def test_per_chunk_costs_count_in_the_estimate(two_cores, monkeypatch):
    """``seconds(chunks)`` sees the chunking: a fixed cost per chunk enters the estimate per process."""
    monkeypatch.setattr(sweep, "pool_is_warm", lambda jobs: True)
    plan = plan_map(100, lambda chunks: len(chunks) * 1.0 + 0.01 * sum(c.stop - c.start for c in chunks), n_jobs=2)
    assert plan.seconds == pytest.approx((len(plan.chunks) * 1.0 + 1.0) / 2)


def test_memory_bounds_the_chunks_in_any_plan(two_cores, monkeypatch):
    monkeypatch.setattr(sweep, "pool_is_warm", lambda jobs: True)
    plan = plan_map(1000, per_item_seconds(0.0), bytes_per_item=policy.MEMORY_BUDGET / 100, n_jobs=2)
    assert plan.jobs == 1 and plan.chunks == frequency_chunks(1000, policy.MEMORY_BUDGET / 100)
    assert max(c.stop - c.start for c in plan.chunks) <= 100


def test_map_planned_maps_every_item_in_order(monkeypatch):
    seen = []
    monkeypatch.setattr(sweep, "map_chunks", lambda func, values, chunks, jobs, *a, **k: seen.append(jobs) or
                        [func(values[c]) for c in chunks])
    values = np.arange(30.0)
    parts = policy.map_planned(np.square, values, per_item_seconds(1e-6), n_jobs=2)
    np.testing.assert_array_equal(np.concatenate(parts), values**2)
    assert seen == [1]  # a short map: serial
