"""``railfw-compare``: one result variable of several MLflow runs in one figure, and their metrics.

    railfw-compare <experiment> | <sweep parent run id> | <run id> <run id> ... [--variable NAME]
                   [--select DIM=VALUE] [--out DIR] [--runs-dir DIR | --uri URI] [--max-runs N]

The runs: an experiment's finished runs that hold a result (newest first, at most ``--max-runs``),
a sweep's finished jobs (the children of its parent run), or the runs named. Their ``result.nc``
is read from the run folder (tag ``railfw.output_dir``), else from the run's artifacts. The figure
(:func:`railfw.results.plots.overlay.overlay`) draws ``--variable`` (default: the study's main
curve, :data:`railfw.app.mlflow_names.MAIN_CURVES`) of each run, its legend the params that differ
between the runs; the table holds those params and every metric of each run (one row per run),
written as CSV and printed (one column per run). Both files go to ``--out`` (default: the current
folder) as ``comparison_<variable>.png`` and ``comparison.csv``, and, where the runs share a parent
run (a sweep), into its artifacts under ``comparison/``.
"""

from __future__ import annotations

import argparse
import csv
import logging
import os
import re
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from railfw.app import run_naming
from railfw.errors import RailfwError

__all__ = ["Comparison", "CompareError", "client", "compare", "differing_params", "main", "console_main"]

log = logging.getLogger("railfw")

_RUN_ID = re.compile(r"[0-9a-f]{32}")
#: folder of the run's artifacts holding the comparison
ARTIFACT_DIR = "comparison"


class CompareError(RailfwError):
    """The runs cannot be compared (none found, no result file, a variable they lack)."""


@dataclass
class Comparison:
    """What :func:`compare` made: the runs (MLflow ``Run`` objects), the variable drawn, the legend
    labels, the drawn :class:`~railfw.results.plots.overlay.Overlay`, the table rows, the files
    written, and the parent run they were logged to (None: not logged)."""

    runs: list[Any]
    variable: str
    labels: list[str]
    overlay: Any
    rows: list[dict[str, str]]
    png: Path
    csv: Path
    parent: str | None


def client(uri: str) -> Any:
    """An MLflow client of the store ``uri``."""
    logging.getLogger("mlflow.store.db.utils").setLevel(logging.CRITICAL)
    os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")  # no progress bar on the console
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _finished(runs: Sequence[Any]) -> list[Any]:
    return [r for r in runs if r.info.status == "FINISHED"]


def _children(mlflow: Any, run: Any) -> list[Any]:
    found = mlflow.search_runs([run.info.experiment_id],
                               filter_string=f"tags.mlflow.parentRunId = '{run.info.run_id}'",
                               max_results=50_000, order_by=["attributes.start_time ASC"])
    return sorted(found, key=lambda r: (r.info.start_time, r.info.run_name or ""))


def _select_runs(mlflow: Any, targets: Sequence[str], max_runs: int) -> tuple[list[Any], str | None]:
    """(runs, parent run id or None) for the targets (see the module's text)."""
    if not targets:
        raise CompareError("name an experiment, a sweep's parent run id or run ids")
    if all(_RUN_ID.fullmatch(t) for t in targets):
        runs = []
        for target in targets:
            try:
                runs.append(mlflow.get_run(target))
            except Exception as exc:  # noqa: BLE001 - MLflow's not-found error
                raise CompareError(f"run {target}: not found ({type(exc).__name__})") from None
        children = _children(mlflow, runs[0]) if len(runs) == 1 else []
        if children or (len(runs) == 1 and "railfw.parallel.sweep" in runs[0].data.tags):
            jobs = _finished(children)
            if not jobs:
                raise CompareError(f"the sweep {targets[0]} has no finished job")
            return jobs, runs[0].info.run_id
    else:
        if len(targets) > 1:
            raise CompareError(f"one experiment at a time, or run ids only (got {' '.join(targets)})")
        found = mlflow.get_experiment_by_name(targets[0])
        if found is None:
            names = sorted(e.name for e in mlflow.search_experiments())
            raise CompareError(f"experiment {targets[0]!r}: not found (the store holds: {', '.join(names)})")
        runs = mlflow.search_runs([found.experiment_id], filter_string="attributes.status = 'FINISHED'",
                                  max_results=50_000, order_by=["attributes.start_time DESC"])
        runs = [r for r in runs if "railfw.output_dir" in r.data.tags][:max_runs]
        if not runs:
            raise CompareError(f"experiment {targets[0]!r} holds no finished run with a result")
        runs.reverse()  # oldest first, as the jobs of a sweep
    parents = {r.data.tags.get("mlflow.parentRunId") for r in runs}
    return runs, (parents.pop() if len(parents) == 1 else None)


