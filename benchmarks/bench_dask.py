"""Time the Dask backend (parallel.backend=dask) against joblib, and its cost per task.

Usage: ``python3 benchmarks/bench_dask.py [--samples 100] [--repeat 3] [--tasks 2000]``

1. The ``thesis/fig5_8`` random-track study (Timoshenko rail, N = 80, ``--samples`` samples,
   1451 frequencies) on joblib with ``n_jobs=2`` (pool warmed first) and on a local Dask cluster
   of two single-threaded worker processes on 127.0.0.1 (started first; its first run, with the
   workers' imports, is timed apart); best of ``--repeat``, the ratio Dask / joblib (target <= 1.3).
   Also: what each map of the study ships (the pickled task function, per task) and how it was planned.
2. Cost per task: ``--tasks`` no-op chunks through railfw's map (``DaskRunner.map``: submit,
   schedule, :func:`railfw.parallel.sweep.computing` in the worker, result back, progress), the
   scheduler's own overhead per task (``client.map`` of a no-op and ``gather``, no railfw in the
   path), and a no-op task on joblib's loky worker.
3. The inputs of docs/scaling.md's projections: the default receptance study's serial run time (a
   sweep cell) and the cost and result size of one sample of its uncertainty Monte Carlo.
"""

from __future__ import annotations

import argparse
import os
import pickle
import time

import numpy as np
from timing import best_of

import railfw
from railfw.parallel import dask_map, policy, sweep


def _noop(values):
    return values.size


def _nothing(x):
    return x


def _record_maps(records: list[dict]) -> None:
    """Wrap policy.map_planned: what each map of a study ships and how it is planned."""
    original = policy.map_planned

    def recording(func, values, seconds, bytes_per_item=0.0, n_jobs=1, progress=False, description="map",
                  unit="frequencies"):
        plan = policy.plan_map(len(values), seconds, bytes_per_item, n_jobs, description, unit)
        size = max(c.stop - c.start for c in plan.chunks)
        records.append({"description": description, "items": len(values), "unit": unit, "jobs": plan.jobs,
                        "chunks": len(plan.chunks), "items_per_chunk": size, "where": plan.where,
                        "estimate_s": plan.seconds, "func_bytes": len(pickle.dumps(func))})
        return original(func, values, seconds, bytes_per_item, n_jobs, progress, description, unit)

    policy.map_planned = recording


def per_task(run: object, tasks: int, repeat: int) -> float:
    """Best wall time (s) per task of ``run(tasks)``."""
    return best_of(repeat, lambda: run(tasks)) / tasks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--tasks", type=int, default=2000)
    args = parser.parse_args()
    preset = ["+experiment=thesis/fig5_8", f"study.samples={args.samples}", "progress=false", "n_jobs=2"]
    joblib_cfg = railfw.compose(preset)
    dask_cfg = railfw.compose([*preset, "parallel.backend=dask"])

    sweep.warm_pool(2)
    joblib_s = best_of(args.repeat, lambda: railfw.run_study(joblib_cfg))
    start = time.perf_counter()
    runner = dask_map.local_cluster(2)
    startup = time.perf_counter() - start
    start = time.perf_counter()
    railfw.run_study(dask_cfg)
    first = time.perf_counter() - start
    records: list[dict] = []
    _record_maps(records)
    dask_s = best_of(args.repeat, lambda: railfw.run_study(dask_cfg))
    print(f"cores: {os.cpu_count()}; random track, {args.samples} samples x 1451 frequencies, N = 80, n_jobs=2")
    print(f"joblib (warm pool): {joblib_s:.2f} s; dask, 2 local workers: {dask_s:.2f} s; "
          f"ratio dask / joblib {dask_s / joblib_s:.2f} (target <= 1.3)")
    print(f"dask local cluster start: {startup:.2f} s; its first run (workers import railfw): {first:.2f} s")
    for r in records[-1:]:
        print(f"  map '{r['description']}': {r['items']} {r['unit']} in {r['chunks']} chunks of <= "
              f"{r['items_per_chunk']} on {r['jobs']} workers ({r['where']}); estimated {r['estimate_s']:.2f} s; "
              f"task function {r['func_bytes'] / 1024:.0f} KiB pickled, shipped with each task")

    n = args.tasks
    values = np.arange(float(n))
    chunks = [slice(i, i + 1) for i in range(n)]
    railfw_dask = per_task(lambda k: runner.map(_noop, values, chunks[:k], lambda m: None), n, args.repeat)
    pool = sweep.worker_pool(2)  # joblib's loky worker (one: this process is the other)
    loky = per_task(lambda k: [f.result() for f in [pool.submit(_nothing, i) for i in range(k)]], n, args.repeat)
    client = runner.client
    raw = per_task(lambda k: client.gather(client.map(_nothing, range(k), pure=False)), n, args.repeat)
    print(f"cost per task ({n} no-op tasks): railfw's map on 2 dask workers {1e3 * railfw_dask:.2f} ms; "
          f"dask scheduler alone (client.map + gather) {1e3 * raw:.2f} ms; joblib's loky worker {1e3 * loky:.2f} ms")

    # what the projections in docs/scaling.md start from: one Monte Carlo sample, one sweep cell
    base = ["progress=false", "n_jobs=1"]
    cell = best_of(args.repeat, lambda: railfw.run_study(railfw.compose(base)))
    spec = "{samples: 40, parameters: {track.pad.stiffness: {distribution: lognorm, s: 0.2}}}"
    mc_cfg = railfw.compose([*base, f"study.uncertainty={spec}"])
    ds = railfw.run_study(mc_cfg)
    sample = (best_of(args.repeat, lambda: railfw.run_study(mc_cfg)) - cell) / 40
    per_sample = sum(ds[name].values[0].nbytes for name in ("decay_rate_samples", "tdr_samples"))
    print(f"default receptance study (N = 200, 1451 frequencies), serial: {cell:.3f} s per run (a sweep cell); "
          f"its uncertainty Monte Carlo: {sample:.3f} s and {per_sample / 1024:.1f} KiB of results per sample")
    dask_map.close()


if __name__ == "__main__":
    main()
