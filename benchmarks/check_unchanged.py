"""Results unchanged: every thesis preset on a coarse grid, by the code of a base commit and by the working tree.

Run from the checkout (git needed for the base commit)::

    python benchmarks/check_unchanged.py                   # base e7f3f0e, all conf/experiment/thesis/*.yaml
    python benchmarks/check_unchanged.py --base HEAD --only fig2_12 fig8_9 --verbose
    python benchmarks/check_unchanged.py --against HEAD     # two commits (both exported), not the working tree
    python benchmarks/check_unchanged.py --only fig7_6 --override solver.name=wave   # narrow a difference down

Each preset (``+experiment=thesis/<name>``) runs as ``railfw.run_study(railfw.compose([...]))`` with
:data:`COARSE` overrides (a few frequencies, few random samples, ``n_jobs=1``); a multirun preset
(``hydra.sweeper.params`` in its file) runs once per value of its sweep instead (a simple comma
list). The base commit is exported with ``git archive`` into a temporary folder; the children run
with ``PYTHONPATH`` naming only that export (or the working tree) and a generated
``railfw-<version>.dist-info`` holding the entry points of *that* tree's ``pyproject.toml``, so
``importlib.metadata`` finds them before the installed railfw's (whose entry points name the
working tree's module paths); each child checks that it imports the railfw it was given.
At most ``--jobs`` (2) children run at once, each preset of a batch in turn, BLAS on one thread.

Compared: every data variable and coordinate of each Dataset present in both. The difference of two
arrays is max |a - b| / max(|a|, |b|) over their entries (complex values by modulus; two exact zeros
or equal infinities differ by 0; NaN must stand at the same places in both). Printed: a table of
preset, variables compared, max relative difference (and its variable), status; below it every
variable above the tolerance (``--verbose``: every variable). Status: ``ok``; ``DIFF`` (a variable
above ``--tolerance``, 1e-12); ``MISMATCH`` (a variable, its dims or shape, or its NaN places on
one side only); ``ERROR`` (a run failed: its last line); ``new`` (the preset is not at the base:
not compared). Exit status 1 for any DIFF, MISMATCH or ERROR, 2 for bad arguments (an unknown
preset or commit), else 0. About a minute for all presets on two cores.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import io
import json
import os
import pickle
import subprocess
import sys
import tarfile
import tempfile
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import NoReturn

ROOT = Path(__file__).resolve().parents[1]
THESIS = ROOT / "conf" / "experiment" / "thesis"
BASE = "e7f3f0e"
TOLERANCE = 1e-12
#: the coarse grid: applied to every preset (keys that every thesis preset's study reads or ignores)
COARSE = ["frequency.num=8", "n_jobs=1", "progress=false"]
#: extra coarse settings by the study a preset selects (keys only that study has; added in the child)
COARSE_BY_STUDY = {"random_track": ["study.samples=3"]}
#: presets per child process
BATCH = 8
ONE_THREAD = {name: "1" for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


@dataclass
class Case:
    """One run: the label printed and the overrides composed."""

    label: str
    overrides: list[str]


@dataclass
class Outcome:
    """The comparison of one case."""

    case: Case
    variables: dict[str, float] = field(default_factory=dict)  # name -> max relative difference
    problems: list[str] = field(default_factory=list)  # missing variables, shapes, NaN positions, errors
    status: str = "ok"


# --------------------------------------------------------------------------------------------------
# cases
# --------------------------------------------------------------------------------------------------


def _bad(message: str) -> NoReturn:
    """Bad input: one line, exit status 2."""
    print(f"check_unchanged: {message}", file=sys.stderr)
    raise SystemExit(2)


def _sweep(preset: Path) -> list[list[str]]:
    """The overrides of each job of a multirun preset (``hydra.sweeper.params``), or ``[[]]``."""
    import yaml

    params = ((yaml.safe_load(preset.read_text()) or {}).get("hydra") or {}).get("sweeper", {}).get("params") or {}
    jobs: list[list[str]] = [[]]
    for key, values in params.items():
        choices = [v.strip() for v in str(values).split(",")]
        if any(not c or any(ch in c for ch in "[]{}()'\"") for c in choices):
            _bad(f"{preset.name}: sweep {key}={values} is not a simple comma list")
        jobs = [[*job, f"{key}={c}"] for job in jobs for c in choices]
    return jobs


def _preset(case: Case) -> str:
    return case.overrides[0].removeprefix("+experiment=thesis/")


def cases(names: list[str] | None) -> list[Case]:
    """The cases of the thesis presets ``names`` (all of them for None), in name order."""
    presets = sorted(THESIS.glob("*.yaml"))
    if names:
        known = {p.stem: p for p in presets}
        unknown = [n for n in names if n not in known]
        if unknown:
            _bad(f"no thesis preset {', '.join(unknown)}; presets: {', '.join(sorted(known))}")
        presets = [known[n] for n in names]
    found = []
    for preset in presets:
        for job in _sweep(preset):
            label = preset.stem + (f" [{' '.join(job)}]" if job else "")
            found.append(Case(label, [f"+experiment=thesis/{preset.stem}", *COARSE, *job]))
    return found


# --------------------------------------------------------------------------------------------------
# the trees: export, metadata
# --------------------------------------------------------------------------------------------------


def export(commit: str, folder: Path) -> Path:
    """``git archive`` of ``commit`` unpacked into ``folder``."""
    try:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit], capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as exc:
        detail = getattr(exc, "stderr", b"") or b""
        text = detail.decode(errors="replace").strip().splitlines()
        _bad(f"cannot export commit {commit!r}: {text[0] if text else exc}")
    folder.mkdir(parents=True)
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    return folder


def write_metadata(tree: Path, folder: Path) -> Path:
    """A ``railfw-<version>.dist-info`` in ``folder`` with the name, version and entry points of
    ``tree``'s ``pyproject.toml`` (what an install of that tree would have written)."""
    project = tomllib.loads((tree / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    info = folder / f"{project['name']}-{project['version']}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n")
    groups = {**{"console_scripts": project.get("scripts", {})}, **project.get("entry-points", {})}
    text = "".join(f"[{group}]\n" + "".join(f"{name} = {value}\n" for name, value in points.items()) + "\n"
                   for group, points in groups.items() if points)
    (info / "entry_points.txt").write_text(text)
    return folder


# --------------------------------------------------------------------------------------------------
# child: run a batch of cases, save plain arrays
# --------------------------------------------------------------------------------------------------


def _plain(ds) -> dict[str, dict]:
    """Every data variable and coordinate as {name: {"dims", "values"}} (numpy only)."""
    import numpy as np

    found = {}
    for name, var in [*ds.data_vars.items(), *ds.coords.items()]:
        found[str(name)] = {"dims": tuple(map(str, var.dims)), "values": np.asarray(var.values)}
    return found


def child(spec: Path, out: Path) -> None:
    """Run the cases of ``spec`` (JSON: list of overrides lists) with the railfw on PYTHONPATH."""
    import logging
    import traceback
    import warnings

    logging.disable(logging.WARNING)
    warnings.simplefilter("ignore")
    import railfw

    expected = Path(os.environ["CHECK_UNCHANGED_TREE"]).resolve()
    if not Path(railfw.__file__).resolve().is_relative_to(expected):
        raise SystemExit(f"check_unchanged: imported {railfw.__file__}, not the railfw of {expected}")
    from importlib.metadata import distribution

    meta = Path(os.environ["CHECK_UNCHANGED_META"]).resolve()
    located = Path(str(distribution("railfw").locate_file(""))).resolve()
    if located != meta:
        raise SystemExit(f"check_unchanged: railfw's metadata read from {located}, not {meta}")
    from threadpoolctl import threadpool_limits

    results = []
    for overrides in json.loads(spec.read_text()):
        try:
            cfg = railfw.compose(overrides)
            extra = COARSE_BY_STUDY.get(str(cfg.study.name), [])
            with threadpool_limits(limits=1):
                ds = railfw.run_study(railfw.compose([*overrides, *extra]) if extra else cfg)
            results.append({"ok": _plain(ds)})
        except BaseException as exc:  # noqa: BLE001 - reported per case, the batch goes on
            if isinstance(exc, KeyboardInterrupt):
                raise
            last = traceback.format_exception_only(type(exc), exc)[-1].strip()
            results.append({"error": last.splitlines()[0][:300]})
    with out.open("wb") as f:
        pickle.dump(results, f)


def _run_batch(side: str, tree: Path, meta: Path, batch: list[Case], folder: Path, index: int) -> list[dict]:
    spec = folder / f"{side}-{index}.json"
    out = spec.with_suffix(".pkl")
    spec.write_text(json.dumps([c.overrides for c in batch]))
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("RAILFW_", "PYTHON")) and k != "MLFLOW_TRACKING_URI"}
    env.update(ONE_THREAD, PYTHONPATH=os.pathsep.join([str(meta), str(tree)]), MPLBACKEND="Agg",
               CHECK_UNCHANGED_TREE=str(tree / "railfw"), CHECK_UNCHANGED_META=str(meta))
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", str(spec), str(out)],
                          cwd=folder, env=env, capture_output=True, text=True, check=False)
    if proc.returncode != 0 or not out.is_file():
        tail = (proc.stderr.strip().splitlines() or ["(no output)"])[-1][:300]
        return [{"error": f"{side} process failed ({proc.returncode}): {tail}"} for _ in batch]
    with out.open("rb") as f:
        return pickle.load(f)