def _result(mlflow: Any, run: Any, scratch: Path) -> Any:
    from railfw.results.netcdf import open_result

    folder = run.data.tags.get("railfw.output_dir")
    path = Path(folder) / "result.nc" if folder else None
    if path is None or not path.is_file():
        try:
            path = Path(mlflow.download_artifacts(run.info.run_id, "result.nc", str(scratch)))
        except Exception as exc:  # noqa: BLE001 - no such artifact, an unreachable store
            raise CompareError(f"run {run.info.run_id} ({run.info.run_name}): no result.nc in its folder "
                               f"{folder} or its artifacts ({type(exc).__name__})") from None
    return open_result(path)


def differing_params(runs: Sequence[Any]) -> list[str]:
    """The param keys whose values differ between ``runs`` (missing counts as a value), in key order,
    without those that do not change a result (:data:`railfw.app.run_naming.QUIET_KEYS`)."""
    keys = sorted({k for r in runs for k in r.data.params})
    quiet = tuple(run_naming.QUIET_KEYS)
    return [k for k in keys if not k.startswith(tuple(f"{q}." for q in quiet)) and k not in quiet
            and len({_set_value(r.data.params.get(k)) for r in runs}) > 1]


def _set_value(value: Any) -> Any:
    """A param's value with every way of saying "not set" (missing, None, null) made one."""
    return None if value in (None, "None", "null", "") else value


def _natural(key: str) -> list[Any]:
    """Sort key that orders numbers inside names by value (tdr_100Hz before tdr_1000Hz)."""
    import re

    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", key)]


def _labels(runs: Sequence[Any], keys: Sequence[str]) -> list[str]:
    if not keys:
        return [r.info.run_name or r.info.run_id[:8] for r in runs]
    short = [run_naming.short_key(k) for k in keys]
    shown = [s if short.count(s) == 1 else k for s, k in zip(short, keys, strict=True)]
    def value(run: Any, key: str) -> str:
        given = _set_value(run.data.params.get(key))
        return "null" if given is None else run_naming.short_value(given)

    return [" ".join(f"{s}={value(r, k)}" for s, k in zip(shown, keys, strict=True)) for r in runs]


def _rows(runs: Sequence[Any], keys: Sequence[str], labels: Sequence[str]) -> list[dict[str, str]]:
    metrics = sorted({k for r in runs for k in r.data.metrics if not k.startswith("curve/")}, key=_natural)
    rows = []
    for run, label in zip(runs, labels, strict=True):
        row = {"run_id": run.info.run_id, "run_name": run.info.run_name or "", "label": label}
        row.update({k: run.data.params.get(k, "") for k in keys})
        row.update({k: (f"{run.data.metrics[k]:.10g}" if k in run.data.metrics else "") for k in metrics})
        rows.append(row)
    return rows


def _write_csv(rows: Sequence[Mapping[str, str]], path: Path) -> Path:
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def format_table(rows: Sequence[Mapping[str, str]]) -> str:
    """The rows as text, one column per run (``[1]``, ``[2]``, ... after a legend), one line per value."""
    legend = [f"[{i}] {row['label']}  (run {row['run_id']})" for i, row in enumerate(rows, 1)]
    fields = [k for k in rows[0] if k not in ("run_id", "run_name", "label")]

    def shown(text: str) -> str:
        try:
            return f"{float(text):.6g}"
        except ValueError:
            return text

    cells = [[shown(row.get(k, "")) for row in rows] for k in fields]
    width = max([len(k) for k in fields] + [6])
    column = max([len(c) for line in cells for c in line] + [len(f"[{len(rows)}]")])
    lines = [*legend, f"{'':<{width}}  " + "  ".join(f"{f'[{i}]':>{column}}" for i in range(1, len(rows) + 1))]
    lines += [f"{k:<{width}}  " + "  ".join(f"{c:>{column}}" for c in line) for k, line in zip(fields, cells,
                                                                                                strict=True)]
    return "\n".join(lines)


