"""Frequency chunking over processes: no oversubscription, chunking rule, identical results, progress."""

from __future__ import annotations

import logging

import numpy as np
import pytest
from joblib import Parallel, delayed

import railfw.parallel.policy as policy
import railfw.parallel.sweep as sweep
from railfw.parallel.policy import MEMORY_BUDGET, frequency_chunks
from railfw.parallel.sweep import effective_jobs, map_chunks


def _square(values):
    return values**2


def _slow_square(values):
    import time

    time.sleep(0.02)
    return values**2


def test_chunks_cover_the_axis_and_respect_the_memory_budget():
    chunks = frequency_chunks(1451, bytes_per_frequency=1e6)
    assert chunks[0].start == 0 and chunks[-1].stop == 1451
    assert all(a.stop == b.start for a, b in zip(chunks, chunks[1:], strict=False))
    assert max(c.stop - c.start for c in chunks) * 1e6 <= MEMORY_BUDGET
    sizes = [c.stop - c.start for c in chunks]
    assert max(sizes) - min(sizes) <= 1  # balanced


def test_small_serial_runs_are_one_chunk_and_parallel_runs_one_per_worker():
    assert frequency_chunks(1451, 1e3) == [slice(0, 1451)]
    two = frequency_chunks(1451, 1e3, parts=2)
    assert [c.stop - c.start for c in two] == [725, 726]
    assert len(frequency_chunks(5, 1e3, parts=8)) == 5  # never an empty chunk
    assert frequency_chunks(0, 1e3) == []


def test_inner_sweeps_inside_a_worker_run_serially():
    assert effective_jobs(2) == min(2, __import__("os").cpu_count())
    inner = Parallel(n_jobs=2)(delayed(effective_jobs)(2) for _ in range(2))
    assert inner == [1, 1]


def test_map_chunks_is_ordered_and_identical_for_any_job_count(capsys):
    values = np.arange(100.0)
    chunks = frequency_chunks(values.size, 1.0, parts=8)
    one = np.concatenate(map_chunks(_square, values, chunks, n_jobs=1, progress=True))
    two = np.concatenate(map_chunks(_square, values, chunks, n_jobs=2))
    np.testing.assert_array_equal(one, values**2)
    np.testing.assert_array_equal(two, one)


def _slow_pid(values):
    import os
    import time

    time.sleep(0.15)
    return np.full(values.size, os.getpid())


def _pid(values):
    import os

    return np.full(values.size, os.getpid())


def _fails_on_negative(values):
    if np.any(values < 0):
        raise ValueError(f"negative value in chunk starting at {values[0]:g}")
    return values


def test_this_process_and_the_workers_share_the_chunks_from_both_ends():
    """n_jobs = 2 (docs/performance.md): this process computes from the end of the list, also
    while a cold pool's worker starts, and one worker from the front; a warm pool's worker takes
    about half. Order and sizes kept."""
    import os

    sweep.worker_pool(2).shutdown(wait=True)  # cold
    values = np.arange(48.0)
    chunks = frequency_chunks(values.size, 1.0, parts=16)
    for cold in (True, False):
        pids = map_chunks(_slow_pid, values, chunks, n_jobs=2)
        owners = [int(part[0]) for part in pids]
        assert [part.size for part in pids] == [c.stop - c.start for c in chunks]
        mine = [i for i, pid in enumerate(owners) if pid == os.getpid()]
        workers = set(owners) - {os.getpid()}
        assert len(workers) == 1 and owners[0] in workers  # one worker, from the front
        assert owners[-1] == os.getpid() and mine == list(range(mine[0], 16))  # this process: the end
        if not cold:
            assert 5 <= len(mine) <= 11  # a warm worker takes about half (0.15 s chunks)
    assert sweep.worker_pool(1) is None  # serial: no pool


