"""Time the static preload solution and a loaded vs unloaded point receptance (loaded-track issue).

Usage: ``python3 benchmarks/bench_preload.py [--repeat 5]``

Prints the best of ``--repeat`` runs, one BLAS thread, of:
- ``support_preloads`` for one 75 kN wheel (exact and equivalent linear) and four 75 kN wheels
  (bogies 1.8 m, 3.6 m apart), 81 supports, medium ballast, default domain (8 m);
- the ch. 4 track's point receptance (Timoshenko rail, 80 supports, 50-1500 Hz in 1 Hz steps,
  dense Green's function solver) unloaded, and loaded by one 75 kN wheel including the preload
  solve, and their ratio.
"""

from __future__ import annotations

import argparse

import numpy as np
from threadpoolctl import threadpool_limits
from timing import best_of

from railfw.assembly.track import support_positions
from railfw.interfaces import SupportValues
from railfw.kernels.preload_laws import SeriesFoundation, ballast_static
from railfw.kernels.static_beam import support_preloads
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.preloaded import PreloadedPadSleeperBallast
from railfw.solvers import DiscreteGreenSolver, TrackProblem

RAIL = dict(E=2.1e11, G=0.77e11, density=8000.0, area=7.69e-3, second_moment=30.55e-6,
            shear_coefficient=0.4, loss_factor=0.01)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    foundation = SeriesFoundation(ballast=ballast_static("medium"))
    zs = np.arange(-40, 41) * 0.6
    bogies = [-3.6, -1.8, 1.8, 3.6]
    cases = {
        "one wheel, exact": lambda: support_preloads([0.0], [75e3], zs, foundation),
        "one wheel, equivalent linear": lambda: support_preloads([0.0], [75e3], zs, foundation,
                                                                 method="equivalent_linear"),
        "four wheels, exact": lambda: support_preloads(bogies, [75e3] * 4, zs, foundation),
    }
    omega = 2 * np.pi * np.arange(50.0, 1501.0, 1.0)
    z = support_positions(80, 0.6, "sleeper")
    ones = np.ones(z.size)
    base = SupportValues(68.8e6 * ones, 0.25 * ones, 150.0 * ones, 151e6 * ones, 0.6 * ones, 0 * ones)
    law = PreloadedPadSleeperBallast(static_ballast="stiff")
    rail = TimoshenkoRail(RAIL)

    def receptance(loaded: bool):
        values = law.loaded_values(base, z, [0.0], [75e3], 0.6)[0] if loaded else base
        return DiscreteGreenSolver().solve(omega, TrackProblem(rail, law, values, z, "discrete", 0.6), np.zeros(0))

    with threadpool_limits(limits=1):
        for name, func in cases.items():
            print(f"{name:34s} {best_of(args.repeat, func) * 1e3:8.1f} ms")
        unloaded = best_of(args.repeat, lambda: receptance(False))
        loaded = best_of(args.repeat, lambda: receptance(True))
    print(f"{'receptance, unloaded':34s} {unloaded * 1e3:8.1f} ms")
    print(f"{'receptance, 75 kN (with preload)':34s} {loaded * 1e3:8.1f} ms   ratio {loaded / unloaded:.2f}")


if __name__ == "__main__":
    main()
