"""Print thesis Table 8.2 from the MLflow runs of the ``thesis/tab8_2`` multirun, beside the thesis's numbers.

    python -m railfw.app.table8_2 <experiment> [--runs-dir DIR | --uri URI]

Each finished train_noise run is a cell, identified by its params: the pad (``track.pad.stiffness``:
68.8 / 270 / 1191 MN/m), the position (``track.support``, ``study.excitation``, ``study.wheel_load``:
A above a sleeper, B mid-span, C continuous, A* 125 kN), the track type (``vehicle.preload``,
``study.passive_wheels``: I-IV). Values: the metrics ``sound_power_level_a_rail_dba`` and
``sound_power_level_a_sleeper_dba`` (runs logged before MLflow's names carried units: without
``_dba``), printed "rail (sleeper)" in dB(A) re 1e-12 W; the newest run of a
cell wins. MLflow is read through :func:`railfw.app.tracking.finished_runs`.

Under the table the printer says what differs from the thesis (:func:`format_notes`): the velocity
convention (``study.velocity_convention``; the thesis's ``thesis_peak`` puts every band power 3.0 dB
lower), the roughness (``study.roughness.wheel`` / ``rail``), the radiation models
(``study.radiation.rail`` with ``study.foot_share``, ``study.radiation.sleeper``) -- read from each
cell's run params (:func:`settings_of`) -- and the mean offset railfw - thesis per component.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["THESIS_TABLE_8_2", "THESIS_SETTINGS", "PADS", "POSITIONS", "TYPES", "SHOWN_DEFAULTS", "cell_of",
           "cells_from_runs", "settings_of", "settings_from_runs", "offsets", "format_notes", "format_table", "main"]

#: pad name -> unloaded dynamic pad stiffness, N/m (conf/track/preload/*_pad.yaml)
PADS = {"soft": 68.8e6, "medium": 270e6, "stiff": 1191e6}
POSITIONS = ("A", "A*", "B", "C")
TYPES = ("I", "II", "III", "IV")
#: thesis Table 8.2: (pad, position, type) -> (rail, sleeper), dB(A) re 1e-12 W; A*: 125 kN per wheel
THESIS_TABLE_8_2: dict[tuple[str, str, str], tuple[float, float]] = {}
_ROWS = {
    ("soft", "A"): [(120.0, 93.3), (118.9, 96.3), (120.9, 93.1), (119.4, 96.9)],
    ("soft", "A*"): [None, (117.0, 99.0), None, (116.9, 98.9)],
    ("soft", "B"): [(119.9, 93.0), (118.8, 95.4), (120.2, 93.0), (118.4, 96.1)],
    ("soft", "C"): [(119.7, 93.3), (117.0, 97.3), (120.1, 93.3), (117.0, 97.4)],
    ("medium", "A"): [(116.7, 98.5), (115.4, 99.6), (117.0, 98.6), (115.5, 99.7)],
    ("medium", "A*"): [None, (114.6, 100.2), None, (114.6, 100.3)],
    ("medium", "B"): [(117.9, 97.5), (115.8, 97.7), (116.7, 97.5), (115.2, 98.0)],
    ("medium", "C"): [(115.4, 97.8), (112.5, 98.8), (115.4, 97.9), (112.5, 98.9)],
    ("stiff", "A"): [(111.5, 102.9), (110.5, 102.5), (111.5, 102.9), (110.5, 102.5)],
    ("stiff", "A*"): [None, (109.9, 102.7), None, (109.9, 102.7)],
    ("stiff", "B"): [(113.0, 99.1), (112.1, 98.9), (112.4, 99.0), (111.9, 98.9)],
    ("stiff", "C"): [(107.6, 100.8), (106.2, 100.1), (107.6, 100.8), (106.3, 100.1)],
}
for (_pad, _pos), _values in _ROWS.items():
    for _type, _value in zip(TYPES, _values, strict=True):
        if _value is not None:
            THESIS_TABLE_8_2[(_pad, _pos, _type)] = _value


#: what the thesis used (sec. 8.4.3-8.4.4), printed in brackets under the table beside railfw's settings
THESIS_SETTINGS = {
    "velocity_convention": "radiation data for 1 m/s peak velocity amplitude with mean-square sums, "
                           "study.velocity_convention=thesis_peak",
    "roughness": "cast-iron block-braked wheel, smooth rail (Fig. 8.13, not in the text)",
    "rail_radiation": "TWINS data of the UIC 60 rail (Fig. 8.14, not in the text)",
    "sleeper_radiation": "TWINS sleeper radiation, eq. 8.7-8.8 (Fig. 8.14)",
}
#: model parameters a run's params leave out (the model's default) that the notes show
#: (``railfw.models.radiation.cylinder.CylinderRail``: radius 0.08 m)
SHOWN_DEFAULTS = {"cylinder": {"radius": "0.08"}}
#: the settings of a cell that the notes compare with the thesis (keys of :func:`settings_of`)
_SETTING_LABELS = {
    "velocity_convention": "velocity convention", "roughness_wheel": "wheel roughness",
    "roughness_rail": "rail roughness", "rail_radiation": "rail radiation", "foot_share": "foot share",
    "sleeper_radiation": "sleeper radiation",
}


def _true(value: Any) -> bool:
    return str(value).strip().lower() == "true"


def cell_of(params: Mapping[str, str]) -> tuple[str, str, str] | None:
    """(pad, position, type) of a run's params, or None if it is not a Table 8.2 cell."""
    if params.get("study.name") != "train_noise":
        return None
    try:
        stiffness = float(params["track.pad.stiffness"])
        load = float(params.get("study.wheel_load") or 0.0)
    except (KeyError, ValueError):
        return None
    pad = next((name for name, k in PADS.items() if abs(stiffness - k) <= 1e-6 * k), None)
    if pad is None:
        return None
    if params.get("track.support") == "continuous":
        position = "C"
    else:
        position = "A" if params.get("study.excitation") == "sleeper" else "B"
    if abs(load - 125e3) < 1.0:
        position = "A*" if position == "A" else f"{position}*"
    elif abs(load - 75e3) >= 1.0:
        return None
    kind = {(False, False): "I", (True, False): "II", (False, True): "III", (True, True): "IV"}[
        (_true(params.get("vehicle.preload")), _true(params.get("study.passive_wheels")))]
    return pad, position, kind


