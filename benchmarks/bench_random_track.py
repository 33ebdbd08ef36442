"""Time the random_track study (issue: irregular and random track): n_jobs 1 vs 2, per sample vs the uniform study.

Usage: ``OPENBLAS_NUM_THREADS=1 python3 benchmarks/bench_random_track.py [--samples 100] [--repeat 2]``

Prints the best of ``--repeat`` runs of the ``thesis/fig5_8`` preset (Timoshenko rail, N = 80,
100 samples, 50-1500 Hz at 1 Hz = 1451 frequencies, spacing [0.3, 0.9] m, ballast factor [0, 2],
free far field) with ``n_jobs`` 1 and 2, their speed-up, the time per sample, and the receptance
study of the uniform track with the same N, grid and far field (``thesis/ch5_uniform``
with N = 80 and no TDR), solved serially, for comparison. Each run includes its setup (free waves).
"""

from __future__ import annotations

import argparse
import os

from timing import best_of

import railfw


def study_best_of(repeat: int, overrides: list[str]) -> float:
    """Best wall time (s) of the study composed from ``overrides``."""
    cfg = railfw.compose(overrides)
    return best_of(repeat, lambda: railfw.run_study(cfg))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    preset = ["+experiment=thesis/fig5_8", f"study.samples={args.samples}", "progress=false"]
    serial = study_best_of(args.repeat, [*preset, "n_jobs=1"])
    parallel = study_best_of(args.repeat, [*preset, "n_jobs=2"])
    uniform = study_best_of(args.repeat, ["+experiment=thesis/ch5_uniform", "track.num_supports=80", "study.tdr=false",
                                    "study.positions=[]", "n_jobs=1", "progress=false"])
    print(f"cores: {os.cpu_count()}; {args.samples} samples x 1451 frequencies, N = 80, Timoshenko rail")
    print(f"n_jobs=1: {serial:.2f} s ({1e3 * serial / args.samples:.1f} ms per sample)")
    print(f"n_jobs=2: {parallel:.2f} s, speed-up {serial / parallel:.2f}")
    print(f"uniform receptance study (same N, grid, far field), serial: {uniform:.3f} s; "
          f"per random sample / uniform study: {serial / args.samples / uniform:.2f}")


if __name__ == "__main__":
    main()
