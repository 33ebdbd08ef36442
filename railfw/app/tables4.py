"""Print thesis Tables 4.3-4.6 (preloads and dynamic stiffnesses under one wheel) from a ``preload`` run,
railfw's value beside the thesis's.

    railfw-table tab4_3 [--result runs/<date>/<time>/result.nc | --experiment NAME --runs-dir DIR | --uri URI]
    railfw-table tab8_2 <experiment> [--runs-dir DIR | --uri URI]     (Table 8.2: railfw.app.table8_2)

The run is one of the presets ``+experiment=thesis/tab4_3`` ... ``tab4_6`` (``study=preload``, one wheel,
both support layouts, soft / medium / stiff static ballast, L = 4 m): its ``result.nc``, given as a file
or taken from the newest FINISHED MLflow run of the experiment (default ``thesis/<table>``, then
``preload`` and ``railfw``) whose params are a preload study under the table's wheel load. Tables
4.3 / 4.4: pad and ballast preloads (kN) under 75 / 125 kN; 4.5 / 4.6:
dynamic pad and ballast stiffnesses (MN/m). Rows: supports 0-5 with the load above a sleeper, 1-6 with
it at mid-span (Fig. 4.8), as the thesis lists them; each cell "railfw [thesis]". Under the table: the
largest and median differences (kN, or % for stiffnesses) and the settings of the run (domain
length, method, E I, pad ratio) -- docs/theory/preload.md section 6 gives the same comparison.
"""

from __future__ import annotations

import argparse
import ast
import os
import statistics
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["TABLES", "CLASSES", "LAYOUTS", "THESIS_TABLES_4", "CORRECTIONS", "table_cells", "difference_unit",
           "cell_differences", "class_differences", "format_table", "result_from_runs", "main", "console_main"]

CLASSES = ("soft", "medium", "stiff")
#: ``study.excitations`` value -> (title, the thesis's support numbers n)
LAYOUTS: dict[str, tuple[str, tuple[int, ...]]] = {
    "sleeper": ("load above a sleeper (support n at n d)", (0, 1, 2, 3, 4, 5)),
    "midspan": ("load at mid-span (support n at (n - 1/2) d)", (1, 2, 3, 4, 5, 6)),
}
#: table -> (wheel load N, title, ((variable, short name), ...), unit, scale from SI)
TABLES: dict[str, tuple[float, str, tuple[tuple[str, str], ...], str, float]] = {
    "tab4_3": (75e3, "Table 4.3: pad and ballast preloads under one 75 kN wheel",
               (("pad_preload", "pad"), ("ballast_preload", "ballast")), "kN", 1e-3),
    "tab4_4": (125e3, "Table 4.4: pad and ballast preloads under one 125 kN wheel",
               (("pad_preload", "pad"), ("ballast_preload", "ballast")), "kN", 1e-3),
    "tab4_5": (75e3, "Table 4.5: dynamic pad and ballast stiffnesses under one 75 kN wheel",
               (("pad_stiffness", "pad"), ("ballast_stiffness", "ballast")), "MN/m", 1e-6),
    "tab4_6": (125e3, "Table 4.6: dynamic pad and ballast stiffnesses under one 125 kN wheel",
               (("pad_stiffness", "pad"), ("ballast_stiffness", "ballast")), "MN/m", 1e-6),
}