def _levels(metrics: Mapping[str, float]) -> tuple[float, float] | None:
    """(rail, sleeper) dB(A) of a run's MLflow metrics: the names with ``_dba``, else the older ones."""
    for suffix in ("_dba", ""):
        rail, sleeper = f"sound_power_level_a_rail{suffix}", f"sound_power_level_a_sleeper{suffix}"
        if rail in metrics and sleeper in metrics:
            return float(metrics[rail]), float(metrics[sleeper])
    return None


def cells_from_runs(runs: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str, str], tuple[float, float]]:
    """Cell -> (rail, sleeper) dB(A) from runs ordered newest first (the first run of a cell wins)."""
    cells: dict[tuple[str, str, str], tuple[float, float]] = {}
    for run in runs:
        cell = cell_of(run["params"])
        metrics = run["metrics"]
        if cell is None or cell in cells:
            continue
        levels = _levels(metrics)
        if levels is not None:
            cells[cell] = levels
    return cells


def _node(params: Mapping[str, str], key: str) -> str:
    """A plugin node of the flattened params as "model k=v ...": "none" for null, "?" when not logged."""
    if str(params.get(key, "")).strip().lower() in ("none", "null"):
        return "none"
    prefix = f"{key}."
    values = {k[len(prefix):]: str(v) for k, v in params.items()
              if k.startswith(prefix) and str(v).strip().lower() not in ("none", "null")}
    model = values.pop("model", None)
    if model is None:
        return "?" if not values else " ".join(f"{k}={v}" for k, v in sorted(values.items()))
    shown = [f"{k}={v}" for k, v in sorted(values.items())]
    shown += [f"{k}={v} (default)" for k, v in SHOWN_DEFAULTS.get(model, {}).items() if k not in values]
    return " ".join([model, *shown])


