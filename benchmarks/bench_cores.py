"""What the machine's two cores allow: the same solver chunk on each core alone and on both at once.

Run ``python benchmarks/bench_cores.py [--rounds R] [--repeat K]``. No railfw parallel code is
involved: this process and one forked child are pinned to core 0 and core 1
(``os.sched_setaffinity``) and each solves the same frequency chunk ``K`` times (the chapter 5
track, N = 201, 1613 frequencies, wave solver, free-rail waves recomputed each time: one chunk of
a parallel ``thesis/fig2_12`` run in size). Per round it prints the median time on core 0 alone,
core 1 alone, and on both at once, and the speed-up two processes could reach in those seconds,
2 x (the faster core alone) / (the slower of the two together); an n_jobs = 2 ratio can only be
judged against it. On a shared virtual machine a core can run at 60 % of its speed for seconds
at a time, alone or not (docs/performance.md, "Two cores of a shared VM (2026-12-23)").
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import statistics
import time

import numpy as np


def _problem():
    import railfw
    from railfw.api import resolved_config
    from railfw.studies.receptance import ReceptanceStudy

    cfg = railfw.compose(["track.num_supports=201", "solver.far_field=free", "solver.name=wave", "progress=false"])
    plan = ReceptanceStudy().prepare(resolved_config(cfg))
    omega = 2 * np.pi * np.linspace(50.0, 1500.0, 1613)
    return omega, plan.problem, plan.positions


def _loop(core: int, repeat: int, start_at: float | None = None) -> list[float]:
    """``repeat`` solves of the chunk on ``core``, s each (the free-rail waves recomputed each time)."""
    from railfw.parallel.sweep import computing
    from railfw.solvers import WaveScatteringSolver
    from railfw.solvers.wave import clear_wave_cache

    os.sched_setaffinity(0, {core})
    omega, problem, positions = PROBLEM
    times = []
    if start_at is not None:
        time.sleep(max(0.0, start_at - time.perf_counter()))
    with computing():
        for _ in range(repeat):
            clear_wave_cache()
            start = time.perf_counter()
            WaveScatteringSolver().solve(omega, problem, positions)
            times.append(time.perf_counter() - start)
    return times


PROBLEM = None


def main() -> None:
    global PROBLEM  # noqa: PLW0603 (set before the fork: the pool's child inherits it)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--repeat", type=int, default=8, help="solves per core and measurement")
    args = parser.parse_args()
    if not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2:
        print("needs two cores and os.sched_setaffinity (Linux); nothing measured")
        return
    PROBLEM = _problem()
    own = os.sched_getaffinity(0)
    _loop(0, 2)  # warm-up: imports, the rail's matrices
    context = multiprocessing.get_context("fork")
    print("median seconds per solve; allowed: 2 x (the faster core alone) / (the slower one together)")
    print(f"{'round':>5} {'core 0 alone':>13} {'core 1 alone':>13} {'together 0 / 1':>17} {'allowed':>8}")
    ceilings = []
    try:
        with context.Pool(1) as pool:
            pool.apply(_loop, (1, 2))
            for round_ in range(1, args.rounds + 1):
                alone0 = statistics.median(_loop(0, args.repeat))
                alone1 = statistics.median(pool.apply(_loop, (1, args.repeat)))
                start_at = time.perf_counter() + 0.2
                child = pool.apply_async(_loop, (1, args.repeat, start_at))
                together0 = statistics.median(_loop(0, args.repeat, start_at))
                together1 = statistics.median(child.get())
                ceiling = 2 * min(alone0, alone1) / max(together0, together1)
                ceilings.append(ceiling)
                print(f"{round_:5d} {alone0:12.3f}s {alone1:12.3f}s {together0:8.3f} / {together1:.3f}s"
                      f" {ceiling:7.2f}x")
    finally:
        os.sched_setaffinity(0, own)
    print(f"two processes could reach {min(ceilings):.2f}-{max(ceilings):.2f}x over one in these rounds "
          f"(median {statistics.median(ceilings):.2f}x)")


if __name__ == "__main__":
    main()
