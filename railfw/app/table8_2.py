"""Print thesis Table 8.2 from the MLflow runs of the ``thesis/tab8_2`` multirun, beside the thesis's numbers.

    python -m railfw.app.table8_2 <experiment> [--runs-dir DIR | --uri URI]

Each finished train_noise run is a cell, identified by its params: the pad (``track.pad.stiffness``:
68.8 / 270 / 1191 MN/m), the position (``track.support``, ``study.excitation``, ``study.wheel_load``:
A above a sleeper, B mid-span, C continuous, A* 125 kN), the track type (``vehicle.preload``,
``study.passive_wheels``: I-IV). Values: the metrics ``sound_power_level_a_rail`` and
``sound_power_level_a_sleeper``, printed "rail (sleeper)" in dB(A) re 1e-12 W; the newest run of a
cell wins. MLflow is read through :func:`railfw.app.tracking.finished_runs`.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["THESIS_TABLE_8_2", "PADS", "POSITIONS", "TYPES", "cell_of", "cells_from_runs", "format_table", "main"]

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


def cells_from_runs(runs: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str, str], tuple[float, float]]:
    """Cell -> (rail, sleeper) dB(A) from runs ordered newest first (the first run of a cell wins)."""
    cells: dict[tuple[str, str, str], tuple[float, float]] = {}
    for run in runs:
        cell = cell_of(run["params"])
        metrics = run["metrics"]
        if cell is None or cell in cells:
            continue
        if "sound_power_level_a_rail" in metrics and "sound_power_level_a_sleeper" in metrics:
            cells[cell] = (float(metrics["sound_power_level_a_rail"]), float(metrics["sound_power_level_a_sleeper"]))
    return cells


def _pair(value: tuple[float, float] | None) -> str:
    return "" if value is None else f"{value[0]:.1f} ({value[1]:.1f})"


def format_table(cells: Mapping[tuple[str, str, str], tuple[float, float]]) -> str:
    """Table 8.2's layout: one row per pad and position, rail (sleeper) per track type, railfw above the thesis."""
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
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m railfw.app.table8_2", description=__doc__.splitlines()[0])
    parser.add_argument("experiment", help="MLflow experiment of the multirun (tracking.experiment)")
    parser.add_argument("--runs-dir", default=None, help="runs directory holding mlflow.db (default: $RAILFW_RUNS_DIR or runs)")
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
    print(format_table(cells_from_runs(runs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
