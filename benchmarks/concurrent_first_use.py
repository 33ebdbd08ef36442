"""Acceptance check: several ``railfw`` processes starting at once on a fresh MLflow store.

Each trial starts ``--processes`` CLI runs (tracking on) in a new, empty runs directory at the same
moment; it succeeds when every process exits 0, the store holds one FINISHED run per process and
no ``_alembic_tmp_*`` table is left. Prints one line per trial and the total, e.g. "20 of 20 trials".

    python benchmarks/concurrent_first_use.py --trials 20 --processes 3
"""

from __future__ import annotations

import argparse
import os
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUN = ["frequency.num=10", "study.tdr=false", "n_jobs=1", "tracking.enabled=true"]


def trial(processes: int) -> tuple[bool, str]:
    with tempfile.TemporaryDirectory() as tmp:
        runs_dir = Path(tmp) / "runs"
        env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir)}
        env.pop("MLFLOW_TRACKING_URI", None)
        procs = [subprocess.Popen([sys.executable, "-m", "railfw", *RUN], env=env, cwd=tmp, text=True,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for _ in range(processes)]
        errors = [p.communicate(timeout=600)[1] for p in procs]
        codes = [p.returncode for p in procs]
        if any(codes):
            last = next(e for e, c in zip(errors, codes, strict=True) if c).strip().splitlines()
            return False, f"exit codes {codes}: {last[-1] if last else ''}"
        with sqlite3.connect(runs_dir / "mlflow.db") as con:
            leftovers = con.execute("SELECT name FROM sqlite_master WHERE name LIKE '_alembic_tmp_%'").fetchall()
            status = [s for (s,) in con.execute("SELECT status FROM runs")]
        if leftovers or status != ["FINISHED"] * processes:
            return False, f"runs {status}, leftover tables {leftovers}"
        return True, f"{processes} runs FINISHED"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--processes", type=int, default=3)
    args = parser.parse_args()
    passed = 0
    for number in range(1, args.trials + 1):
        start = time.perf_counter()
        ok, detail = trial(args.processes)
        passed += ok
        print(f"trial {number}: {'ok' if ok else 'FAILED'} ({detail}, {time.perf_counter() - start:.1f} s)", flush=True)
    print(f"{passed} of {args.trials} trials succeeded")
    return 0 if passed == args.trials else 1


if __name__ == "__main__":
    sys.exit(main())
