"""The gallery's HTML page: per preset its figure, the stated values beside this run's, its MLflow runs.

The stated values are the package data ``railfw/app/gallery_values.json`` (:func:`stated_values`):
per preset the rows of docs/validation.md (and docs/theory/preload.md) that state a thesis value and
railfw's, as numbers; ``tests/app/test_gallery.py`` checks them against those documents. A value's
"this run" is its run ``metric`` or a ``feature`` read from the run's ``result.nc``
(:func:`feature_frequency`), of the multirun case ``case`` where one is named. The presets of thesis
Tables 4.3-4.6 compare their run with the thesis's tables instead (:func:`tables4_comparison`).
"""

from __future__ import annotations

import html
import json
import os
from collections.abc import Sequence
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["stated_values", "difference", "metric_value", "feature_frequency", "tables4_comparison", "write_page"]

_STYLE = """
body { font-family: sans-serif; margin: 1.5em; max-width: 1500px; }
section { border-top: 1px solid #bbb; padding-top: 0.8em; margin-top: 1.2em; }
.row { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
.figure img { max-width: 900px; width: 100%; border: 1px solid #ddd; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.45em; vertical-align: top; text-align: left; }
span.failed, a.failed { color: #b00; font-weight: bold; } span.ok { color: #060; }
.thumbs img { width: 180px; border: 1px solid #ddd; margin: 2px; }
pre { background: #f6f6f6; padding: 0.5em; max-height: 16em; overflow: auto; font-size: 0.8em; }
nav a { margin-right: 0.6em; }
"""


@cache
def stated_values() -> dict[str, list[dict[str, Any]]]:
    """Preset name -> its stated-value entries (``source``, ``row``, ``cells``, ``values``)."""
    text = resources.files("railfw.app").joinpath("gallery_values.json").read_text(encoding="utf-8")
    return json.loads(text)["presets"]


def difference(thesis: float | None, railfw: float | None) -> str:
    """railfw − thesis, absolute and in per cent of the thesis value ('' where either is missing)."""
    if thesis is None or railfw is None:
        return ""
    delta = railfw - thesis
    share = f" ({100.0 * delta / thesis:+.1f} %)" if thesis else ""
    return f"{delta:+.4g}{share}"


def _number(value: float | None) -> str:
    return "" if value is None else f"{value:.4g}"


def metric_value(metrics: dict[str, float], name: str) -> float | None:
    """The metric ``name`` of a run, also where its name carries a unit suffix (``first_peak_frequency_hz``)."""
    if name in metrics:
        return metrics[name]
    suffixed = sorted((k for k in metrics if k.startswith(name + "_") and k[len(name) + 1:] in UNIT_SUFFIXES), key=len)
    return metrics[suffixed[0]] if suffixed else None


#: unit suffixes a metric name may carry
UNIT_SUFFIXES = ("hz", "db", "db_per_m", "dba", "db_a", "n", "n_per_m", "n_per_m2", "m", "m_per_n", "1", "kn",
                 "mn_per_m", "mn_per_m2", "s")


def feature_frequency(ds: Any, feature: dict[str, Any]) -> float | None:
    """The frequency (Hz) of a curve's feature in a result Dataset ``ds``: of the ``extremum`` (``peak``
    or ``trough``, by :func:`railfw.kernels.peaks.peaks` / ``troughs``, 1 dB prominence) of
    |``variable``| (at ``excitation`` where given) inside ``band`` [f1, f2] Hz, the highest peak or the
    deepest trough there; None where the band holds none or the variable is missing."""
    import numpy as np

    from railfw.kernels.peaks import level_db, peaks, troughs

    variable = feature["variable"]
    if variable not in ds:
        return None
    data = ds[variable]
    if "excitation" in feature:
        if "excitation" not in data.dims or feature["excitation"] not in data["excitation"].values:
            return None
        data = data.sel(excitation=feature["excitation"])
    if data.dims != ("frequency",):
        return None
    f = np.asarray(ds["frequency"].values, dtype=float)
    x = np.abs(np.asarray(data.values))
    low, high = (float(b) for b in feature["band"])
    trough = feature["extremum"] == "trough"
    found = (troughs if trough else peaks)(f, x, 1.0)
    found = found[(found >= low) & (found <= high)]
    if not found.size:
        return None
    level = level_db(x)[np.searchsorted(f, found)]
    return float(found[np.argmin(level) if trough else np.argmax(level)])


def _result_feature(folder: Any, feature: dict[str, Any], opened: dict[str, Any]) -> float | None:
    from railfw.results.netcdf import open_result

    path = Path(folder) / "result.nc"
    if str(path) not in opened:
        try:
            opened[str(path)] = open_result(path)
        except Exception:  # a run without a readable result: no value, the run is shown failed elsewhere
            opened[str(path)] = None
    ds = opened[str(path)]
    return None if ds is None else feature_frequency(ds, feature)


