"""``railfw-gallery``: every thesis preset run, its figure beside the thesis's stated values, one HTML page.

    railfw-gallery [--quick] [--only fig2_12,fig4_11] [--jobs 2] [--mlflow-ui http://127.0.0.1:5000]

Each ``+experiment=thesis/<name>`` preset runs as the command line runs it (``python -m railfw``, its
own process with ``n_jobs=1``, tracked in MLflow as usual), ``--jobs`` of them at a time; a preset
with sweeper params (``hydra.sweeper.params``) runs as its multirun and its cases are overlaid in
one figure (:mod:`railfw.results.plots.cases`). ``--quick`` coarsens the grids
(:func:`quick_overrides`). The page, ``<runs_dir>/gallery/index.html`` (``paths.runs_dir``, or
``RAILFW_RUNS_DIR``), shows per preset its figure, the thesis's and railfw's stated values
(``railfw/app/gallery_values.json``, from docs/validation.md) with the difference and this run's
metric, and links to its MLflow runs. Exit status 0, 1 if any preset failed (shown as failed on the
page), 2 for bad arguments.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["GalleryError", "preset_names", "Preset", "Outcome", "QUICK_NUM", "QUICK_SAMPLES", "discover",
           "quick_overrides", "case_label", "sweep_cases", "run_gallery", "exit_status", "main"]

#: ``--quick``: at most this many frequencies per preset
QUICK_NUM = 160
#: ``--quick``: at most this many random tracks per random_track preset
QUICK_SAMPLES = 6
#: the folder under the runs directory that holds the gallery
GALLERY_DIR = "gallery"
#: one run line of the command line's log: ``MLflow run <id> (<name>) in <uri>``
_RUN_LINE = re.compile(r"MLflow run ([0-9a-f]{32}) \((.*?)\) in (\S+)")


@dataclass(frozen=True)
class Preset:
    """One thesis preset: its ``name``, first comment line, study, frequency count, random-track samples and
    sweep (key -> comma list; empty: a single run)."""

    name: str
    caption: str
    study: str
    num: int
    samples: int | None
    sweep: dict[str, str] = field(default_factory=dict)


@dataclass
class Outcome:
    """What running a preset gave: status, seconds, the job folders with a result, MLflow runs, the log."""

    preset: Preset
    ok: bool = False
    seconds: float = 0.0
    jobs: list[Path] = field(default_factory=list)
    runs: list[dict[str, Any]] = field(default_factory=list)
    log: Path | None = None
    error: str = ""
    figure: Path | None = None


def _caption(path: Path) -> str:
    """The first sentence of the preset's leading comment (what thesis figure it is)."""
    words = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        text = line.lstrip("#").strip()
        if not text.startswith("@package"):
            words.append(text)
    text = " ".join(words)
    end = re.search(r"[a-z0-9)](?<!Fig)(?<!Figs)(?<!sec)(?<!eq)(?<!App)\.(\s+[A-Z(]|$)", text)
    text = text[: end.start() + 2] if end else text
    return (text[:297] + "...") if len(text) > 300 else text or path.stem


class GalleryError(ValueError):
    """Bad arguments of the gallery (one line, exit status 2)."""


def preset_names() -> list[str]:
    """The names of the thesis presets, ``conf/experiment/thesis/*.yaml``."""
    from railfw.api import CONFIG_DIR

    return sorted(p.stem for p in (Path(CONFIG_DIR) / "experiment" / "thesis").glob("*.yaml"))


def discover(only: Sequence[str] = ()) -> list[Preset]:
    """The thesis presets (``conf/experiment/thesis/*.yaml``), composed once each; ``only``: these names
    (an unknown one raises :class:`GalleryError` naming it)."""
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from railfw.api import CONFIG_DIR
    from railfw.config.location import register_search_path

    folder = Path(CONFIG_DIR) / "experiment" / "thesis"
    names = preset_names()
    unknown = [n for n in only if n not in names]
    if unknown:
        raise GalleryError(f"--only: no thesis preset {', '.join(unknown)} (conf/experiment/thesis has {len(names)}: "
                           f"{', '.join(names[:6])}, ...)")
    register_search_path()
    presets = []
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3", job_name="railfw"):
        for name in (n for n in names if not only or n in only):
            cfg = compose(config_name="config", overrides=[f"+experiment=thesis/{name}"], return_hydra_config=True)
            node = cfg.hydra.sweeper.get("params")
            params = OmegaConf.to_container(node, resolve=False) if node else {}
            study = str(cfg.study.name)
            samples = int(cfg.study.samples) if study == "random_track" else None
            presets.append(Preset(name, _caption(folder / f"{name}.yaml"), study, int(cfg.frequency.num), samples,
                                  {str(k): str(v) for k, v in params.items()}))
    return presets


def quick_overrides(preset: Preset) -> list[str]:
    """``--quick``: at most :data:`QUICK_NUM` frequencies and :data:`QUICK_SAMPLES` random tracks."""
    extra = [f"frequency.num={min(preset.num, QUICK_NUM)}"]
    if preset.samples is not None:
        extra.append(f"study.samples={min(preset.samples, QUICK_SAMPLES)}")
    return extra


