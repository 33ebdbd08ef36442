"""Scaling of the default receptance study with the number of supports N (issue "Hardening" item 8).

Usage: ``python3 benchmarks/bench_scaling.py [--repeat 3] [--sizes 200 2000 20000] [--jobs 1]``

The default study (chapter 5 track, 1451 frequencies, EN 15461 TDR, mid-span excitation) for
each N, with the free far field (the finite layout, wave scattering solver) and with the
periodic far field (uniform track: the N-independent fast path). Each case runs in its own
subprocess, so its peak resident memory (``resource.getrusage`` maxrss, which includes the
~0.2 GB of imported libraries) is its own; the tracemalloc peak of one further run counts the
study's Python/numpy allocations only. Times are the best of ``--repeat`` in-process runs after
one warm-up run, wall clock, seconds.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time


def _case(size: int, far_field: str, repeat: int, jobs: int) -> dict[str, float]:
    import resource
    import tracemalloc

    import railfw
    from railfw.solvers.wave import clear_wave_cache

    cfg = railfw.compose([f"track.num_supports={size}", f"solver.far_field={far_field}", f"n_jobs={jobs}"])
    railfw.run_study(cfg)  # warm-up (imports, workers)
    times = []
    for _ in range(repeat):
        clear_wave_cache()
        start = time.perf_counter()
        railfw.run_study(cfg)
        times.append(time.perf_counter() - start)
    maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**10  # KiB -> MiB (Linux)
    clear_wave_cache()
    tracemalloc.start()
    railfw.run_study(cfg)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"seconds": min(times), "maxrss_mib": maxrss, "traced_peak_mib": peak / 2**20}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[200, 2000, 20000])
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--case", nargs=2, metavar=("N", "FAR_FIELD"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.case:
        print(json.dumps(_case(int(args.case[0]), args.case[1], args.repeat, args.jobs)))
        return
    print(f"default study, 1451 frequencies, n_jobs={args.jobs}, best of {args.repeat}; one subprocess per case")
    ratio = f"vs N={args.sizes[0]}"
    print(f"{'N':>7} {'far field':<9} {'time s':>8} {ratio:>9} {'maxrss MiB':>11} {'traced MiB':>11}")
    first: dict[str, float] = {}
    for far_field in ("free", "periodic"):
        for size in args.sizes:
            command = [sys.executable, __file__, "--case", str(size), far_field, "--repeat", str(args.repeat),
                       "--jobs", str(args.jobs)]
            done = subprocess.run(command, capture_output=True, text=True, check=True)
            result = json.loads(done.stdout.strip().splitlines()[-1])
            first.setdefault(far_field, result["seconds"])
            print(f"{size:>7} {far_field:<9} {result['seconds']:8.3f} {result['seconds'] / first[far_field]:8.2f}x "
                  f"{result['maxrss_mib']:11.0f} {result['traced_peak_mib']:11.0f}", flush=True)


if __name__ == "__main__":
    main()
