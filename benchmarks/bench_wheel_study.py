"""Whole receptance studies: an eight-wheel train on the rail against the same study without wheels.

Usage: ``python3 benchmarks/bench_wheel_study.py [--repeat 3] [--solver auto|wave|dense]``

Prints the best of ``--repeat`` runs (one process, one BLAS thread) of the receptance study on
the default chapter 5 track (Timoshenko rail, 200 discrete supports, 50-1500 Hz, 1451
frequencies, mid-span, no TDR), unloaded:

- without wheels (``vehicle=none``);
- with the eight passive wheels of ``vehicle=two_wagons`` (no preload, so that only the wheels
  differ), ``study.without_wheels=false``: the wheel track alone;
- the same with ``study.without_wheels=true`` (the default): the wheel track and the wheel-free
  one for the ``*_unloaded`` variables and ratios;

and the ratios to the run without wheels.
"""

from __future__ import annotations

import argparse

from threadpoolctl import threadpool_limits
from timing import best_of

import railfw

WHEELS = ("vehicle=two_wagons", "vehicle.preload=false")


def study_best_of(repeat: int, overrides: list[str]) -> float:
    """Best wall time (s) of the serial study composed from ``overrides``."""
    cfg = railfw.compose(["n_jobs=1", "study.tdr=false", *overrides])
    return best_of(repeat, lambda: railfw.run_study(cfg))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--solver", default="auto", choices=("auto", "wave", "dense"))
    args = parser.parse_args()
    solver = [f"solver.name={args.solver}"] + (["solver.far_field=free"] if args.solver == "dense" else [])
    with threadpool_limits(1):
        bare = study_best_of(args.repeat, solver)
        alone = study_best_of(args.repeat, [*solver, *WHEELS, "study.without_wheels=false"])
        both = study_best_of(args.repeat, [*solver, *WHEELS])
    print(f"solver={args.solver}: without wheels {bare:.3f} s; eight wheels {alone:.3f} s ({alone / bare:.2f}x); "
          f"eight wheels and the wheel-free track {both:.3f} s ({both / bare:.2f}x)")


if __name__ == "__main__":
    main()
