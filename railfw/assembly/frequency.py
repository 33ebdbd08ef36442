"""The frequency axis of a study from the ``frequency`` config node.

Either a grid -- ``start``, ``stop`` (Hz, inclusive), ``num`` points, ``spacing`` linear|log -- or
exact frequencies: ``values`` (a list, Hz) or ``file`` (a CSV file with a column ``frequency`` or
``frequency_hz``, Hz, e.g. a measured receptance ``frequency,real,imag``; a file of one unnamed column
of numbers is read too). Given frequencies replace the grid (``start`` ... ``spacing`` are then
unused); they must be finite and > 0; unsorted or repeated ones are sorted and deduplicated with one
WARNING line. Studies with a grid of their own (:data:`OWN_GRID_STUDIES`) refuse them.
"""

from __future__ import annotations

import csv
import logging
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.parameter_tables import read_text_file
from railfw.plausibility import format_value

__all__ = ["frequency_axis", "given_frequencies", "check_frequency_node", "FREQUENCY_KEYS", "GRID_KEYS",
           "OWN_GRID_STUDIES", "MAX_FREQUENCIES", "FILE_COLUMNS", "warn_outside_validity"]

log = logging.getLogger(__name__)

#: the grid keys of the ``frequency`` node
GRID_KEYS: tuple[str, ...] = ("start", "stop", "num", "spacing")
#: the keys of the ``frequency`` node
FREQUENCY_KEYS: tuple[str, ...] = (*GRID_KEYS, "values", "file")
#: accepted headers of the frequency column of ``frequency.file`` (Hz)
FILE_COLUMNS: tuple[str, ...] = ("frequency", "frequency_hz")
#: at most this many given frequencies (a larger list is surely not a measurement's points)
MAX_FREQUENCIES = 1_000_000
#: built-in studies whose frequency axis is not the ``frequency`` node's, and why they refuse
#: ``frequency.values`` / ``frequency.file``
OWN_GRID_STUDIES: dict[str, str] = {
    "train_noise": "integrates one-third-octave bands (study.bands) over its log grid frequency.start/stop/num",
    "pass_by": "builds its log grid from study.bands and study.points_per_band",
    "calibration": "computes at the measured points of its data sets already",
    "preload": "is static and has no frequency axis",
}


def frequency_axis(node: Mapping[str, Any]) -> NDArray[np.float64]:
    """Frequencies in Hz: ``values`` or ``file`` if given, else the grid ``start``, ``stop``
    (inclusive), ``num`` points, ``spacing`` linear|log."""
    given = given_frequencies(node)
    if given is not None:
        return given
    start = p.positive(node, "start", "frequency")
    stop = p.positive(node, "stop", "frequency")
    num = p.integer(node, "num", "frequency")
    spacing = p.choice(node, "spacing", ("linear", "log"), "frequency")
    if stop < start:
        raise ConfigError("frequency.stop", stop, f"must not be below frequency.start={format_value(start)} Hz")
    if num > 1 and stop == start:
        raise ConfigError("frequency.stop", stop, f"must be above frequency.start={format_value(start)} Hz "
                          f"for frequency.num={num} points (or set frequency.num=1)")
    if spacing == "log":
        return np.geomspace(start, stop, num)
    return np.linspace(start, stop, num)


def given_frequencies(node: Mapping[str, Any]) -> NDArray[np.float64] | None:
    """The frequencies (Hz, increasing, distinct) of ``frequency.values`` or ``frequency.file``;
    None when neither is set. Both set, a value that is not a finite number > 0, a missing or
    malformed file: :class:`ConfigError` naming the key (and the file's line)."""
    values, file = node.get("values"), node.get("file")
    if values is not None and file is not None:
        raise ConfigError("frequency.values", _short(values), "give frequency.values or frequency.file, not both")
    if values is not None:
        return _checked(_from_list(values), "frequency.values", "the list")
    if file is not None:
        return _checked(_from_file(file), "frequency.file", str(file))
    return None


def check_frequency_node(node: Any, study: str) -> None:
    """Refuse ``frequency.values`` / ``frequency.file`` for a study with its own grid (one line)."""
    if not isinstance(node, Mapping):
        return
    for key in ("values", "file"):
        if node.get(key) is not None and study in OWN_GRID_STUDIES:
            raise ConfigError(f"frequency.{key}", _short(node[key]), f"not read by study={study}: it "
                              f"{OWN_GRID_STUDIES[study]}; drop frequency.{key}")