def test_a_worker_that_never_answers_leaves_every_chunk_to_this_process(monkeypatch):
    """A pool whose worker has not answered by the time every chunk is claimed: this process also
    computes the chunks still in flight (newest first) instead of waiting."""
    import os

    sweep.worker_pool(2).shutdown(wait=True)  # cold: 0.3-0.6 s to the first answer
    values = np.arange(4.0)
    pids = map_chunks(_pid, values, frequency_chunks(values.size, 1.0, parts=4), n_jobs=2)
    assert [int(part[0]) for part in pids] == [os.getpid()] * 4


def test_a_workers_error_is_raised_and_the_pool_can_be_used_again():
    values = np.concatenate([-np.ones(4), np.arange(60.0)])  # the first chunk, a worker's, fails
    with pytest.raises(ValueError, match="negative value in chunk starting at -1"):
        map_chunks(_fails_on_negative, values, frequency_chunks(values.size, 1.0, parts=8), n_jobs=2)
    again = map_chunks(_square, np.arange(20.0), frequency_chunks(20, 1.0, parts=4), n_jobs=2)
    np.testing.assert_array_equal(np.concatenate(again), np.arange(20.0) ** 2)


def test_blas_libraries_are_probed_once_per_process(monkeypatch):
    created = []
    import threadpoolctl

    class Counting(threadpoolctl.ThreadpoolController):
        def __init__(self):
            created.append(1)
            super().__init__()

    monkeypatch.setattr(threadpoolctl, "ThreadpoolController", Counting)
    monkeypatch.setattr(sweep, "_BLAS", {})
    values = np.arange(40.0)
    for _ in range(3):
        map_chunks(_square, values, frequency_chunks(values.size, 1.0, parts=4))
    assert len(created) == 1


def test_progress_is_logged_without_a_terminal(monkeypatch, caplog):
    monkeypatch.setattr(sweep, "PROGRESS_INTERVAL", 0.0)
    values = np.arange(40.0)
    with caplog.at_level(logging.INFO, logger="railfw.parallel.sweep"):
        map_chunks(_slow_square, values, frequency_chunks(values.size, 1.0, parts=4), progress=False, description="t")
    lines = [r.getMessage() for r in caplog.records if r.name == "railfw.parallel.sweep"]
    assert any("10/40 frequencies" in line for line in lines), lines
    assert lines[-1].startswith("t: 40 frequencies in")


@pytest.mark.parametrize("far_field", ["free", "periodic"])
def test_solve_track_is_bitwise_identical_for_one_and_two_jobs(far_field, monkeypatch):
    monkeypatch.setattr(policy, "COLD_POOL_BELOW", 0.0)
    monkeypatch.setattr(policy, "SERIAL_BELOW", 0.0)  # really use two workers on this small track
    from railfw.interfaces import SupportValues
    from railfw.models.rails.timoshenko import TimoshenkoRail
    from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
    from railfw.solvers import TrackProblem, WaveScatteringSolver
    from railfw.studies.engine import solve_track

    rail = TimoshenkoRail({"E": 2.1e11, "G": 0.77e11, "density": 8000.0, "area": 7.69e-3,
                           "second_moment": 30.55e-6, "shear_coefficient": 0.4, "loss_factor": 0.01})
    full = lambda value: np.full(30, value, dtype=float)  # noqa: E731
    values = SupportValues(full(68.8e6), full(0.25), full(150.0), full(151e6), full(0.6), full(0.0))
    problem = TrackProblem(rail, PadSleeperBallast(), values, (np.arange(30) - 14.5) * 0.6, "discrete", 0.6)
    frequency = np.linspace(50.0, 1500.0, 301)
    positions = np.round(np.linspace(0.0, 6.0, 11), 6)
    solver = WaveScatteringSolver(far_field=far_field)
    one = solve_track(problem, frequency, positions, n_jobs=1, solver=solver)
    two = solve_track(problem, frequency, positions, n_jobs=2, solver=solver)
    for name in ("point", "transfer", "port_displacement"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name))