def compare(targets: Sequence[str], uri: str, variable: str | None = None, out_dir: str | Path = ".",
            select: Mapping[str, Any] | None = None, log_to_parent: bool = True, max_runs: int = 50) -> Comparison:
    """Overlay ``variable`` of the runs named by ``targets`` (module text), write the PNG and CSV into
    ``out_dir`` and log them to the runs' parent run (if any and ``log_to_parent``)."""
    from railfw.app.mlflow_names import main_variables
    from railfw.results.plots.overlay import overlay

    mlflow = client(uri)
    runs, parent = _select_runs(mlflow, targets, max_runs)
    with tempfile.TemporaryDirectory(prefix="railfw-compare-") as scratch:
        datasets = [_result(mlflow, run, Path(scratch)) for run in runs]
        if variable is None:
            found = main_variables(datasets[0])
            if not found:
                raise CompareError("the results hold no variable over frequency: name one with --variable")
            variable = found[0]
        keys = differing_params(runs)
        labels = _labels(runs, keys)
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        png = out / f"comparison_{re.sub(r'[^A-Za-z0-9_.-]', '_', variable)}.png"
        experiment = mlflow.get_experiment(runs[0].info.experiment_id).name
        try:
            drawn = overlay(datasets, variable, labels, png, title=f"{experiment}: {variable}, {len(runs)} runs",
                            select=select)
        except KeyError as exc:
            raise CompareError(str(exc.args[0])) from None
    rows = _rows(runs, keys, labels)
    table = _write_csv(rows, out / "comparison.csv")
    logged = None
    if parent is not None and log_to_parent:
        for path in (png, table):
            mlflow.log_artifact(parent, str(path), ARTIFACT_DIR)
        mlflow.set_tag(parent, "railfw.comparison", f"{ARTIFACT_DIR}/{png.name}")
        logged = parent
    return Comparison(list(runs), variable, labels, drawn, rows, png, table, logged)


def _selection(items: Sequence[str]) -> dict[str, Any]:
    picked: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise CompareError(f"--select {item!r}: expected DIM=VALUE, e.g. position=0.9")
        try:
            picked[key] = float(value)
        except ValueError:
            picked[key] = value
    return picked


def main(argv: Sequence[str] | None = None) -> int:
    """``railfw-compare``: exit status 0 done, 2 nothing to compare (one line ``railfw-compare: error: ...``)."""
    parser = argparse.ArgumentParser(prog="railfw-compare", description=__doc__.replace("``", "").splitlines()[0])
    parser.add_argument("targets", nargs="+", help="an experiment name, a sweep's parent run id, or run ids")
    parser.add_argument("--variable", default=None, help="result variable to overlay (default: the study's main curve)")
    parser.add_argument("--select", action="append", default=[], metavar="DIM=VALUE",
                        help="pick one entry of a further dimension (nearest value), e.g. position=0.9")
    parser.add_argument("--out", default=".", help="folder for comparison_<variable>.png and comparison.csv")
    parser.add_argument("--runs-dir", default=None, help="runs directory holding mlflow.db "
                                                         "(default: $RAILFW_RUNS_DIR or runs)")
    parser.add_argument("--uri", default=None, help="tracking URI (default: $MLFLOW_TRACKING_URI, else --runs-dir)")
    parser.add_argument("--max-runs", type=int, default=50, help="newest runs of an experiment compared (50)")
    parser.add_argument("--no-log", action="store_true", help="do not log the comparison to the parent run")
    args = parser.parse_args(argv)
    from railfw.app import tracking

    runs_dir = args.runs_dir or os.environ.get("RAILFW_RUNS_DIR", "runs")
    uri = tracking.resolve_uri({"uri": args.uri or os.environ.get("MLFLOW_TRACKING_URI")}, runs_dir)
    try:
        done = compare(args.targets, uri, args.variable, args.out, _selection(args.select),
                       log_to_parent=not args.no_log, max_runs=args.max_runs)
    except RailfwError as exc:
        print(f"railfw-compare: error: {exc}", file=sys.stderr)
        return 2
    print(format_table(done.rows))
    print(f"figure: {done.png}\ntable: {done.csv}")
    if done.parent:
        print(f"logged to run {done.parent} ({ARTIFACT_DIR}/)")
    return 0


def console_main() -> None:
    """Entry point of the ``railfw-compare`` console script."""
    logging.getLogger("alembic").setLevel(logging.WARNING)
    os.environ.setdefault("MLFLOW_LOGGING_LEVEL", "WARNING")
    raise SystemExit(main())


if __name__ == "__main__":  # pragma: no cover
    console_main()
