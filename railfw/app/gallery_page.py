"""The gallery's HTML page: per preset its figure, the stated values beside this run's, its MLflow runs.

The stated values are the package data ``railfw/app/gallery_values.json`` (:func:`stated_values`):
per preset the rows of docs/validation.md (and docs/theory/preload.md) that state a thesis value and
railfw's, as numbers; ``tests/app/test_gallery.py`` checks them against those documents.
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

__all__ = ["stated_values", "difference", "metric_value", "write_page"]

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


def _this_run(value: dict[str, Any], runs: list[dict[str, Any]], labels: dict[str, str]) -> str:
    metric = value.get("metric")
    if not metric:
        return ""
    scale = float(value.get("scale", 1.0))
    found = [(labels.get(r["run_id"], ""), metric_value(r.get("metrics", {}), metric)) for r in runs]
    found = [(label, v * scale) for label, v in found if v is not None]
    if len(found) == 1:
        return f"{found[0][1]:.4g}"
    return "; ".join(f"{label}: {v:.4g}" for label, v in found)


def _values_table(name: str, runs: list[dict[str, Any]], labels: dict[str, str]) -> str:
    entries = stated_values().get(name, [])
    if not entries:
        return "<p>No thesis value stated for this preset in docs/validation.md.</p>"
    rows = []
    for entry in entries:
        stated = "; ".join(f"{k}: {v}" for k, v in entry["cells"].items())
        for value in entry["values"]:
            note = value.get("note", "")
            rows.append(
                "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in (
                    value["quantity"], value["unit"], _number(value["thesis"]) or note,
                    _number(value["railfw"]), difference(value["thesis"], value["railfw"]),
                    _this_run(value, runs, labels))) +
                f"<td title=\"{html.escape(stated)}\">{html.escape(entry['source'])}</td></tr>")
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
            f"<div class=\"row\">{figure}<div>{_values_table(preset.name, outcome.runs, labels)}"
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
            f"\"this run\": the metric of the run shown.</p><nav>{nav}</nav>{body}</body></html>")
    path = folder / "index.html"
    path.write_text(page, encoding="utf-8")
    return path
