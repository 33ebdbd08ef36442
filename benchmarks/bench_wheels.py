"""Cost of wheels and of a loaded track in the wave scattering solver, single-threaded.

Run ``python3 benchmarks/bench_wheels.py [--repeat R]``. The track is the default receptance
study's (chapter 5 track, N = 200 supports at 0.6 m, excitation at mid-span, 1451 frequencies
50 ... 1500 Hz) with the study's transfer positions (the decay-rate point at 15 m and the
EN 15461 positions to 39.6 m), solved as the study solves it (only the support nearest the
excitation's port displacements). Cases:

- eight passive wheels of two wagons (bogie wheelbase 1.8 m, 3.6 m between the adjacent bogies'
  inner wheels, 12.6 m between the inner wheels of a wagon: +-1.8, +-3.6, +-16.2, +-18.0 m),
  simple wheels (600 kg, modal spring 4.39e9 N/m) on Hertz contact springs of 1.14e9 N/m,
  against the same track without wheels; periodic far field (the default) and free;
- the loaded track (``vehicle=wagon``: four 75 kN wheels, per-support preloaded pad and ballast
  stiffnesses near them, unloaded far away) against the unloaded one, and the loaded track with
  the four wheels also standing on it as passive wheels.

Times are the best of R cold calls (free-rail waves recomputed; the cases of one comparison
called in turn), in seconds; targets: wheels and
loaded track at most 1.5 times the plain track.
"""

from __future__ import annotations

import argparse
import timeit
from dataclasses import dataclass, replace

import numpy as np
from omegaconf import OmegaConf
from threadpoolctl import threadpool_limits

from railfw.api import compose
from railfw.solvers.base import Attachments, TrackProblem
from railfw.solvers.wave import WaveScatteringSolver, clear_wave_cache
from railfw.studies.receptance import ReceptanceStudy

TRAIN = np.array([-18.0, -16.2, -3.6, -1.8, 1.8, 3.6, 16.2, 18.0])  # m, two wagons' adjacent halves


@dataclass(frozen=True)
class SimpleWheels:
    """W simple wheels (mass M on modal spring K_M, eq. 6.9) on contact springs K_H: Z = 1/(alpha_W + alpha_C)."""

    count: int
    mass: float = 600.0  # kg
    modal_stiffness: float = 4.39e9  # N/m
    contact_stiffness: float = 1.14e9  # N/m

    def dynamic_stiffness(self, omega: np.ndarray) -> np.ndarray:
        alpha = 1 / self.modal_stiffness - 1 / (self.mass * omega**2) + 1 / self.contact_stiffness
        return np.broadcast_to((1 / alpha)[:, None, None, None] + 0j, (omega.size, self.count, 1, 1))


def with_wheels(problem: TrackProblem, positions: np.ndarray) -> TrackProblem:
    vectors = np.asarray(problem.rail.excitation(), dtype=float)[:, None]
    return replace(problem, attachments=Attachments(positions, vectors, SimpleWheels(positions.size)))


def best_times(runs, repeat: int) -> list[float]:
    """Best cold wall time (s) of each of ``runs``, called in turn ``repeat`` times (fair on a busy machine)."""
    times = [[] for _ in runs]
    for _ in range(repeat):
        for run, out in zip(runs, times, strict=True):
            out.extend(timeit.repeat(run, setup=clear_wave_cache, number=1, repeat=1))
    return [min(t) for t in times]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per case; the best is reported")
    args = parser.parse_args()
    study = ReceptanceStudy()
    plain = study.prepare(OmegaConf.to_container(compose(["n_jobs=1"]), resolve=True))
    loaded = study.prepare(OmegaConf.to_container(compose(["n_jobs=1", "vehicle=wagon"]), resolve=True))
    omega = 2 * np.pi * plain.frequency
    supports = np.array([int(np.argmin(np.abs(plain.problem.positions)))])
    print(f"{omega.size} frequencies, {plain.positions.size} transfer positions, N = {plain.problem.positions.size}, "
          f"best of {args.repeat}, 1 thread")

    def solve(problem: TrackProblem, far_field: str, positions: np.ndarray = plain.positions):
        solver = WaveScatteringSolver(far_field=far_field, outer_ports=False)
        return lambda: solver.solve(omega, problem, positions).port_displacement[:, supports]

    with threadpool_limits(1):
        for far_field in ("periodic", "free"):
            base, wheels = best_times([solve(plain.problem, far_field),
                                       solve(with_wheels(plain.problem, TRAIN), far_field)], args.repeat)
            print(f"  eight wheels, {far_field:8s} far field: without {base:6.3f} s  with {wheels:6.3f} s  "
                  f"ratio {wheels / base:4.2f} (target <= 1.5)")
        full_sweep = WaveScatteringSolver(far_field="periodic", uniform_fast_path=False, outer_ports=False)
        base, preloaded, both, full = best_times([
            solve(plain.problem, "periodic"),
            solve(loaded.problem, "periodic"),
            solve(with_wheels(loaded.problem, loaded.wheels.positions), "periodic"),
            lambda: full_sweep.solve(omega, loaded.problem, plain.positions),
        ], args.repeat)
        print(f"  loaded track (vehicle=wagon), periodic: unloaded {base:6.3f} s  loaded {preloaded:6.3f} s  "
              f"ratio {preloaded / base:4.2f} (target <= 1.5); without the uniform tails {full:6.3f} s")
        print(f"  loaded track with its four wheels on it:  {both:6.3f} s  ratio {both / base:4.2f}")

if __name__ == "__main__":
    main()