def test_solve_track_warns_about_long_runs_and_chunks_them_for_progress(monkeypatch, caplog):
    from railfw.interfaces import SupportValues
    from railfw.models.rails.timoshenko import TimoshenkoRail
    from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
    from railfw.solvers import TrackProblem, WaveScatteringSolver
    from railfw.studies.engine import solve_track

    rail = TimoshenkoRail({"E": 2.1e11, "G": 0.77e11, "density": 8000.0, "area": 7.69e-3,
                           "second_moment": 30.55e-6, "shear_coefficient": 0.4, "loss_factor": 0.01})
    full = lambda value: np.full(10, value, dtype=float)  # noqa: E731
    values = SupportValues(full(68.8e6), full(0.25), full(150.0), full(151e6), full(0.6), full(0.0))
    problem = TrackProblem(rail, PadSleeperBallast(), values, (np.arange(10) - 4.5) * 0.6, "discrete", 0.6)
    solver = WaveScatteringSolver()
    seen = []
    monkeypatch.setattr(sweep, "map_chunks", lambda func, values, chunks, *a, **k: seen.append(chunks) or
                        [func(values[c]) for c in chunks])
    frequency = np.linspace(50.0, 500.0, 40)
    solve_track(problem, frequency, np.zeros(1), solver=solver)
    assert len(seen[-1]) == 1  # short serial run: one chunk
    monkeypatch.setattr(policy, "LONG_RUN_WARNING", 0.0)
    monkeypatch.setattr(policy, "PROGRESS_CHUNKS_AFTER", 0.0)
    with caplog.at_level(logging.WARNING, logger="railfw.parallel.policy"):
        solve_track(problem, frequency, np.zeros(1), solver=solver)
    assert len(seen[-1]) == 10
    assert any("estimated run time" in r.getMessage() for r in caplog.records)


def test_short_runs_stay_in_this_process(monkeypatch):
    """A run estimated below SERIAL_BELOW seconds never starts worker processes."""
    from conftest import make_problem

    from railfw.studies.engine import solve_track

    calls = []
    monkeypatch.setattr(sweep, "map_chunks", lambda func, values, chunks, jobs, *a, **k: calls.append(jobs) or
                        [func(values[c]) for c in chunks])
    solve_track(make_problem(count=40), np.linspace(50.0, 500.0, 20), np.array([0.0, 1.2]), n_jobs=2)
    assert calls == [1]


@pytest.mark.parametrize("warm", [False, True])
def test_a_cold_pool_is_started_only_for_runs_that_win_it_back(warm, monkeypatch):
    """Between SERIAL_BELOW and COLD_POOL_BELOW estimated seconds: parallel only on a warm pool."""
    from conftest import make_problem

    from railfw.studies.engine import solve_track

    calls = []
    monkeypatch.setattr(sweep, "map_chunks", lambda func, values, chunks, jobs, *a, **k: calls.append(jobs) or
                        [func(values[c]) for c in chunks])
    monkeypatch.setattr(sweep, "pool_is_warm", lambda jobs: warm)
    monkeypatch.setattr(policy, "SERIAL_BELOW", 0.0)
    monkeypatch.setattr(policy, "COLD_POOL_BELOW", 1e9)
    solve_track(make_problem(count=40), np.linspace(50.0, 500.0, 20), np.array([0.0, 1.2]), n_jobs=2)
    assert calls == [2 if warm else 1]


def test_a_pool_is_warm_once_a_worker_answered_and_cold_once_its_workers_ended():
    sweep.worker_pool(2).shutdown(wait=True)
    assert not sweep.pool_is_warm(2)
    values = np.arange(24.0)
    map_chunks(_slow_pid, values, frequency_chunks(values.size, 1.0, parts=8), n_jobs=2)  # the worker answers
    assert sweep.pool_is_warm(2) and not sweep.pool_is_warm(1)
    sweep.worker_pool(2).shutdown(wait=True)
    assert not sweep.pool_is_warm(2)
    assert sweep.warm_pool(2) is sweep.worker_pool(2) and sweep.pool_is_warm(2)  # started and answered
    assert sweep.warm_pool(1) is None
