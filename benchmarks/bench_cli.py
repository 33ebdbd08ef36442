"""Wall time of the whole command line: ``railfw frequency.num=10 study.tdr=false``.

Usage: ``python3 benchmarks/bench_cli.py [--repeat 3] [--root DIR] [--args ...]``

Three cases, interleaved in each round so that a busy machine slows all of them alike: a fresh
embedded MLflow store (a new runs directory each time: creating and migrating the store is
included), an existing store (made by one warm-up run), and ``tracking.enabled=false``. Each run
is a new ``python -m railfw`` process in a scratch directory, one BLAS thread; the time is its
wall clock from start to exit. Prints the best, the worst and the median of ``--repeat`` runs per
case, the CPU time of the process and its helpers (median; less sensitive to other work than
the wall time), and the load average before and after (other work inflates every number).
``--root`` runs another checkout of railfw (e.g. an export of an older commit) for a baseline.
The checkout's bytecode is written first (:func:`compile_checkout`).
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = ("fresh store", "existing store", "untracked")


def compile_checkout(root: Path) -> None:
    """Write the bytecode of ``root``'s railfw and plugin, as a user's first command does, also
    where ``PYTHONDONTWRITEBYTECODE`` is set (then every command would compile them again,
    0.15-0.3 s: docs/operations.md, "Start-up time of the CLI")."""
    import compileall

    for folder in (root / "railfw", root / "plugins" / "railfw-euler-bernoulli" / "src"):
        if folder.is_dir():
            compileall.compile_dir(folder, quiet=1)


def _run(root: Path, args: list[str], runs_dir: Path, cwd: Path) -> tuple[float, float]:
    plugin = root / "plugins" / "railfw-euler-bernoulli" / "src"
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), "OPENBLAS_NUM_THREADS": "1",
           "PYTHONPATH": os.pathsep.join([str(root), str(plugin)])}
    env.pop("MLFLOW_TRACKING_URI", None)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          check=False)
    elapsed = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"railfw {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    return elapsed, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--root", type=Path, default=ROOT, help="railfw checkout to run (default: this one)")
    parser.add_argument("--args", nargs="*", default=["frequency.num=10", "study.tdr=false"])
    opts = parser.parse_args()
    root = opts.root.resolve()
    times: dict[str, list[float]] = {case: [] for case in CASES}
    cpu: dict[str, list[float]] = {case: [] for case in CASES}
    with tempfile.TemporaryDirectory(prefix="bench_cli_") as scratch:
        work = Path(scratch)
        existing = work / "existing"
        load_before = os.getloadavg()
        compile_checkout(root)
        _run(root, opts.args, existing, work)  # warm-up: creates the existing store, fills the OS file cache
        for round_ in range(opts.repeat):
            fresh = work / f"fresh{round_}"
            runs = {"fresh store": (opts.args, fresh), "existing store": (opts.args, existing),
                    "untracked": ([*opts.args, "tracking.enabled=false"], work / "untracked")}
            for case, (args, runs_dir) in runs.items():
                wall, used = _run(root, args, runs_dir, work)
                times[case].append(wall)
                cpu[case].append(used)
            shutil.rmtree(fresh)
        load_after = os.getloadavg()
    print(f"railfw {' '.join(opts.args)} ({root}), wall time of the whole command, {opts.repeat} runs per case")
    print(f"load average before / after: {load_before[0]:.2f} / {load_after[0]:.2f} ({os.cpu_count()} cores)")
    print(f"{'case':<16} {'best s':>7} {'median s':>9} {'worst s':>8} {'CPU s (median)':>15}")
    for case, values in times.items():
        print(f"{case:<16} {min(values):7.2f} {statistics.median(values):9.2f} {max(values):8.2f} "
              f"{statistics.median(cpu[case]):15.2f}")


if __name__ == "__main__":
    main()