#: thesis Tables 4.3-4.6: (wheel load N, layout) -> variable -> class -> the six supports' values (kN, MN/m)
THESIS_TABLES_4: dict[tuple[float, str], dict[str, dict[str, tuple[float, ...]]]] = {
    (75e3, "sleeper"): {
        "pad_preload": {"soft": (43.84, 36.86, 28.46, 23.28, 20.96, 20.30),
                        "medium": (45.66, 37.28, 27.94, 22.67, 20.54, 20.08),
                        "stiff": (46.88, 37.47, 27.54, 22.33, 20.41, 20.13)},
        "ballast_preload": {"soft": (25.34, 18.36, 9.96, 4.78, 2.46, 1.80),
                            "medium": (27.16, 18.78, 9.44, 4.17, 2.04, 1.58),
                            "stiff": (28.38, 18.97, 9.04, 3.83, 1.91, 1.63)},
        "pad_stiffness": {"soft": (161.4, 119.7, 86.9, 73.2, 69.8, 68.7),
                          "medium": (174.4, 121.9, 85.3, 72.3, 69.1, 68.3),
                          "stiff": (183.7, 122.9, 84.1, 71.8, 68.8, 68.4)},
        "ballast_stiffness": {"soft": (360.6, 323.9, 264.1, 206.8, 165.8, 149.3),
                              "medium": (369.0, 326.3, 259.4, 197.5, 155.8, 142.9),
                              "stiff": (374.5, 327.4, 255.7, 192.1, 152.3, 144.6)},
    },
    (75e3, "midspan"): {
        "pad_preload": {"soft": (41.54, 32.34, 25.45, 21.84, 20.50, 20.27),
                        "medium": (42.86, 32.13, 24.81, 21.31, 20.18, 20.12),
                        "stiff": (43.71, 31.90, 24.40, 21.08, 20.14, 20.26)},
        "ballast_preload": {"soft": (23.04, 13.84, 6.95, 3.34, 2.00, 1.77),
                            "medium": (24.36, 13.63, 6.31, 2.81, 1.68, 1.62),
                            "stiff": (25.21, 13.40, 5.90, 2.58, 1.64, 1.76)},
        "pad_stiffness": {"soft": (146.7, 99.6, 78.0, 71.0, 69.0, 68.6),
                          "medium": (155.1, 98.9, 76.1, 70.2, 68.5, 68.4),
                          "stiff": (160.5, 98.1, 74.9, 69.9, 68.4, 68.6)},
        "ballast_stiffness": {"soft": (349.3, 294.8, 234.2, 183.4, 154.6, 148.4),
                              "medium": (355.9, 293.2, 226.9, 173.3, 146.0, 144.2),
                              "stiff": (360.0, 291.6, 221.9, 168.3, 144.9, 148.2)},
    },
    (125e3, "sleeper"): {
        "pad_preload": {"soft": (63.01, 48.20, 32.51, 24.36, 21.02, 20.16),
                        "medium": (67.52, 48.39, 31.21, 23.36, 20.48, 19.96),
                        "stiff": (71.14, 48.07, 30.26, 22.79, 20.29, 20.03)},
        "ballast_preload": {"soft": (44.51, 29.70, 14.01, 5.86, 2.52, 1.66),
                            "medium": (49.02, 29.89, 12.71, 4.86, 1.98, 1.46),
                            "stiff": (52.64, 29.57, 11.76, 4.29, 1.79, 1.53)},
        "pad_stiffness": {"soft": (376.3, 193.6, 100.2, 74.8, 69.8, 68.5),
                          "medium": (473.7, 195.0, 95.7, 73.3, 69.0, 68.2),
                          "stiff": (551.1, 192.6, 92.6, 72.4, 68.7, 68.3)},
        "ballast_stiffness": {"soft": (435.1, 380.2, 296.0, 221.3, 167.1, 145.3),
                              "medium": (449.3, 381.0, 286.5, 207.9, 154.1, 139.2),
                              "stiff": (460.1, 379.6, 279.2, 199.5, 149.1, 141.5)},
    },
    (125e3, "midspan"): {
        "pad_preload": {"soft": (58.07, 39.32, 27.67, 22.25, 20.40, 20.14),
                        "medium": (60.92, 38.25, 26.46, 21.48, 20.04, 20.07),
                        "stiff": (62.89, 37.27, 25.67, 21.13, 19.99, 20.24)},
        "ballast_preload": {"soft": (39.57, 20.82, 9.17, 3.75, 1.90, 1.64),
                            "medium": (42.42, 19.75, 7.96, 2.98, 1.54, 1.57),
                            "stiff": (44.39, 18.77, 7.17, 2.63, 1.49, 1.74)},
        "pad_stiffness": {"soft": (330.2, 132.8, 84.5, 71.6, 68.8, 68.4),
                          "medium": (357.5, 127.1, 81.0, 70.5, 68.3, 68.3),
                          "stiff": (375.2, 121.9, 78.6, 69.9, 68.2, 68.6)},
        "ballast_stiffness": {"soft": (418.3, 337.7, 256.9, 190.7, 152.0, 144.8),
                              "medium": (428.1, 331.8, 245.1, 176.7, 141.9, 142.6),
                              "stiff": (434.7, 326.3, 236.7, 169.4, 140.3, 147.7)},
    },
}
#: entries of the printed tables corrected above, (table, layout, variable, class, support) -> the printed value
CORRECTIONS: dict[tuple[str, str, str, str, int], float] = {("tab4_3", "sleeper", "ballast_preload", "stiff", 2): 9.38}