# --------------------------------------------------------------------------------------------------
# comparison
# --------------------------------------------------------------------------------------------------


def relative_difference(a, b, measure: str = "entry") -> tuple[float, str]:
    """The relative difference of two arrays and a problem ('' if none): shapes, NaN places,
    non-numeric values that differ (then the difference is inf).

    ``measure``: ``entry``, max over the entries of |a - b| / max(|a|, |b|) (every entry to the
    tolerance, the strictest); ``variable``, max |a - b| / max |a| over the whole variable (the
    difference against the variable's scale: a transfer receptance 200 dB below the point
    receptance may differ in its last digits by summation order without counting).
    """
    import numpy as np

    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return float("inf"), f"shape {a.shape} vs {b.shape}"
    if a.size == 0:
        return 0.0, ""
    numeric = all(np.issubdtype(x.dtype, np.number) or x.dtype == bool for x in (a, b))
    if not numeric:
        same = a.dtype.kind == b.dtype.kind and bool(np.all(a == b))
        return (0.0, "") if same else (float("inf"), "values differ (not numeric)")
    a = a.astype(complex if np.iscomplexobj(a) or np.iscomplexobj(b) else float)
    b = b.astype(a.dtype)
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if np.any(nan_a != nan_b):
        return float("inf"), f"NaN at {int(np.sum(nan_a != nan_b))} places of one side only"
    a, b = a[~nan_a], b[~nan_a]
    equal = a == b  # exact: zeros, equal infinities
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        scale = np.maximum(np.abs(a), np.abs(b))
        rel = np.where(equal, 0.0, np.abs(a - b) / scale)
    rel = np.where(np.isnan(rel), np.inf, rel)  # an infinity against a finite value
    if measure == "variable" and rel.size and np.all(np.isfinite(scale)):
        top = float(scale.max())
        return (float(np.abs(a - b).max()) / top if top > 0 else 0.0), ""
    return (float(rel.max()) if rel.size else 0.0), ""