def settings_of(params: Mapping[str, str]) -> dict[str, str]:
    """The settings of a train_noise run that the thesis's Table 8.2 fixed differently, from its params.

    Keys: ``velocity_convention`` (``mean_square`` for a run from before the setting existed),
    ``roughness_wheel``, ``roughness_rail``, ``rail_radiation``, ``sleeper_radiation`` (plugin nodes as
    "model k=v": "none" for a null node, "?" for one not logged) and ``foot_share``. The train_noise
    Dataset carries the same as attrs (``velocity_convention``, ``roughness_wheel``, ...).
    """
    return {
        "velocity_convention": str(params.get("study.velocity_convention") or "mean_square"),
        "roughness_wheel": _node(params, "study.roughness.wheel"),
        "roughness_rail": _node(params, "study.roughness.rail"),
        "rail_radiation": _node(params, "study.radiation.rail"),
        "foot_share": str(params.get("study.foot_share", "?")),
        "sleeper_radiation": _node(params, "study.radiation.sleeper"),
    }


def settings_from_runs(runs: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str, str], dict[str, str]]:
    """Cell -> :func:`settings_of` its run, the run :func:`cells_from_runs` takes (newest first)."""
    settings: dict[tuple[str, str, str], dict[str, str]] = {}
    for run in runs:
        cell = cell_of(run["params"])
        metrics = run["metrics"]
        if cell is None or cell in settings:
            continue
        if _levels(metrics) is not None:
            settings[cell] = settings_of(run["params"])
    return settings


def offsets(cells: Mapping[tuple[str, str, str], tuple[float, float]]) -> dict[str, tuple[float, float, int]]:
    """Component (rail, sleeper) -> (mean, standard deviation, count) of railfw - thesis over the thesis's cells."""
    shared = [key for key in THESIS_TABLE_8_2 if key in cells]
    result = {}
    for index, component in enumerate(("rail", "sleeper")):
        diffs = [cells[key][index] - THESIS_TABLE_8_2[key][index] for key in shared]
        if not diffs:
            continue
        mean = sum(diffs) / len(diffs)
        sd = (sum((d - mean) ** 2 for d in diffs) / len(diffs)) ** 0.5
        result[component] = (mean, sd, len(diffs))
    return result


def _peak_convention_db() -> float:
    """How much lower ``thesis_peak`` puts every band power than ``mean_square`` (10 lg 2 = 3.0 dB)."""
    import math

    from railfw.studies.train_noise import VELOCITY_CONVENTIONS

    return 10.0 * math.log10(VELOCITY_CONVENTIONS["mean_square"] / VELOCITY_CONVENTIONS["thesis_peak"])


def _values(settings: Mapping[Any, Mapping[str, str]], key: str) -> str:
    """One setting over the cells: the value, or each value with its count when the cells differ."""
    counts: dict[str, int] = {}
    for cell in settings.values():
        counts[cell.get(key, "?")] = counts.get(cell.get(key, "?"), 0) + 1
    if len(counts) == 1:
        return next(iter(counts))
    return ", ".join(f"{value} ({n} cells)" for value, n in sorted(counts.items(), key=lambda item: -item[1]))


