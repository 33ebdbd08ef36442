"""Time the chapter 5 track's point receptance against numpy's bare stacked solve (issue target).

Usage: ``python3 benchmarks/bench_receptance.py [--repeat 5]``

Prints, for the thesis's chapter 5 uniform track (80 supports, 1451 frequencies 50-1500 Hz):
- the point receptance through railfw's solver (per solver variant),
- the whole in-process study (``railfw.run_study``: validation, solve, transfer receptances,
  decay rate, Dataset), single process,
- ``numpy.linalg.solve`` alone on the same stacked (1451, 80, 80) complex systems,
all with one BLAS thread (threadpoolctl), the best of ``--repeat`` runs; then whole studies
(``railfw.run_study``, best of ``--repeat`` after a warm-up run, so joblib workers are warm):
the default study (N = 200) with the wave solver (free, periodic far field) and the dense one,
and the thesis Fig. 2.12 / 3.12 excitation comparisons with n_jobs = 1 and 2.
"""

from __future__ import annotations

import argparse

import numpy as np
from threadpoolctl import threadpool_limits
from timing import best_of

import railfw
from railfw.assembly.track import build_track
from railfw.solvers import DiscreteGreenSolver

OVERRIDES = ["+experiment=thesis/ch5_uniform", "track.num_supports=80", "study.tdr=false", "n_jobs=1"]


def clear_caches(jobs: int = 2) -> None:
    """Clear the wave solver's cache of free-rail waves here and in every worker of the pool that
    ``n_jobs = jobs`` uses, started and warm (:func:`railfw.parallel.sweep.warm_pool`: runs estimated
    under :data:`railfw.parallel.policy.COLD_POOL_BELOW` use a warm pool only)."""
    from railfw.parallel.sweep import warm_pool
    from railfw.solvers.wave import clear_wave_cache

    clear_wave_cache()
    warm_pool(jobs, clear_wave_cache)


def cold_best_of(repeat: int, func) -> float:
    """Best wall time of ``repeat`` calls, s, each cold (wave caches cleared, workers kept warm)."""
    return best_of(repeat, func, before=clear_caches)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    cfg = railfw.compose(OVERRIDES)
    plain = railfw.api.resolved_config(cfg)
    problem = build_track(plain["rail"], plain["track"], "midspan")
    omega = 2 * np.pi * np.linspace(50.0, 1500.0, 1451)
    none = np.zeros(0)
    rng = np.random.default_rng(0)
    size = problem.positions.size
    systems = rng.standard_normal((omega.size, size, size)) + 1j * rng.standard_normal((omega.size, size, size))
    systems += size * np.eye(size)
    rhs = rng.standard_normal((omega.size, size, 1)) + 0j

    variants = {
        "point receptance, dense Green's superposition (full 80x80)": lambda: DiscreteGreenSolver("off").solve(
            omega, problem, none
        ),
        "point receptance, dense, symmetric folding (40x40)": lambda: DiscreteGreenSolver("auto").solve(
            omega, problem, none
        ),
    }
    try:
        from railfw.solvers.wave import WaveScatteringSolver

        variants["point receptance, wave scattering (O(N))"] = lambda: WaveScatteringSolver().solve(
            omega, problem, none
        )
    except ImportError:
        pass
    with threadpool_limits(limits=1):
        bare = cold_best_of(args.repeat, lambda: np.linalg.solve(systems, rhs))
        print(f"numpy.linalg.solve, stacked (1451, {size}, {size}) complex: {bare * 1e3:8.1f} ms")
        for label, func in variants.items():
            t = cold_best_of(args.repeat, func)
            print(f"{label:<62} {t * 1e3:8.1f} ms  ({t / bare:.2f} x bare solve)")
        whole = cold_best_of(args.repeat, lambda: railfw.run_study(cfg))
        print(
            f"{'whole study: railfw.run_study (ch5, 80 supports, 1 process)':<62} {whole * 1e3:8.1f} ms  "
            f"({whole / bare:.2f} x bare solve)"
        )
        dense = railfw.compose([*OVERRIDES, "solver.name=dense"])
        t = cold_best_of(args.repeat, lambda: railfw.run_study(dense))
        print(
            f"{'whole study, dense folded solver (ch5, 80 supports, 1 process)':<62} {t * 1e3:8.1f} ms  "
            f"({t / bare:.2f} x bare solve)"
        )
    print("whole studies, best of", args.repeat, "after a warm-up")
    studies = {
        "default study, wave, free far field, n_jobs=1": ["n_jobs=1", "solver.far_field=free"],
        "default study, wave, periodic far field, n_jobs=1": ["n_jobs=1", "solver.far_field=periodic"],
        "default study, dense, n_jobs=1": ["n_jobs=1", "solver.name=dense", "solver.far_field=free"],
    }
    for figure in ("fig2_12", "fig3_12"):
        for jobs in (1, 2):
            studies[f"thesis/{figure}, n_jobs={jobs}"] = [f"+experiment=thesis/{figure}", f"n_jobs={jobs}"]
    times = {}
    for label, overrides in studies.items():
        cfg = railfw.compose(overrides)
        railfw.run_study(cfg)
        times[label] = cold_best_of(args.repeat, lambda c=cfg: railfw.run_study(c))
        print(f"{label:<62} {times[label] * 1e3:8.1f} ms", flush=True)
    for figure in ("fig2_12", "fig3_12"):
        ratio = times[f"thesis/{figure}, n_jobs=1"] / times[f"thesis/{figure}, n_jobs=2"]
        print(f"thesis/{figure}: n_jobs=2 speed-up over n_jobs=1: {ratio:.2f}x")


if __name__ == "__main__":
    main()