def compare(case: Case, base: dict, now: dict, tolerance: float, measure: str = "entry") -> Outcome:
    outcome = Outcome(case)
    if "error" in base or "error" in now:
        outcome.status = "ERROR"
        outcome.problems += [f"{side}: {r['error']}" for side, r in (("base", base), ("now", now)) if "error" in r]
        return outcome
    old, new = base["ok"], now["ok"]
    for name in sorted(set(old) - set(new)):
        outcome.problems.append(f"{name}: only at the base")
    for name in sorted(set(new) - set(old)):
        outcome.problems.append(f"{name}: only now")
    for name in sorted(set(old) & set(new)):
        if old[name]["dims"] != new[name]["dims"]:
            outcome.variables[name] = float("inf")
            outcome.problems.append(f"{name}: dims {old[name]['dims']} vs {new[name]['dims']}")
            continue
        diff, problem = relative_difference(old[name]["values"], new[name]["values"], measure)
        outcome.variables[name] = diff
        if problem:
            outcome.problems.append(f"{name}: {problem}")
    if outcome.problems:
        outcome.status = "MISMATCH"
    if any(d > tolerance for d in outcome.variables.values()):
        outcome.status = "DIFF"
    return outcome


def report(outcomes: list[Outcome], tolerance: float, verbose: bool, base: str, now: str,
           measure: str = "entry") -> None:
    width = max([6, *(len(o.case.label) for o in outcomes)])
    print(f"base {base} against {now}; tolerance {tolerance:g} relative (to each {measure})")
    print(f"{'preset':<{width}}  {'vars':>4}  {'max rel diff':>12}  {'worst variable':<28}  status")
    for o in outcomes:
        worst = max(o.variables, key=o.variables.get) if o.variables else ""
        value = f"{o.variables[worst]:12.3e}" if worst else f"{'-':>12}"
        print(f"{o.case.label:<{width}}  {len(o.variables):>4}  {value}  {worst:<28}  {o.status}")
    lines = []
    for o in outcomes:
        shown = [(n, d) for n, d in sorted(o.variables.items()) if verbose or d > tolerance]
        if shown or o.problems:
            lines.append(f"{o.case.label}:")
            lines += [f"    {n:<34} {d:.3e}" for n, d in shown]
            lines += [f"    ! {p}" for p in o.problems]
    if lines:
        print("\nvariables" + (":" if verbose else " above the tolerance, and problems:"))
        print("\n".join(lines))
    bad = [o for o in outcomes if o.status not in ("ok", "new")]
    new = sum(o.status == "new" for o in outcomes)
    print(f"\n{len(outcomes) - len(bad) - new} of {len(outcomes)} cases unchanged"
          + (f", {new} new since the base (not compared)" if new else "")
          + (f"; {len(bad)} not: {', '.join(o.case.label for o in bad)}" if bad else ""))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--base", default=BASE, help=f"base commit (default {BASE})")
    parser.add_argument("--against", metavar="COMMIT",
                        help="compare with this commit (exported too) instead of the working tree")
    parser.add_argument("--only", nargs="+", metavar="PRESET", help="thesis presets by name (fig2_12 ...)")
    parser.add_argument("--override", nargs="+", default=[], metavar="KEY=VALUE",
                        help="more overrides for every case (e.g. solver.symmetry=off)")
    parser.add_argument("--tolerance", type=float, default=TOLERANCE, help=f"relative (default {TOLERANCE:g})")
    parser.add_argument("--measure", choices=("entry", "variable"), default="entry",
                        help="relative to each entry (default, strictest) or to the variable's largest magnitude")
    parser.add_argument("--jobs", type=int, default=2, choices=(1, 2), help="child processes at once (default 2)")
    parser.add_argument("--verbose", action="store_true", help="list every variable's difference")
    parser.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        child(Path(args.child[0]), Path(args.child[1]))
        return 0
    if not args.tolerance >= 0:
        parser.error("--tolerance must be >= 0")
    selected = cases(args.only)
    for case in selected:
        case.overrides += args.override
    with tempfile.TemporaryDirectory(prefix="check_unchanged-") as tmp:
        folder = Path(tmp)
        base_tree = export(args.base, folder / "base")
        now_tree = export(args.against, folder / "now") if args.against else ROOT
        trees = {"base": (base_tree, write_metadata(base_tree, folder / "base-meta")),
                 "now": (now_tree, write_metadata(now_tree, folder / "now-meta"))}
        at_base = [c for c in selected if (base_tree / THESIS.relative_to(ROOT) / f"{_preset(c)}.yaml").is_file()]
        new_presets = [c for c in selected if c not in at_base]
        selected = at_base
        batches = [selected[i:i + BATCH] for i in range(0, len(selected), BATCH)]
        results: dict[str, list[dict]] = {"base": [{}] * len(selected), "now": [{}] * len(selected)}
        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = {pool.submit(_run_batch, side, tree, meta, batch, folder, i): (side, i)
                       for i, batch in enumerate(batches) for side, (tree, meta) in trees.items()}
            for future in concurrent.futures.as_completed(futures):
                side, i = futures[future]
                results[side][i * BATCH:i * BATCH + len(batches[i])] = future.result()
                print(f"  {side}: batch {i + 1} of {len(batches)} done", file=sys.stderr, flush=True)
    outcomes = [compare(c, b, n, args.tolerance, args.measure)
                for c, b, n in zip(selected, results["base"], results["now"], strict=True)]
    outcomes += [Outcome(c, problems=[f"no conf/experiment/thesis/{_preset(c)}.yaml at {args.base}"], status="new")
                 for c in new_presets]
    outcomes.sort(key=lambda o: o.case.label)
    report(outcomes, args.tolerance, args.verbose, args.base, args.against or "the working tree", args.measure)
    return 0 if all(o.status in ("ok", "new") for o in outcomes) else 1


if __name__ == "__main__":
    sys.exit(main())
