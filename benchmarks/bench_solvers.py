"""Timings of the discrete-support solvers on the chapter-5 track, single-threaded.

Run ``python3 benchmarks/bench_solvers.py [--repeat R]``. Every solver gets the same problem:
1451 frequencies (50 ... 1500 Hz, step 1 Hz), the point receptance and the transfer receptance
at 41 positions (0 ... 20 m), N supports at 0.6 m with the excitation at mid-span. Times are the
best of R runs, with BLAS/LAPACK limited to one thread (threadpoolctl), in seconds.

Also: wave against dense at N = 201 and N = 1000 (the dense solver on every 16th frequency in
chunks of its memory budget, scaled to 1451: its cost is linear in the frequency count), and the
uniform periodic fast path at N = 80, 201, 2000 (its cost should not depend on N but for filling
the (F, N, p) port displacements), and the uniform tails of a loaded-like track against the full
periodic sweep.
"""

from __future__ import annotations

import argparse
import timeit
from collections.abc import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from railfw.interfaces import SupportValues
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers.base import TrackProblem
from railfw.solvers.discrete import DiscreteGreenSolver
from railfw.solvers.wave import WaveScatteringSolver

SPACING = 0.6  # m
OMEGA = 2 * np.pi * np.arange(50.0, 1500.0 + 1e-9, 1.0)  # rad/s, 1451 frequencies
POSITIONS = np.round(np.linspace(0.0, 20.0, 41), 6)  # m
RAIL = {
    "E": 2.1e11, "G": 0.77e11, "density": 8000.0, "area": 7.69e-3, "second_moment": 30.55e-6,
    "shear_coefficient": 0.4, "loss_factor": 0.01,
}


def chapter5_track(count: int) -> TrackProblem:
    """``count`` chapter-5 supports at 0.6 m, excitation at mid-span."""
    full = lambda value: np.full(count, value, dtype=float)  # noqa: E731
    values = SupportValues(full(68.8e6), full(0.25), full(150.0), full(151e6), full(0.6), full(0.0))
    positions = (np.arange(count) - count / 2 + 0.5) * SPACING
    return TrackProblem(TimoshenkoRail(RAIL), PadSleeperBallast(), values, positions, "discrete", SPACING)


def loaded_like(track: TrackProblem) -> TrackProblem:
    """``track`` with the 12 supports nearest the excitation 1.5 to 3 times stiffer (pads and ballast)."""
    from dataclasses import replace

    centre = np.argsort(np.abs(track.positions))[:12]
    values = track.values
    pads, ballast = values.pad_stiffness.copy(), values.ballast_stiffness.copy()
    pads[centre] *= np.linspace(1.5, 3.0, 12)
    ballast[centre] *= np.linspace(3.0, 1.5, 12)
    return replace(track, values=replace(values, pad_stiffness=pads, ballast_stiffness=ballast))


def dense_full_axis(track: TrackProblem, every: int = 16) -> float:
    """Dense solver time for all 1451 frequencies, s, from every ``every``-th one in budget-sized chunks."""
    from railfw.parallel.policy import frequency_chunks

    solver = DiscreteGreenSolver()
    omega = OMEGA[::every]
    chunks = frequency_chunks(omega.size, solver.bytes_per_frequency(track, POSITIONS.size))
    start = timeit.default_timer()
    for chunk in chunks:
        solver.solve(omega[chunk], track, POSITIONS)
    return (timeit.default_timer() - start) * OMEGA.size / omega.size