def _this_run(value: dict[str, Any], case: str | None, runs: list[dict[str, Any]], labels: dict[str, str],
              opened: dict[str, Any]) -> str:
    metric, feature = value.get("metric"), value.get("feature")
    if not metric and not feature:
        return ""
    scale = float(value.get("scale", 1.0))
    if case is not None:
        runs = [r for r in runs if labels.get(r["run_id"]) == case]
    found = []
    for run in runs:
        got = metric_value(run.get("metrics", {}), metric) if metric else None
        if got is None and feature and run.get("folder") is not None:
            got = _result_feature(run["folder"], feature, opened)
        if got is not None:
            found.append((labels.get(run["run_id"], ""), got * scale))
    if len(found) == 1:
        return f"{found[0][1]:.4g}"
    return "; ".join(f"{label}: {v:.4g}" for label, v in found)


def tables4_comparison(name: str, result: Path | None) -> str:
    """HTML: the run ``result`` (a tab4_3 ... tab4_6 preset's ``result.nc``) against thesis Table 4.x, per
    variable and ballast class the largest and the median railfw − thesis of the supports, above a
    sleeper and at mid-span (:func:`railfw.app.tables4.class_differences`)."""
    from railfw.app import tables4
    from railfw.results.netcdf import open_result

    if result is None or not Path(result).exists():
        return "<p>No result.nc: nothing to compare with the thesis's table.</p>"
    title, unit = tables4.TABLES[name][1], tables4.difference_unit(name)
    try:
        ds = open_result(result)
        try:
            rows = tables4.class_differences(name, tables4.table_cells(name, ds))
        finally:
            ds.close()
    except Exception as exc:  # not this table's run: the page says why
        return f"<p class=\"failed\">{html.escape(title.split(':')[0])}: {html.escape(str(exc))}</p>"
    if not rows:
        return f"<p>{html.escape(title.split(':')[0])}: no railfw value in this run.</p>"
    by = {(r["variable"], r["class"], r["layout"]): r for r in rows}
    keys = dict.fromkeys((r["variable"], r["short"], r["class"]) for r in rows)
    body = []
    for variable, short, cls in keys:
        cells = [f"{short}", cls]
        for layout in tables4.LAYOUTS:
            row = by.get((variable, cls, layout))
            cells += (["", ""] if row is None else
                      [f"{row['largest']:+.2f} (support {row['support']})", f"{row['median']:.2f}"])
        body.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
    what = "per cent of the thesis's value" if unit == "%" else unit
    head = ("<tr><th rowspan=\"2\">variable</th><th rowspan=\"2\">ballast</th>"
            "<th colspan=\"2\">load above a sleeper</th><th colspan=\"2\">load at mid-span</th></tr>"
            "<tr>" + "<th>largest</th><th>median |·|</th>" * 2 + "</tr>")
    corrected = [k for k in tables4.CORRECTIONS if k[0] == name]
    note = (f" One entry of the printed table is corrected ({len(corrected)}; railfw-table {name} names it)."
            if corrected else "")
    return (f"<p class=\"tables4\">{html.escape(title)}: railfw − thesis over the six supports ({html.escape(what)}), "
            f"this run against the thesis's values (railfw/app/tables4.py); <code>railfw-table {name} "
            f"--result {html.escape(str(result))}</code> prints every cell.{html.escape(note)}</p>"
            f"<table class=\"tables4\">{head}{''.join(body)}</table>")


def _values_table(name: str, runs: list[dict[str, Any]], labels: dict[str, str], jobs: Sequence[Path] = ()) -> str:
    from railfw.app.tables4 import TABLES

    if name in TABLES:
        return tables4_comparison(name, Path(jobs[0]) / "result.nc" if jobs else None)
    entries = stated_values().get(name, [])
    if not entries:
        return "<p>No thesis value stated for this preset in docs/validation.md.</p>"
    rows, opened = [], {}
    try:
        for entry in entries:
            stated = "; ".join(f"{k}: {v}" for k, v in entry["cells"].items())
            for value in entry["values"]:
                note = value.get("note", "")
                rows.append(
                    "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in (
                        value["quantity"], value["unit"], _number(value["thesis"]) or note,
                        _number(value["railfw"]), difference(value["thesis"], value["railfw"]),
                        _this_run(value, value.get("case", entry.get("case")), runs, labels, opened))) +
                    f"<td title=\"{html.escape(stated)}\">{html.escape(entry['source'])}</td></tr>")
    finally:
        for ds in opened.values():
            if ds is not None:
                ds.close()
    head = "".join(f"<th>{h}</th>" for h in ("quantity", "unit", "thesis", "railfw (stated)",
                                               "railfw − thesis", "this run", "source"))
    return f"<table><tr>{head}</tr>{''.join(rows)}</table>"


def _relative(path: Path, base: Path) -> str:
    return Path(os.path.relpath(path.resolve(), base.resolve())).as_posix()