#: a cell: (layout, variable, class, support) -> (railfw or None, thesis or None), in the table's unit
Cells = dict[tuple[str, str, str, int], tuple[float | None, float | None]]


def table_cells(name: str, ds: Any | None) -> Cells:
    """The cells of table ``name`` from the preload Dataset ``ds`` (None: the thesis's values only).

    Raises ValueError naming what does not fit: not a preload result, another wheel load."""
    load, _, variables, _, scale = TABLES[name]
    present: dict[str, set[str]] = {"ballast_class": set(), "excitation": set()}
    if ds is not None:
        if ds.attrs.get("study") != "preload":
            raise ValueError(f"not a preload study's result (study={ds.attrs.get('study')!r}); run "
                             f"railfw +experiment=thesis/{name}")
        loads = [float(x) for x in _as_list(ds.attrs.get("wheel_loads"))]
        if len(loads) != 1 or abs(loads[0] - load) > 1.0:
            raise ValueError(f"wheel loads {loads} N: {TABLES[name][1].split(':')[0]} needs one wheel of "
                             f"{load / 1e3:g} kN (railfw +experiment=thesis/{name})")
        present = {dim: {str(v) for v in ds[dim].values} for dim in present}
    cells: Cells = {}
    for layout, (_, supports) in LAYOUTS.items():
        thesis = THESIS_TABLES_4[(load, layout)]
        for variable, _ in variables:
            for cls in CLASSES:
                ours: list[float | None] = [None] * len(supports)
                if ds is not None and cls in present["ballast_class"] and layout in present["excitation"]:
                    part = ds[variable].sel(ballast_class=cls, excitation=layout)
                    ours = [float(part.sel(support=n)) * scale if n in part["support"] else None for n in supports]
                for index, n in enumerate(supports):
                    cells[(layout, variable, cls, n)] = (ours[index], thesis[variable][cls][index])
    return cells


def _as_list(value: Any) -> list[Any]:
    if value is None:
        return []
    if isinstance(value, str):
        return list(ast.literal_eval(value))
    try:
        return list(value)
    except TypeError:
        return [value]


def _cell(pair: tuple[float | None, float | None], digits: int) -> str:
    ours, thesis = pair
    left = "-" if ours is None else f"{ours:.{digits}f}"
    return f"{left} [{thesis:.{digits}f}]" if thesis is not None else left


def difference_unit(name: str) -> str:
    """The unit of :func:`cell_differences` for table ``name``: ``kN`` (preloads) or ``%`` (stiffnesses)."""
    return "%" if TABLES[name][3] == "MN/m" else TABLES[name][3]


def cell_differences(name: str, cells: Cells) -> dict[tuple[str, str, str, int], float]:
    """railfw − thesis of each cell holding both values: kN for the preloads, per cent of the thesis's
    value for the dynamic stiffnesses (:func:`difference_unit`)."""
    relative = difference_unit(name) == "%"
    return {key: (ours / thesis - 1) * 100 if relative else ours - thesis
            for key, (ours, thesis) in cells.items() if ours is not None and thesis}