def _command(preset: Preset, folder: Path, runs_dir: Path, quick: bool) -> list[str]:
    cmd = [sys.executable, "-m", "railfw"]
    if preset.sweep:
        cmd += ["-m", f"hydra.sweep.dir={folder / 'sweep'}", "hydra.sweep.subdir=${hydra.job.num}"]
    else:
        cmd += [f"hydra.run.dir={folder / 'run'}"]
    cmd += [f"+experiment=thesis/{preset.name}", "n_jobs=1", "progress=false", f"paths.runs_dir={runs_dir}"]
    return cmd + (quick_overrides(preset) if quick else [])


def _environment() -> dict[str, str]:
    """The children import this railfw (its folder first on PYTHONPATH) and tell their plain log."""
    import railfw

    root = str(Path(railfw.__file__).resolve().parent.parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([root, *filter(None, [env.get("PYTHONPATH")])])
    return env


def _job_folders(folder: Path, sweep: bool) -> list[Path]:
    if not sweep:
        return [folder / "run"] if (folder / "run" / "result.nc").exists() else []
    jobs = [p for p in (folder / "sweep").glob("*") if p.is_dir() and p.name.isdigit()]
    return [p for p in sorted(jobs, key=lambda p: int(p.name)) if (p / "result.nc").exists()]


def _expected_jobs(preset: Preset) -> int:
    count = 1
    for values in preset.sweep.values():
        count *= len(values.split(","))
    return count


def _mlflow_runs(log_text: str, jobs: list[Path]) -> list[dict[str, Any]]:
    """The MLflow runs the log names, each with its experiment id, folder, params and metrics (the
    experiment is whatever the command line chose; the run is found by its id)."""
    seen = {m.group(1): m.group(3) for m in _RUN_LINE.finditer(log_text)}
    if not seen:
        return []
    import mlflow

    runs = []
    folders = {str(p.resolve()): p for p in jobs}
    for run_id, uri in seen.items():
        try:
            run = mlflow.MlflowClient(tracking_uri=uri).get_run(run_id)
        except Exception as exc:  # the store is gone or another one: the page says so, the run stays listed
            runs.append({"run_id": run_id, "uri": uri, "error": f"{type(exc).__name__}: {exc}"})
            continue
        where = run.data.tags.get("railfw.output_dir", "")
        folder = folders.get(str(Path(where).resolve())) if where else None
        runs.append({"run_id": run_id, "uri": uri, "experiment_id": run.info.experiment_id, "folder": folder,
                     "name": run.info.run_name, "metrics": dict(run.data.metrics), "status": run.info.status})
    return [r for r in runs if r.get("folder") is not None or "error" in r]


def _finish(outcome: Outcome, returncode: int, folder: Path) -> None:
    from railfw.results.netcdf import open_result

    preset = outcome.preset
    text = outcome.log.read_text(encoding="utf-8", errors="replace") if outcome.log else ""
    outcome.jobs = _job_folders(folder, bool(preset.sweep))
    expected = _expected_jobs(preset)
    outcome.ok = returncode == 0 and len(outcome.jobs) == expected
    if not outcome.ok:
        outcome.error = f"exit status {returncode}, {len(outcome.jobs)} of {expected} run(s) with a result"
    try:
        outcome.runs = _mlflow_runs(text, outcome.jobs)
    except Exception as exc:
        outcome.error = "; ".join(filter(None, [outcome.error, f"MLflow runs not read: {type(exc).__name__}: {exc}"]))
    if not outcome.jobs:
        return
    if preset.sweep:
        from railfw.results.plots.cases import plot_cases

        try:
            cases = [(case_label(job, preset), open_result(job / "result.nc")) for job in outcome.jobs]
            outcome.figure = plot_cases(cases, folder / "cases.png", f"{preset.name}: {preset.caption}")
        except Exception as exc:
            outcome.ok = False
            failure = f"overlay figure failed: {type(exc).__name__}: {exc}"
            outcome.error = "; ".join(filter(None, [outcome.error, failure]))
    else:
        outcome.figure = outcome.jobs[0] / "result.png"


def case_label(job: Path, preset: Preset) -> str:
    """The swept values of a job (its ``.hydra/overrides.yaml``), e.g. ``track.pad.stiffness=7e7``."""
    from omegaconf import OmegaConf

    try:
        overrides = [str(o) for o in OmegaConf.load(job / ".hydra" / "overrides.yaml")]
    except (OSError, ValueError):
        return job.name
    swept = [o for o in overrides if o.split("=", 1)[0] in preset.sweep]
    return ", ".join(_short(o) for o in swept) or job.name


def sweep_cases(preset: Preset) -> list[str]:
    """The labels :func:`case_label` gives the jobs of the preset's multirun (empty for a single run), e.g.
    ``["wheel_positions=[1.8]", "wheel_positions=[3.6]"]``."""
    import itertools

    choices = [[f"{key}={value}" for value in values.split(",")] for key, values in preset.sweep.items()]
    return [", ".join(_short(o) for o in case) for case in itertools.product(*choices)] if choices else []


def _short(override: str) -> str:
    """``track.pad.stiffness=70000000.0`` -> ``stiffness=7e+07``; a config group choice -> its option."""
    key, _, value = override.partition("=")
    with contextlib.suppress(ValueError):
        value = f"{float(value):g}"
    if "/" in key or "@" in key:
        return value
    return f"{key.rsplit('.', 1)[-1]}={value}"


def run_gallery(presets: Sequence[Preset], runs_dir: Path, quick: bool, jobs: int = 2,
                out=sys.stdout) -> list[Outcome]:
    """Run ``presets``, ``jobs`` at a time, each into ``<runs_dir>/gallery/<name>/``; print progress to ``out``."""
    gallery = runs_dir / GALLERY_DIR
    gallery.mkdir(parents=True, exist_ok=True)
    env, pending = _environment(), list(presets)
    running: list[tuple[subprocess.Popen, Outcome, Path, float, Any]] = []
    done: list[Outcome] = []
    total, started, launched = len(presets), time.perf_counter(), 0
    while pending or running:
        while pending and len(running) < jobs:
            preset = pending.pop(0)
            folder = gallery / preset.name
            shutil.rmtree(folder, ignore_errors=True)
            folder.mkdir(parents=True)
            outcome = Outcome(preset, log=folder / "railfw.log")
            handle = outcome.log.open("w", encoding="utf-8")
            proc = subprocess.Popen(_command(preset, folder.resolve(), runs_dir.resolve(), quick), stdout=handle,
                                    stderr=subprocess.STDOUT, env=env, stdin=subprocess.DEVNULL)
            launched += 1
            running.append((proc, outcome, folder, time.perf_counter(), handle, launched))
            kind = f"multirun of {_expected_jobs(preset)} runs" if preset.sweep else "one run"
            print(f"railfw-gallery: [{launched}/{total}] {preset.name} started ({kind})", file=out, flush=True)
        time.sleep(0.1)
        for item in [r for r in running if r[0].poll() is not None]:
            proc, outcome, folder, t0, handle, number = item
            running.remove(item)
            handle.close()
            outcome.seconds = time.perf_counter() - t0
            _finish(outcome, proc.returncode, folder)
            done.append(outcome)
            state = "ok" if outcome.ok else f"FAILED ({outcome.error}; log {outcome.log})"
            print(f"railfw-gallery: [{number}/{total}] {outcome.preset.name} {state} in {outcome.seconds:.1f} s "
                  f"({len(done)} of {total} done)", file=out, flush=True)
    print(f"railfw-gallery: {total} preset(s) in {time.perf_counter() - started:.1f} s", file=out, flush=True)
    order = {p.name: i for i, p in enumerate(presets)}
    return sorted(done, key=lambda o: order[o.preset.name])


def exit_status(outcomes: Sequence[Outcome]) -> int:
    """0 when every preset ran, 1 when any failed."""
    return 0 if all(o.ok for o in outcomes) else 1


def _runs_dir() -> Path:
    """``paths.runs_dir`` of the default configuration (``RAILFW_RUNS_DIR`` or ``runs``)."""
    return Path(os.environ.get("RAILFW_RUNS_DIR") or "runs")


def main(argv: Sequence[str] | None = None) -> int:
    """The ``railfw-gallery`` command; returns its exit status."""
    from railfw.app.gallery_page import write_page

    parser = argparse.ArgumentParser(prog="railfw-gallery", description=__doc__.replace("``", "").split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"coarse grids: at most {QUICK_NUM} frequencies, {QUICK_SAMPLES} random tracks")
    parser.add_argument("--only", default="", help="comma list of preset names, e.g. fig2_12,fig4_11")
    parser.add_argument("--jobs", type=int, default=2, help="presets run at a time (each with n_jobs=1; default 2)")
    parser.add_argument("--mlflow-ui", default="http://127.0.0.1:5000",
                        help="address of the MLflow UI the run links point to (default http://127.0.0.1:5000)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        print("railfw-gallery: error: --jobs must be at least 1", file=sys.stderr)
        return 2
    only = [n.strip() for n in args.only.split(",") if n.strip()]
    try:
        presets = discover(only)
    except GalleryError as exc:
        print(f"railfw-gallery: error: {exc}", file=sys.stderr)
        return 2
    runs_dir = _runs_dir()
    outcomes = run_gallery(presets, runs_dir, args.quick, args.jobs)
    page = write_page(outcomes, runs_dir / GALLERY_DIR, quick=args.quick, mlflow_ui=args.mlflow_ui)
    failed = [o.preset.name for o in outcomes if not o.ok]
    print(f"railfw-gallery: {page}", flush=True)
    if failed:
        print(f"railfw-gallery: error: {len(failed)} preset(s) failed: {', '.join(failed)}", file=sys.stderr)
    return exit_status(outcomes)


def console_main() -> None:
    """Entry point of ``railfw-gallery``."""
    raise SystemExit(main())


if __name__ == "__main__":  # pragma: no cover
    console_main()
