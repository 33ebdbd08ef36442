"""Support layouts: uniform, explicit (``track.positions``) or a surveyed CSV file (``track.layout_file``).

Positions are m from the excitation point (z = 0), like every position in railfw. A layout file
has a header line and the column ``position`` (m) and optionally ``pad_stiffness`` (N/m),
``pad_loss_factor``, ``sleeper_mass`` (kg), ``ballast_stiffness`` (N/m), ``ballast_loss_factor``;
missing columns take the ``track.*`` values. Every check names the key (and the file line). The
file is a regular UTF-8 text file of at most 16 MB (:func:`railfw.parameter_tables.read_text_file`),
and a layout (file or ``track.positions``) has at most :data:`MAX_SUPPORTS` supports, the cap of
``track.num_supports``; the checks are vectorised over the supports.

Irregular layouts and the periodic far field: the wave solver continues a layout beyond its ends
with the outermost support's values at the outermost spacing. :func:`with_mean_far_field` puts
one support of the *mean* track at the mean spacing beyond each end, so that the far field is the
mean uniform track (docs/theory/random_track.md#far-field).
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import plausibility
from railfw.errors import ConfigError, shortened
from railfw.interfaces import SupportValues
from railfw.parameter_tables import read_text_file

__all__ = [
    "LAYOUTS", "COLUMNS", "layout_kind", "explicit_positions", "read_layout_file", "check_positions",
    "check_column", "is_regular", "with_mean_far_field", "MAX_SUPPORTS",
]

LAYOUTS = ("uniform", "explicit", "file")
#: optional layout-file column (a SupportValues field) -> the config key whose limits apply
COLUMNS: dict[str, str] = {
    "pad_stiffness": "track.pad.stiffness",
    "pad_loss_factor": "track.pad.loss_factor",
    "sleeper_mass": "track.sleeper.mass",
    "ballast_stiffness": "track.ballast.stiffness",
    "ballast_loss_factor": "track.ballast.loss_factor",
}
#: relative deviation from the mean spacing below which a layout counts as uniformly spaced
REGULAR_TOLERANCE = 1e-9
#: most supports of an explicit or file layout: the upper bound of ``track.num_supports``
MAX_SUPPORTS = int(plausibility.LIMITS["track.num_supports"].reject[1])


def layout_kind(track: Mapping[str, Any]) -> str:
    """``track.layout`` (default ``uniform``), and refuses keys of the other kinds."""
    kind = track.get("layout") or "uniform"
    if kind not in LAYOUTS:
        raise ConfigError("track.layout", kind, f"must be one of {', '.join(LAYOUTS)}")
    if kind != "explicit" and track.get("positions") is not None:
        raise ConfigError("track.positions", track.get("positions"), "is read only with track.layout=explicit")
    if kind != "file" and track.get("layout_file") is not None:
        raise ConfigError("track.layout_file", track.get("layout_file"), "is read only with track.layout=file")
    return str(kind)


def check_positions(positions: NDArray, key: str, lines: list[int] | None = None) -> NDArray[np.float64]:
    """Refuse non-finite, unsorted or duplicate positions, implausible gaps, too few supports about z = 0.

    ``lines``: the file line of each position (messages name it). Gaps must lie in the refusal
    range of ``track.spacing`` (a layout in mm instead of m fails here).
    """
    z = np.asarray(positions, dtype=float)
    where = (lambda i: f"line {lines[i]}: ") if lines else (lambda i: f"entry {i}: ")
    if z.ndim != 1 or z.size < 2:
        raise ConfigError(key, positions if lines is None else str(key), "needs at least two supports")
    _check_count(z.size, key, positions if lines is None else "<file>")
    bad = np.flatnonzero(~np.isfinite(z))
    if bad.size:
        raise ConfigError(key, _shown(positions, lines), f"{where(bad[0])}position {z[bad[0]]} is not a finite number")
    gaps = np.diff(z)
    if np.any(gaps <= 0):
        i = int(np.flatnonzero(gaps <= 0)[0]) + 1
        kind = "duplicates" if gaps[i - 1] == 0 else "is below"
        raise ConfigError(key, _shown(positions, lines),
                          f"{where(i)}position {z[i]:g} m {kind} the previous one ({z[i - 1]:g} m): positions must "
                          "be strictly increasing")
    low, high = plausibility.LIMITS["track.spacing"].reject
    outside = np.flatnonzero((gaps < low) | (gaps > high))
    if outside.size:
        i = int(outside[0]) + 1
        raise ConfigError(key, _shown(positions, lines),
                          f"{where(i)}spacing {gaps[i - 1]:g} m to the previous support is outside the plausible "
                          f"range (between {low:g} and {high:g} m); positions are in m")
    if not (z[0] <= 0.0 <= z[-1]):
        raise ConfigError(key, _shown(positions, lines),
                          f"too few supports around the excitation: supports span {z[0]:g} to {z[-1]:g} m, and "
                          "the excitation (z = 0) must lie within them")
    return z


def _check_count(count: int, key: str, value: Any) -> None:
    """Refuse more than :data:`MAX_SUPPORTS` supports (the cap of ``track.num_supports``)."""
    if count > MAX_SUPPORTS:
        shown = value if isinstance(value, str) else f"<{count} positions>"
        raise ConfigError(key, shown, f"{count} supports: a layout has at most {MAX_SUPPORTS} (the upper bound of "
                          "track.num_supports)")


def _shown(positions: Any, lines: list[int] | None) -> Any:
    if lines:
        return "<file>"
    if isinstance(positions, str):
        return positions
    return [float(x) for x in np.asarray(positions, dtype=float).ravel()]  # plain floats in messages


def explicit_positions(track: Mapping[str, Any]) -> NDArray[np.float64]:
    """``track.positions``: a flat list of numbers, m from the excitation, checked by :func:`check_positions`."""
    raw = track.get("positions")
    if isinstance(raw, str | bytes) or not isinstance(raw, list | tuple):
        raise ConfigError("track.positions", raw,
                          "must be a list of support positions in m, e.g. [-0.9, -0.3, 0.3, 0.9]")
    _check_count(len(raw), "track.positions", raw)  # before any per-entry check
    if any(isinstance(v, bool) or not isinstance(v, int | float) for v in raw):
        raise ConfigError("track.positions", list(raw), "must be a flat list of numbers (positions in m)")
    return check_positions(np.asarray(raw, dtype=float), "track.positions")


def check_column(name: str, values: NDArray, key: str, lines: list[int]) -> NDArray[np.float64]:
    """A layout-file column: finite, signed and plausible as its ``track.*`` key (:data:`COLUMNS`).

    Vectorised: the message names the file line of the first bad value.
    """
    limit = plausibility.LIMITS[COLUMNS[name]]
    v = np.asarray(values, dtype=float)
    stiffness = name.endswith("stiffness")
    sign = "positive" if stiffness else "non-negative"
    with np.errstate(invalid="ignore"):
        checks = [(~np.isfinite(v), lambda x: f"{name} {x} is not a finite number"),
                  ((v <= 0) if stiffness else (v < 0), lambda x: f"{name} {x:g} must be {sign}")]
        if limit.reject:
            low, high = limit.reject
            checks.append(((v < low) | (v > high),
                           lambda x: f"{name} {x:g} outside the plausible range (between {low:g} and {high:g} "
                                     f"{limit.unit}) of {COLUMNS[name]}"))
    bad = [(int(np.flatnonzero(mask)[0]), text) for mask, text in checks if mask.any()]
    if bad:
        i, text = min(bad, key=lambda item: item[0])  # the first bad line; on it, the first failed check
        raise ConfigError(key, "<file>", f"line {lines[i]}: {text(float(v[i]))}")
    return v


def read_layout_file(path: str | Path, key: str = "track.layout_file") -> tuple[NDArray, dict[str, NDArray]]:
    """Positions (m) and the optional columns (:data:`COLUMNS`) of a layout CSV file, all checked."""
    text = read_text_file(path, key, what="a CSV file with the column position (m)")
    lines = text.splitlines()
    kept = [n for n, line in enumerate(lines, start=1) if line.strip() and not line.lstrip().startswith("#")]
    if len(kept) - 1 > MAX_SUPPORTS:  # counted before any row is parsed
        _check_count(len(kept) - 1, key, str(path))
    rows = [(n, row) for n, row in zip(kept, csv.reader(lines[n - 1] for n in kept), strict=True) if row]
    if not rows:
        raise ConfigError(key, str(path), "empty layout file: needs a header line with the column position")
    header_line, header = rows[0]
    names = [h.strip() for h in header]
    if "position" not in names:
        raise ConfigError(key, str(path),
                          f"line {header_line}: missing column position (header: {shortened(', '.join(names))})")
    unknown = [n for n in names if n != "position" and n not in COLUMNS]
    if unknown:
        raise ConfigError(key, str(path), f"line {header_line}: unknown column {shortened(unknown[0])}; columns: "
                          f"position, {', '.join(COLUMNS)}")
    if len(set(names)) != len(names):
        raise ConfigError(key, str(path), f"line {header_line}: a column appears twice")
    numbers, table = [], []
    for n, row in rows[1:]:
        if len(row) != len(names):
            raise ConfigError(key, str(path), f"line {n}: {len(row)} values for {len(names)} columns")
        try:
            table.append([float(v) for v in row])
        except ValueError:
            raise ConfigError(key, str(path), f"line {n}: not a number in {shortened(row)}") from None
        numbers.append(n)
    data = np.asarray(table, dtype=float).reshape(len(table), len(names))
    try:
        positions = check_positions(data[:, names.index("position")], key, numbers)
        columns = {name: check_column(name, data[:, j], key, numbers)
                   for j, name in enumerate(names) if name != "position"}
    except ConfigError as error:
        raise ConfigError(key, str(path), error.expected) from None
    return positions, columns


def is_regular(positions: NDArray, values: SupportValues) -> bool:
    """True for uniformly spaced supports (to :data:`REGULAR_TOLERANCE`) with equal values
    (:meth:`~railfw.interfaces.SupportValues.is_uniform`)."""
    z = np.asarray(positions, dtype=float)
    if z.size < 2:
        return True
    d = (z[-1] - z[0]) / (z.size - 1)
    if np.max(np.abs(np.diff(z) - d)) > REGULAR_TOLERANCE * d:
        return False
    return values.is_uniform(rtol=0.0)  # exact: equal values only


def with_mean_far_field(
    positions: NDArray, values: SupportValues, spacing: float, mean: SupportValues
) -> tuple[NDArray, SupportValues]:
    """The layout with one support of ``mean`` values (count 1) at ``spacing`` m beyond each end.

    With the wave solver's periodic far field (the outermost support's values at the outermost
    spacing, for ever) the track beyond the layout is then exactly the mean uniform track.
    """
    z = np.asarray(positions, dtype=float)
    padded = np.concatenate([[z[0] - spacing], z, [z[-1] + spacing]])
    return padded, mean.concatenate(values.broadcast(z.size), mean)