def class_differences(name: str, cells: Cells) -> list[dict[str, Any]]:
    """Per variable, ballast class and load position (``LAYOUTS``) with railfw values: ``largest`` (the
    signed railfw − thesis of largest size), its ``support``, ``median`` (of the sizes) over ``count``
    supports, in :func:`difference_unit`; keys also ``variable``, ``short``, ``class``, ``layout``."""
    found = cell_differences(name, cells)
    rows = []
    for variable, short in TABLES[name][2]:
        for cls in CLASSES:
            for layout in LAYOUTS:
                part = [(d, key[3]) for key, d in found.items() if key[:3] == (layout, variable, cls)]
                if not part:
                    continue
                largest, support = max(part, key=lambda item: abs(item[0]))
                rows.append({"variable": variable, "short": short, "class": cls, "layout": layout,
                             "largest": largest, "support": support,
                             "median": statistics.median(abs(d) for d, _ in part), "count": len(part)})
    return rows


def _differences(name: str, cells: Cells) -> list[str]:
    """Lines of the largest and median differences per variable (absolute, or relative for stiffnesses)."""
    _, _, variables, unit, _ = TABLES[name]
    relative = unit == "MN/m"
    every = cell_differences(name, cells)
    lines = []
    for variable, short in variables:
        found = [(d, key) for key, d in every.items() if key[1] == variable]
        if not found:
            continue
        worst, (layout, _, cls, n) = max(found, key=lambda item: abs(item[0]))
        median = statistics.median(abs(d) for d, _ in found)
        what = "%" if relative else f" {unit}"
        where = "above a sleeper" if layout == "sleeper" else "mid-span"
        lines.append(f"  {short}: largest |railfw - thesis| {abs(worst):.2f}{what} ({cls} ballast, {where}, "
                     f"support {n}), median {median:.2f}{what} over {len(found)} cells")
    return lines


def _settings(ds: Any) -> str:
    attrs = ds.attrs
    parts = [f"L = {attrs.get('preload_domain_length', '?')} m beyond the wheel",
             f"method {attrs.get('preload_method', '?')}",
             f"E I = {float(attrs.get('bending_stiffness', float('nan'))):.4g} N m^2",
             f"pad dynamic ratio {attrs.get('pad_dynamic_ratio', '?')}"]
    return "railfw's run: " + ", ".join(parts) + " [thesis: L = 4 m, exact, E I = 6.4e6 N m^2, ratio 3.6]"


def format_table(name: str, cells: Cells, ds: Any | None = None, source: str = "") -> str:
    """Table ``name`` in the thesis's layout: per load position, a row per support, a column per
    ballast class and variable, each cell "railfw [thesis]"; then the differences and the run's settings."""
    _, title, variables, unit, _ = TABLES[name]
    digits = 2 if unit == "kN" else 1
    width = 16
    lines = [f"Thesis {title} ({unit}), L = 4 m: railfw [thesis]" + (f" -- {source}" if source else "")]
    for layout, (heading, supports) in LAYOUTS.items():
        lines.append(f"{heading}:")
        lines.append(f"{'support':<8}" + "".join(f"{cls + ' ' + short:>{width}}"
                                                 for cls in CLASSES for _, short in variables))
        for n in supports:
            lines.append(f"{n:<8}" + "".join(f"{_cell(cells[(layout, variable, cls, n)], digits):>{width}}"
                                             for cls in CLASSES for variable, _ in variables))
    differences = _differences(name, cells)
    if differences:
        lines.append("railfw - thesis" + (" (relative)" if unit == "MN/m" else "") + ":")
        lines += differences
    else:
        lines.append("no railfw values (the thesis's only)")
    for (table, layout, variable, cls, n), printed in CORRECTIONS.items():
        if table == name:
            where = "above a sleeper" if layout == "sleeper" else "mid-span"
            shown = THESIS_TABLES_4[(TABLES[name][0], layout)][variable][cls][n]
            lines.append(f"Corrected: the thesis prints {printed:g} {unit} for the {cls} {variable.replace('_', ' ')} "
                         f"{where}, support {n}; shown is {shown:g}, "
                         "what its pad preload and Table 4.5 give (docs/theory/preload.md section 6)")
    if ds is not None:
        lines.append(_settings(ds))
    return "\n".join(lines)