def best_time(run: Callable[[], object], repeat: int) -> float:
    """Best wall time of ``repeat`` calls, s (cold: the wave solver's cache of free-rail waves cleared)."""
    from railfw.solvers.wave import clear_wave_cache

    return min(timeit.repeat(run, setup=clear_wave_cache, number=1, repeat=repeat))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per case; the best is reported")
    args = parser.parse_args()

    track80, track1000 = chapter5_track(80), chapter5_track(1000)
    rng = np.random.default_rng(0)
    size = 80
    systems = rng.standard_normal((OMEGA.size, size, size)) + 1j * rng.standard_normal((OMEGA.size, size, size))
    rhs = rng.standard_normal((OMEGA.size, size, 1)) + 0j

    cases: list[tuple[str, Callable[[], object]]] = [
        ("dense full, N=80 (DiscreteGreenSolver symmetry=off)",
         lambda: DiscreteGreenSolver(symmetry="off").solve(OMEGA, track80, POSITIONS)),
        ("dense folded, N=80 (DiscreteGreenSolver default)",
         lambda: DiscreteGreenSolver().solve(OMEGA, track80, POSITIONS)),
        ("wave, N=80, free far field", lambda: WaveScatteringSolver().solve(OMEGA, track80, POSITIONS)),
        ("wave, N=80, periodic far field",
         lambda: WaveScatteringSolver(far_field="periodic").solve(OMEGA, track80, POSITIONS)),
        ("np.linalg.solve, random (1451, 80, 80) complex", lambda: np.linalg.solve(systems, rhs)),
        ("wave, N=1000, free far field", lambda: WaveScatteringSolver().solve(OMEGA, track1000, POSITIONS)),
        ("wave, N=1000, periodic far field",
         lambda: WaveScatteringSolver(far_field="periodic").solve(OMEGA, track1000, POSITIONS)),
    ]
    print(f"{OMEGA.size} frequencies, {POSITIONS.size} transfer positions, best of {args.repeat}, 1 thread")
    with threadpool_limits(1):
        for label, run in cases:
            print(f"  {label:<55s} {best_time(run, args.repeat):8.3f} s")
        dense = DiscreteGreenSolver().solve(OMEGA, track80, POSITIONS)
        wave = WaveScatteringSolver().solve(OMEGA, track80, POSITIONS)
    error = np.max(np.abs(wave.point - dense.point) / np.abs(dense.point))
    print(f"  wave vs dense point receptance, N=80: max relative difference {error:.1e}")

    print("wave against dense (solver call, all 1451 frequencies, same process)")
    with threadpool_limits(1):
        for count in (201, 1000):
            problem = chapter5_track(count)
            wave_time = best_time(lambda p=problem: WaveScatteringSolver().solve(OMEGA, p, POSITIONS), args.repeat)
            dense_time = min(dense_full_axis(problem) for _ in range(2 if count < 1000 else 1))
            ratio = dense_time / wave_time
            print(f"  N={count:<5d} wave {wave_time:7.3f} s  dense {dense_time:8.2f} s  ratio {ratio:6.1f}x")
        print("uniform periodic fast path (solver call), cost against N")
        for count in (80, 201, 2000):
            problem = chapter5_track(count)
            fast = best_time(lambda p=problem: WaveScatteringSolver(far_field="periodic").solve(OMEGA, p, POSITIONS),
                             args.repeat)
            full = best_time(lambda p=problem: WaveScatteringSolver(far_field="periodic", uniform_fast_path=False)
                             .solve(OMEGA, p, POSITIONS), args.repeat)
            inner = best_time(lambda p=problem: WaveScatteringSolver(far_field="periodic", outer_ports=False)
                              .solve(OMEGA, p, POSITIONS), args.repeat)
            print(f"  N={count:<5d} fast path {fast:7.3f} s   without outer ports {inner:7.3f} s   "
                  f"full periodic sweep {full:7.3f} s")
        print("uniform tails (periodic): 12 stiffer supports around the excitation, uniform elsewhere")
        for count in (201, 2000):
            problem = loaded_like(chapter5_track(count))
            tails = best_time(lambda p=problem: WaveScatteringSolver(far_field="periodic").solve(OMEGA, p, POSITIONS),
                              args.repeat)
            full = best_time(lambda p=problem: WaveScatteringSolver(far_field="periodic", uniform_fast_path=False)
                             .solve(OMEGA, p, POSITIONS), args.repeat)
            print(f"  N={count:<5d} uniform tails {tails:7.3f} s   full periodic sweep {full:7.3f} s")


if __name__ == "__main__":
    main()