def _short(value: Any) -> Any:
    if isinstance(value, list | tuple) and len(value) > 6:
        return f"[{', '.join(str(v) for v in value[:3])}, ... ({len(value)} values)]"
    return value


def _from_list(values: Any) -> NDArray[np.float64]:
    if isinstance(values, bool | int | float):
        values = [values]
    if isinstance(values, str | bytes | Mapping) or not isinstance(values, list | tuple):
        raise ConfigError("frequency.values", values, "a list of frequencies in Hz, e.g. [63.0, 125.0, 250.0]")
    items = list(values)
    for i, x in enumerate(items):
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ConfigError("frequency.values", _short(values), f"entry {i} ({x!r}) is not a number (Hz)")
    if not items:
        raise ConfigError("frequency.values", values, "an empty list: give at least one frequency (Hz), or null")
    return np.asarray(items, dtype=float)


def _from_file(path: Any) -> NDArray[np.float64]:
    what = f"a CSV file with a column {' or '.join(FILE_COLUMNS)} (Hz)"
    text = read_text_file(path, "frequency.file", what=what)
    lines = [(n, ln) for n, ln in enumerate(text.splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ConfigError("frequency.file", path, f"is empty; give {what}")
    rows = list(zip((n for n, _ in lines), csv.reader(ln for _, ln in lines), strict=True))
    header = [h.strip().lower() for h in rows[0][1]]
    column = next((header.index(c) for c in FILE_COLUMNS if c in header), None)
    if column is None:
        if len(header) == 1 and _number(header[0]) is not None:  # one unnamed column of numbers
            column, data = 0, rows
        else:
            raise ConfigError("frequency.file", path, f"line {rows[0][0]}: no column {' or '.join(FILE_COLUMNS)} "
                              f"(header: {', '.join(header)[:60]}); give {what}")
    else:
        data = rows[1:]
    found = []
    for n, row in data:
        value = _number(row[column]) if column < len(row) else None
        if value is None:
            raise ConfigError("frequency.file", path, f"line {n}: not a number in column {column + 1}")
        found.append(value)
    if not found:
        raise ConfigError("frequency.file", path, f"line {rows[0][0]}: a header and no frequencies")
    return np.asarray(found, dtype=float)


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _checked(f: NDArray[np.float64], key: str, source: str) -> NDArray[np.float64]:
    """``f`` checked (finite, > 0, at most :data:`MAX_FREQUENCIES`), sorted and deduplicated with a note."""
    value = source if key == "frequency.file" else _short(f.tolist())
    if f.size > MAX_FREQUENCIES:
        raise ConfigError(key, value, f"{f.size} frequencies, more than the {MAX_FREQUENCIES} allowed")
    bad = np.flatnonzero(~np.isfinite(f) | (f <= 0))
    if bad.size:
        where = f"entry {bad[0]}" if key == "frequency.values" else f"frequency number {bad[0] + 1}"
        raise ConfigError(key, value, f"{where} is {f[bad[0]]:g}: frequencies must be finite and > 0 Hz")
    if np.all(np.diff(f) > 0):
        return f
    unique = np.unique(f)
    repeated = f.size - unique.size
    log.warning("%s: %d frequencies sorted into increasing order%s", key, f.size,
                f", {repeated} repeated one(s) dropped" if repeated else "")
    return unique


def warn_outside_validity(model: Any, frequency: NDArray) -> None:
    """Log one warning if ``frequency`` (Hz) leaves the model's ``valid_frequency_range``."""
    low, high = getattr(model, "valid_frequency_range", (0.0, np.inf))
    first, last = float(frequency.min()), float(frequency.max())
    outside = [f"{first:g}-{min(low, last):g} Hz"] if first < low else []
    outside += [f"{max(high, first):g}-{last:g} Hz"] if last > high else []
    if outside:
        log.warning(
            "rail model %r is meant for %g-%g Hz: its results at %s are outside that range (see its documentation)",
            getattr(model, "name", type(model).__name__), low, high, " and ".join(outside),
        )