def _run_links(runs: list[dict[str, Any]], labels: dict[str, str], mlflow_ui: str) -> str:
    if not runs:
        return "<p>No MLflow run (tracking off, or the run failed before it was tracked).</p>"
    items = []
    for run in runs:
        if "error" in run:
            items.append(f"<li>{html.escape(run['run_id'])}: {html.escape(run['error'])}</li>")
            continue
        address = f"{mlflow_ui.rstrip('/')}/#/experiments/{run['experiment_id']}/runs/{run['run_id']}"
        label = labels.get(run["run_id"]) or run.get("name") or run["run_id"]
        items.append(f"<li><a class=\"mlflow\" href=\"{html.escape(address)}\">{html.escape(run['run_id'])}</a> "
                     f"{html.escape(label)} ({html.escape(str(run.get('status', '')))})</li>")
    uri = html.escape(str(runs[0].get("uri", "")))
    return (f"<p>MLflow runs (start the UI with <code>mlflow ui --backend-store-uri {uri}</code>):</p>"
            f"<ul>{''.join(items)}</ul>")


def _section(outcome: Any, base: Path, mlflow_ui: str) -> str:
    from railfw.app.gallery import case_label

    preset = outcome.preset
    labels = {r["run_id"]: case_label(r["folder"], preset) for r in outcome.runs if r.get("folder") is not None}
    state = (f"<span class=\"ok\">ok</span> in {outcome.seconds:.1f} s" if outcome.ok
             else f"<span class=\"failed\">failed</span>: {html.escape(outcome.error)}")
    sweep = ""
    if preset.sweep:
        keys = "; ".join(f"{k}={v}" for k, v in preset.sweep.items())
        sweep = f"<p>Multirun: <code>{html.escape(keys)}</code>, its cases overlaid.</p>"
    figure = ""
    if outcome.figure is not None and Path(outcome.figure).exists():
        figure = (f"<div class=\"figure\"><a href=\"{_relative(outcome.figure, base)}\"><img alt=\"{preset.name}\" "
                  f"src=\"{_relative(outcome.figure, base)}\"></a></div>")
    thumbs = ""
    if preset.sweep and outcome.jobs:
        pics = [(j, j / "result.png") for j in outcome.jobs if (j / "result.png").exists()]
        thumbs = "<div class=\"thumbs\">" + "".join(
            f"<a href=\"{_relative(png, base)}\"><img alt=\"{html.escape(case_label(j, preset))}\" "
            f"title=\"{html.escape(case_label(j, preset))}\" src=\"{_relative(png, base)}\"></a>"
            for j, png in pics) + "</div>"
    log = ""
    if not outcome.ok and outcome.log is not None and Path(outcome.log).exists():
        tail = Path(outcome.log).read_text(encoding="utf-8", errors="replace").splitlines()[-25:]
        log = f"<pre>{html.escape(chr(10).join(tail))}</pre>"
    command = f"railfw {'-m ' if preset.sweep else ''}+experiment=thesis/{preset.name}"
    return (f"<section id=\"{preset.name}\" class=\"preset {'ok' if outcome.ok else 'failed'}\">"
            f"<h2>{preset.name}</h2><p>{html.escape(preset.caption)}</p>"
            f"<p>{state}. <code>{html.escape(command)}</code> ({preset.study} study)</p>{sweep}{log}"
            f"<div class=\"row\">{figure}<div>{_values_table(preset.name, outcome.runs, labels, outcome.jobs)}"
            f"{_run_links(outcome.runs, labels, mlflow_ui)}{thumbs}</div></div></section>")


def write_page(outcomes: Sequence[Any], folder: Path, quick: bool, mlflow_ui: str) -> Path:
    """Write ``folder/index.html`` for the gallery's ``outcomes``; its path."""
    folder.mkdir(parents=True, exist_ok=True)
    failed = [o.preset.name for o in outcomes if not o.ok]
    nav = " ".join(f"<a href=\"#{o.preset.name}\" class=\"{'ok' if o.ok else 'failed'}\">{o.preset.name}</a>"
                   for o in outcomes)  # spaces: the line wraps
    mode = "quick (coarse grids: railfw-gallery --quick)" if quick else "full (the presets' own grids)"
    summary = (f"{len(outcomes)} presets, {len(outcomes) - len(failed)} ok"
               + (f", <span class=\"failed\">{len(failed)} failed: {html.escape(', '.join(failed))}</span>"
                  if failed else ""))
    body = "".join(_section(o, folder, mlflow_ui) for o in outcomes)
    page = (f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>railfw thesis gallery</title>"
            f"<style>{_STYLE}</style></head><body><h1>railfw: the thesis's figures</h1>"
            f"<p>Mode: {mode}. {summary}. Thesis and railfw (stated) values: docs/validation.md; "
            f"\"this run\": the run's metric, or the feature read from its result.nc, of the case the row "
            f"names.</p><nav>{nav}</nav>{body}</body></html>")
    path = folder / "index.html"
    path.write_text(page, encoding="utf-8")
    return path