def format_notes(cells: Mapping[tuple[str, str, str], tuple[float, float]],
                 settings: Mapping[tuple[str, str, str], Mapping[str, str]] | None = None) -> str:
    """What differs from the thesis, printed under the table: settings (railfw [thesis]) and the mean offsets."""
    lines = ["What differs from the thesis (railfw's settings of these cells [the thesis's]):"]
    db = _peak_convention_db()
    convention = _values(settings, "velocity_convention") if settings else "?"
    if settings:
        shown = {"mean_square": f"mean_square, railfw's consistent form (thesis_peak puts every rail and sleeper "
                                f"band power {db:.1f} dB lower)",
                 "thesis_peak": f"thesis_peak, as the thesis (every rail and sleeper band power {db:.1f} dB below "
                                "mean_square)"}.get(convention, convention)
        lines.append(f"  velocity convention: {shown} [thesis: {THESIS_SETTINGS['velocity_convention']}]")
        lines.append(f"  roughness: wheel {_values(settings, 'roughness_wheel')}, rail "
                     f"{_values(settings, 'roughness_rail')} [thesis: {THESIS_SETTINGS['roughness']}]")
        lines.append(f"  rail radiation: {_values(settings, 'rail_radiation')}, foot share "
                     f"{_values(settings, 'foot_share')} [thesis: {THESIS_SETTINGS['rail_radiation']}]")
        lines.append(f"  sleeper radiation: {_values(settings, 'sleeper_radiation')} "
                     f"[thesis: {THESIS_SETTINGS['sleeper_radiation']}]")
        mixed = [label for key, label in _SETTING_LABELS.items() if "cells)" in _values(settings, key)]
        if mixed:
            lines.append(f"  the cells differ in {', '.join(mixed)}: the offsets below mix them")
    else:
        lines.append("  settings not read (no runs given)")
    found = offsets(cells)
    if found:
        parts = [f"{component} {mean:+.1f} dB(A) (sd {sd:.1f})" for component, (mean, sd, _) in found.items()]
        count = next(iter(found.values()))[2]
        line = f"Mean offset railfw - thesis over {count} cells: {', '.join(parts)}"
        if convention == "mean_square":  # the convention shifts every cell alike
            line += "; with thesis_peak " + ", ".join(f"{component} {mean - db:+.1f}"
                                                      for component, (mean, _, _) in found.items())
        lines.append(line + ".")
    else:
        lines.append("Mean offset railfw - thesis: no cell of the thesis's table.")
    return "\n".join(lines)


def _pair(value: tuple[float, float] | None) -> str:
    return "" if value is None else f"{value[0]:.1f} ({value[1]:.1f})"


def format_table(cells: Mapping[tuple[str, str, str], tuple[float, float]],
                 settings: Mapping[tuple[str, str, str], Mapping[str, str]] | None = None) -> str:
    """Table 8.2's layout: one row per pad and position, rail (sleeper) per track type, railfw above the thesis;
    under it :func:`format_notes` (what differs from the thesis, the mean offsets)."""
    width = 15
    lines = [
        "A-weighted sound power over a wagon length, dB(A) re 1e-12 W: rail (sleeper). A above a sleeper, "
        "B mid-span, C continuous, A* 125 kN wheels; I none, II preload, III wheels, IV both.",
        f"{'pad':<7}{'pos':<4}{'':<8}" + "".join(f"{t:>{width}}" for t in TYPES),
    ]
    for pad in PADS:
        for position in POSITIONS:
            ours = [cells.get((pad, position, t)) for t in TYPES]
            thesis = [THESIS_TABLE_8_2.get((pad, position, t)) for t in TYPES]
            if not any(ours) and not any(thesis):
                continue
            lines.append(f"{pad:<7}{position:<4}{'railfw':<8}" + "".join(f"{_pair(v):>{width}}" for v in ours))
            lines.append(f"{'':<11}{'thesis':<8}" + "".join(f"{_pair(v):>{width}}" for v in thesis))
    found = sum(1 for key in cells if key in THESIS_TABLE_8_2)
    lines.append(f"{len(cells)} cells from MLflow ({found} of the thesis's {len(THESIS_TABLE_8_2)}).")
    lines.append(format_notes(cells, settings))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m railfw.app.table8_2", description=__doc__.splitlines()[0])
    parser.add_argument("experiment", help="MLflow experiment of the multirun (tracking.experiment)")
    parser.add_argument("--runs-dir", default=None,
                        help="runs directory holding mlflow.db (default: $RAILFW_RUNS_DIR or runs)")
    parser.add_argument("--uri", default=None, help="tracking URI (overrides --runs-dir)")
    args = parser.parse_args(argv)
    import os

    from railfw.app import tracking

    runs_dir = args.runs_dir or os.environ.get("RAILFW_RUNS_DIR", "runs")
    uri = tracking.resolve_uri({"uri": args.uri}, runs_dir)
    runs = tracking.finished_runs(uri, args.experiment)
    if not runs:
        print(f"no finished runs in experiment {args.experiment!r} at {uri}", file=sys.stderr)
        return 1
    print(format_table(cells_from_runs(runs), settings_from_runs(runs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
