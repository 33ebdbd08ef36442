"""What a run shows in MLflow: metric names with their unit, the main curves as metric histories,
the computation time, and where the run was logged.

railfw's own metric names (a study's ``summary``, printed by the command line) stay as they are;
MLflow gets them with the unit appended (:func:`metric_name`: ``first_peak_frequency`` ->
``first_peak_frequency_hz``, ``tdr_1000Hz`` -> ``tdr_1000Hz_db_per_m``, ``sound_power_level_a_rail``
-> ``sound_power_level_a_rail_dba``; names that already end in their unit, or hold a ratio or a
count, are kept). ``compute_seconds`` is the wall time of the study's computation (s).

The study's main curves (:data:`MAIN_CURVES`) are logged as metric histories ``curve/<variable>_<unit>``
(a complex variable as its level, 20 log10 |x| in dB re 1 of its unit, ``curve/receptance_db``), one
history per entry of a further small dimension (``curve/receptance_midspan_db``). The step is the
frequency (or band centre) in Hz rounded to an integer, so MLflow's chart view overlays runs on a
common axis even where their grids differ; where two frequencies of a grid round to the same
integer (spacing under 1 Hz) the first is kept. A curve of more than :data:`MAX_POINTS` (500)
frequencies is thinned to 500 evenly spaced points of its grid (the default 1451-point grid: every
third frequency), which keeps logging them under 0.2 s; ``result.nc`` holds the whole curve.
Values that are not finite are left out.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from typing import Any

__all__ = ["MAIN_CURVES", "EXPERIMENT_TAGS", "COMPUTE_SECONDS", "metric_name", "unit_suffix", "main_variables",
           "curve_histories", "tracked_metrics", "MAX_POINTS", "metric_points", "where_logged", "experiment_id"]

#: study -> its main curves (Dataset variables), the first the default of ``railfw-compare``
MAIN_CURVES = {
    "receptance": ("receptance", "decay_rate"),
    "excitation_comparison": ("receptance", "decay_rate"),
    "calibration": ("receptance",),
    "dispersion": ("decay_rate_per_wave",),
    "random_track": ("receptance_level_mean", "decay_rate_mean"),
    "roughness_response": ("contact_force", "rail_response"),
    "train_noise": ("sound_power_level",),
    "pass_by": ("sound_power_level",),
}
#: tags of an experiment railfw creates: MLflow 3's UI opens it on its runs table, not in GenAI mode
EXPERIMENT_TAGS = {"mlflow.experimentKind": "custom_model_development"}
#: metric: wall time of the study's computation, s
COMPUTE_SECONDS = "compute_seconds"
#: extra dimensions up to this size give one history per entry; larger ones are not logged as curves
_MAX_CURVES = 8
#: points per history at most: a longer curve is thinned to evenly spaced points of its grid
MAX_POINTS = 500

#: (pattern on railfw's metric name, unit suffix); the first match wins, None: no unit (kept as is)
_RULES: tuple[tuple[str, str | None], ...] = (
    (r"(_db|_dba|_hz|_seconds)$", None),  # already carries its unit
    (r"^(fitted|standard_error)\.", None),  # a calibrated parameter: the unit of its config key
    (r"^tdr_meets_", None),  # a verdict, 1 or 0
    (r"(^|_)frequency($|_)", "hz"),
    (r"^tdr_|decay_rate", "db_per_m"),
    (r"level_a|transit_exposure_level", "dba"),
    (r"level|prominence|_difference_", "db"),
    (r"stiffness", "n_per_m"),
    (r"modulus", "n_per_m2"),
    (r"preload", "n"),
    (r"deflection", "m"),
    (r"contact_force", "n_per_m"),
)
#: a variable's ``units`` attribute -> metric-name suffix
_UNITS = {"Hz": "hz", "dB/m": "db_per_m", "dB": "db", "dB(A)": "dba", "m/N": "m_per_n", "N/m": "n_per_m",
          "N": "n", "m": "m", "deg": "deg", "1": "", "N/m^2": "n_per_m2", "m^2/N^2": "m2_per_n2", "W": "w"}


def metric_name(name: str) -> str:
    """The MLflow name of railfw's metric ``name``: with its unit appended (see the module's text)."""
    for pattern, suffix in _RULES:
        if re.search(pattern, name):
            return name if suffix is None else f"{name}_{suffix}"
    return name


def unit_suffix(units: str) -> str:
    """Metric-name suffix of a ``units`` attribute: ``dB/m`` -> ``db_per_m``, ``dB re 1 m/N`` -> ``db``, ..."""
    units = str(units).strip()
    if units in _UNITS:
        return _UNITS[units]
    if units.startswith("dB(A)"):
        return "dba"
    if units.startswith("dB"):
        return "db"
    return re.sub(r"[^a-z0-9]+", "_", units.lower().replace("/", "_per_")).strip("_")


def main_variables(ds: Any) -> list[str]:
    """The main curves of the result ``ds``: :data:`MAIN_CURVES` of its study that it holds, else its
    first variable over frequency."""
    study = str(ds.attrs.get("study", "receptance"))
    found = [v for v in MAIN_CURVES.get(study, ()) if v in ds.data_vars]
    if found:
        return found
    return [v for v in ds.data_vars if "frequency" in ds[v].dims][:1]


def _axis(da: Any) -> str | None:
    return next((d for d in ("frequency", "band") if d in da.dims), None)


def curve_histories(ds: Any) -> dict[str, dict[int, float]]:
    """``curve/<name>`` -> {step (Hz, rounded): value} of each main curve of ``ds`` (module text)."""
    import numpy as np

    out: dict[str, dict[int, float]] = {}
    for variable in main_variables(ds):
        da = ds[variable]
        axis = _axis(da)
        if axis is None:
            continue
        others = [d for d in da.dims if d != axis]
        if len(others) > 1 or (others and da.sizes[others[0]] > _MAX_CURVES):
            continue
        level = np.iscomplexobj(da.values)
        suffix = "db" if level else unit_suffix(da.attrs.get("units", ""))
        steps = np.rint(np.asarray(da[axis].values, dtype=float)).astype(np.int64)
        keep = np.unique(np.linspace(0, steps.size - 1, min(steps.size, MAX_POINTS)).round().astype(int))
        entries = [(None, da)] if not others else [(str(label), da.isel({others[0]: i}))
                                                   for i, label in enumerate(da[others[0]].values)]
        for label, part in entries:
            values = np.asarray(part.transpose(axis).values)[keep]
            if level:
                with np.errstate(divide="ignore"):
                    values = 20.0 * np.log10(np.abs(values))
            values = values.astype(float)
            name = "_".join(x for x in ("curve/" + variable, label, suffix) if x)
            history: dict[int, float] = {}
            for step, value in zip(steps[keep].tolist(), values.tolist(), strict=True):
                if step not in history and np.isfinite(value):
                    history[step] = value
            if history:
                out[re.sub(r"[^\w./ -]", "_", name)] = history
    return out


def tracked_metrics(metrics: Mapping[str, float], ds: Any, compute_seconds: float) -> dict[Any, float]:
    """What MLflow gets of a run: ``metrics`` under :func:`metric_name`, :data:`COMPUTE_SECONDS`,
    and the main curves as ``(name, step)`` keys (read by :func:`metric_points`)."""
    out: dict[Any, float] = {metric_name(k): float(v) for k, v in metrics.items()}
    out[COMPUTE_SECONDS] = float(compute_seconds)
    try:
        histories = curve_histories(ds)
    except Exception:  # noqa: BLE001 - a study's odd variable never costs the run its tracking
        histories = {}
    for name, history in histories.items():
        for step, value in history.items():
            out[(name, step)] = value
    return out


def metric_points(metrics: Mapping[Any, float]) -> Iterator[tuple[str, float, int]]:
    """(name, value, step) of each metric: a ``(name, step)`` key is a point of a history, a name step 0."""
    for key, value in metrics.items():
        if isinstance(key, tuple):
            yield str(key[0]), float(value), int(key[1])
        else:
            yield str(key), float(value), 0


def experiment_id(uri: str, experiment: str) -> str | None:
    """The id of ``experiment`` in the sqlite store ``uri`` (read directly, no MLflow import), or
    None where it cannot be read (a server, a missing store)."""
    import sqlite3
    from pathlib import Path

    if not uri.startswith("sqlite:///"):
        return None
    db = Path(uri[len("sqlite:///"):])
    if not db.exists():
        return None
    try:
        with sqlite3.connect(f"{db.as_uri()}?mode=ro", uri=True, timeout=5) as con:
            row = con.execute("SELECT experiment_id FROM experiments WHERE name = ?", (experiment,)).fetchone()
    except sqlite3.Error:
        return None
    return None if row is None else str(row[0])


def where_logged(uri: str, experiment: str, run_name: str, what: str = "run", ident: str | None = None,
                 run_id: str | None = None) -> str:
    """Two lines: where the run went, and how to browse it (the ``mlflow ui`` command for a sqlite
    store; the runs table of the experiment, which MLflow 3's UI shows at ``#/experiments/<id>/runs``).
    ``ident``: the experiment's id where known (else read from a sqlite store); ``run_id``: the run's,
    where known (a sweep's: then also the ``railfw-compare`` command of its jobs)."""
    from railfw.config.resolve import strip_userinfo

    shown = strip_userinfo(uri)
    ident = ident or experiment_id(uri, experiment)
    page = f"#/experiments/{ident}/runs" if ident else "#/experiments (then the experiment, Runs)"
    first = f"MLflow: {what} '{run_name}'{f' (id {run_id})' if run_id else ''} in experiment '{experiment}' of {shown}"
    if run_id and what == "sweep run":
        first += f"\n  compare its jobs: railfw-compare {run_id}"
    if uri.startswith("sqlite:"):
        import importlib.util

        extra = "" if importlib.util.find_spec("flask") else "   (mlflow ui needs the ui extra: pip install 'railfw[ui]')"
        return (f"{first}\n  browse: mlflow ui --backend-store-uri {shown}   then open "
                f"http://127.0.0.1:5000/{page}{extra}")
    return f"{first}\n  browse: {shown.rstrip('/')}/{page}"