def result_from_runs(name: str, uri: str, experiment: str, folder: Path) -> tuple[Path, str] | None:
    """``result.nc`` of the newest FINISHED preload run of ``experiment`` under the table's wheel load,
    downloaded into ``folder``, and the run's id; None if there is no such run."""
    from mlflow import MlflowClient

    from railfw.app import tracking

    load = TABLES[name][0]
    for run in tracking.finished_runs(uri, experiment):
        params = run["params"]
        if params.get("study.name") != "preload":
            continue
        try:
            loads = [float(x) for x in _as_list(params.get("vehicle.wheel_loads"))]
        except (ValueError, SyntaxError):
            continue
        if len(loads) == 1 and abs(loads[0] - load) <= 1.0:
            os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")  # a local file: no bar
            path = MlflowClient(tracking_uri=uri).download_artifacts(run["run_id"], "result.nc", str(folder))
            return Path(path), str(run["run_id"])
    return None


def main(argv: Sequence[str] | None = None) -> int:
    """``railfw-table <table> ...``: Tables 4.3-4.6 here; ``tab8_2 <experiment>`` by :mod:`railfw.app.table8_2`."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "tab8_2":
        from railfw.app import table8_2

        return table8_2.main(argv[1:])
    parser = argparse.ArgumentParser(prog="railfw-table", description=__doc__.replace("``", "").splitlines()[0],
                                     epilog="Table 8.2: railfw-table tab8_2 <experiment> [--runs-dir DIR | --uri URI]")
    parser.usage = "railfw-table {tab4_3,tab4_4,tab4_5,tab4_6} [options] | railfw-table tab8_2 <experiment> [options]"
    parser.add_argument("table", choices=sorted(TABLES), help="the thesis table")
    parser.add_argument("--result", default=None, help="a preload run's result.nc (instead of MLflow)")
    parser.add_argument("--experiment", default=None,
                        help="MLflow experiment (default: thesis/<table>, then preload and railfw, the names "
                             "tracking.experiment=auto gives)")
    parser.add_argument("--runs-dir", default=None,
                        help="runs directory holding mlflow.db (default: $RAILFW_RUNS_DIR or runs)")
    parser.add_argument("--uri", default=None, help="tracking URI (overrides --runs-dir)")
    parser.add_argument("--thesis", action="store_true", help="the thesis's values only (no run needed)")
    args = parser.parse_args(argv)
    if args.thesis:
        print(format_table(args.table, table_cells(args.table, None)))
        return 0
    from railfw.errors import ResultFileError
    from railfw.results.netcdf import open_result

    with tempfile.TemporaryDirectory(prefix="railfw-table-") as tmp:
        if args.result is not None:
            path, source = Path(args.result), args.result
        else:
            import os

            from railfw.app import tracking
            from railfw.config.resolve import strip_userinfo

            runs_dir = args.runs_dir or os.environ.get("RAILFW_RUNS_DIR", "runs")
            uri = tracking.resolve_uri({"uri": args.uri}, runs_dir)
            names = [args.experiment] if args.experiment else [f"thesis/{args.table}", "preload", "railfw"]
            found = next((hit for name in names if (hit := result_from_runs(args.table, uri, name, Path(tmp)))), None)
            if found is None:
                print(f"railfw-table: error: no finished preload run under {TABLES[args.table][0] / 1e3:g} kN in "
                      f"experiment {' or '.join(repr(n) for n in names)} at {strip_userinfo(uri)}"
                      f" (run: railfw +experiment=thesis/{args.table})", file=sys.stderr)
                return 1
            path, source = found[0], f"MLflow run {found[1]}"
        try:
            ds = open_result(path)
        except (ResultFileError, OSError) as exc:
            print(f"railfw-table: error: {exc}", file=sys.stderr)
            return 2
        try:
            cells = table_cells(args.table, ds)
        except ValueError as exc:
            print(f"railfw-table: error: {path}: {exc}", file=sys.stderr)
            return 2
        print(format_table(args.table, cells, ds, source))
        ds.close()
    return 0


def console_main() -> None:
    """The ``railfw-table`` command."""
    sys.exit(main())


if __name__ == "__main__":
    console_main()
