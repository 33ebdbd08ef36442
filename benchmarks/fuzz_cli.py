"""Fuzz the command line: 1000 drawn ``railfw`` command lines, every failure listed with its input.

The command lines (tests/config/test_fuzz_config.py, :func:`command_lines`) cover every study, bad
values, huge integers, ``@package`` overrides, ``null`` and deleted config groups, thesis presets
and files of every kind (valid, NaN, binary, empty, ``/dev/zero``, a FIFO, a directory, a 64 GB
sparse file, missing, a symlink loop). Each must end in a one-line refusal or a result without NaN
or inf: anything else -- a traceback, a hang (``--timeout``), a runaway read (``--memory-gb``), a
multi-line message, a non-finite or active result -- is a finding. The suite runs the same check
with ``RAILFW_FUZZ_CLI_EXAMPLES`` examples (default 40).

    python benchmarks/fuzz_cli.py                      # 1000 command lines, in-process (minutes)
    python benchmarks/fuzz_cli.py --examples 200 --seed 1
    python benchmarks/fuzz_cli.py --subprocess --examples 30   # the real `python -m railfw`, ~2 s each

In-process, each command line goes through the command line's own steps (screen, compose, resolve,
prepare, compute, summary, save; no tracking, no plot); ``--subprocess`` runs ``python -m railfw``
(tracking off) and also checks its exit status (0 or 2), its stderr (one line for 2, no traceback)
and the saved ``result.nc``. Exit status: 0 when nothing was found, 1 otherwise.
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _fuzz_module():
    """tests/config/test_fuzz_config.py as a module (its strategies and checks)."""
    path = ROOT / "tests" / "config" / "test_fuzz_config.py"
    spec = importlib.util.spec_from_file_location("railfw_fuzz_config", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def _subprocess_runner(fuzz, memory: int):
    """Run ``python -m railfw argv`` in a scratch runs directory; the outcome as in-process, or a Finding."""

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    def run(argv: list[str], workdir: Path, timeout_s: float) -> str:
        from railfw.results.netcdf import open_result

        with tempfile.TemporaryDirectory(dir=workdir) as tmp:
            env = {**os.environ, "RAILFW_RUNS_DIR": str(Path(tmp) / "runs")}
            env.pop("MLFLOW_TRACKING_URI", None)
            try:
                proc = subprocess.run([sys.executable, "-m", "railfw", *argv], cwd=tmp, env=env, text=True,
                                      capture_output=True, timeout=timeout_s, preexec_fn=limit, check=False)
            except subprocess.TimeoutExpired:
                raise AssertionError(fuzz.Finding(argv, "hang", f"no exit within {timeout_s:g} s")) from None
            errors = [line for line in proc.stderr.splitlines() if line.strip() and "][INFO]" not in line
                      and "][WARNING]" not in line]
            for word in ("Traceback", "Exception ignored", "Segmentation fault", "Logging error"):
                if word in proc.stderr:
                    raise AssertionError(fuzz.Finding(argv, "traceback", f"exit {proc.returncode}: {word}",
                                                      proc.stderr.splitlines()[-6:]))
            if proc.returncode == 2:
                if len(errors) != 1 or not errors[0].startswith("railfw: error: "):
                    raise AssertionError(fuzz.Finding(argv, "multi-line", f"{len(errors)} lines", errors[:6]))
                return f"refused: {errors[0][len('railfw: error: '):].split('=')[0][:60]}"
            if proc.returncode != 0:
                raise AssertionError(fuzz.Finding(argv, "traceback", f"exit status {proc.returncode}",
                                                  proc.stderr.splitlines()[-6:]))
            results = list(Path(tmp, "runs").glob("*/*/result.nc"))
            if len(results) != 1:
                raise AssertionError(fuzz.Finding(argv, "traceback", f"exit 0 but {len(results)} result files"))
            ds = open_result(results[0])
            try:
                fuzz._check_result(ds)
            except AssertionError as exc:
                raise AssertionError(fuzz.Finding(argv, "non-finite", str(exc))) from None
            return f"computed: {ds.attrs.get('study')}"

    return run


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=None, help="a reproducible draw (default: random)")
    parser.add_argument("--timeout", type=float, default=None, help="seconds per command line (default: "
                        "RAILFW_FUZZ_TIMEOUT_S or 20 in-process, 120 with --subprocess)")
    parser.add_argument("--memory-gb", type=float, default=4.0, help="new address space per command line")
    parser.add_argument("--subprocess", action="store_true", help="run `python -m railfw` for each")
    parser.add_argument("--quiet", action="store_true", help="no line per command line")
    args = parser.parse_args(argv)
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    fuzz = _fuzz_module()
    timeout = args.timeout or (120.0 if args.subprocess else fuzz.TIMEOUT_S)
    outcomes: collections.Counter[str] = collections.Counter()
    started = time.monotonic()

    def progress(command: list[str], outcome: str) -> None:
        outcomes[outcome] += 1
        if not args.quiet:
            done = sum(outcomes.values())
            print(f"{done:5d} {time.monotonic() - started:7.1f}s {outcome[:50]:<50} "
                  f"{' '.join(fuzz._short(a) for a in command[3:])[:160]}", flush=True)

    with tempfile.TemporaryDirectory() as tmp:
        files = fuzz.make_fuzz_files(Path(tmp) / "files")
        runner = None
        if args.subprocess:
            base = int(Path("/proc/self/statm").read_text().split()[0]) * resource.getpagesize()
            runner = _subprocess_runner(fuzz, base + int(args.memory_gb * 2**30))
        else:
            fuzz.MEMORY_HEADROOM = int(args.memory_gb * 2**30)
        findings = fuzz.fuzz_command_lines(args.examples, files, Path(tmp), seed=args.seed, timeout_s=timeout,
                                           on_example=progress, runner=runner)
    elapsed = time.monotonic() - started
    kinds = collections.Counter(o.split(":")[0] for o in outcomes.elements())
    print(f"\n{sum(outcomes.values())} command lines in {elapsed:.0f} s: "
          + ", ".join(f"{n} {k}" for k, n in kinds.most_common()))
    groups: dict[tuple[str, str], list] = collections.defaultdict(list)
    for found in findings:
        groups[found.what, found.detail.split(":")[0] + ":" + found.detail.split(":")[1][:80]
               if ":" in found.detail else found.detail[:80]].append(found)
    for (what, detail), items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        print(f"\n{len(items)} x {what}: {detail}")
        for found in items[:3]:
            print(f"  {found.detail[:300]}")
            print(f"    railfw {' '.join(fuzz._short(a) for a in found.argv)}")
            for line in found.trace[-3:]:
                print("    | " + line.rstrip().replace("\n", "\n    | ")[:400])
    if not findings:
        print("no findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
