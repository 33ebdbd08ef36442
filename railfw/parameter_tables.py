"""Reading small plugin parameter tables: declared keys, numeric lists and two-column CSV files.

Used by the roughness and radiation plugins. Every error is a :class:`~railfw.errors.ConfigError`
naming the full key (``prefix.key``). A CSV file has one header line naming its two columns (the
header states the units, e.g. ``wavelength_m,level_db``), then rows of two numbers; blank lines
and lines starting with ``#`` are skipped.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ConfigError
from railfw.suggest import closest_name

__all__ = ["check_keys", "number_list", "read_csv", "strictly_increasing", "finite_number"]


def _full(key: str, prefix: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def check_keys(params: Mapping[str, Any], allowed: Iterable[str], prefix: str, model: bool = True) -> None:
    """Refuse keys of ``params`` not in ``allowed`` (and ``model`` unless ``model=False``), naming the closest."""
    allowed = set(allowed) | ({"model"} if model else set())
    for key in params:
        if key not in allowed:
            close = closest_name(str(key), allowed)
            hint = f"did you mean {_full(close, prefix)}?" if close else f"valid keys: {', '.join(sorted(allowed))}"
            raise ConfigError(_full(str(key), prefix), params[key], f"unknown key; {hint}")


def number_list(params: Mapping[str, Any], key: str, prefix: str, minimum: int = 2) -> NDArray[np.float64]:
    """A list of at least ``minimum`` finite numbers (booleans and strings refused)."""
    full = _full(key, prefix)
    value = params.get(key)
    if value is None or isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Iterable):
        raise ConfigError(full, value, f"a list of at least {minimum} numbers")
    items = list(value)
    if len(items) < minimum or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in items):
        raise ConfigError(full, value, f"a list of at least {minimum} numbers")
    array = np.asarray(items, dtype=float)
    if not np.all(np.isfinite(array)):
        raise ConfigError(full, value, "finite numbers only (NaN and inf are not allowed)")
    return array


def strictly_increasing(values: NDArray, key: str, value: Any, what: str) -> None:
    """Refuse a table axis that is not strictly increasing and > 0."""
    if np.any(values <= 0) or np.any(np.diff(values) <= 0):
        raise ConfigError(key, value, f"{what} must be > 0 and strictly increasing")


def read_csv(path: Any, key: str, first: Mapping[str, float], second: Iterable[str]) -> tuple[NDArray, NDArray, str]:
    """Two columns of a CSV file: (first column x scale, second column, second column's header).

    ``first`` maps each accepted header of the first column to the factor converting it to SI
    (e.g. ``{"wavelength_m": 1.0, "wavelength_cm": 0.01}``); ``second`` lists accepted headers
    of the second column. Values must be finite.
    """
    second = tuple(second)
    expect = f"a CSV file with the header {'|'.join(first)},{'|'.join(second)} and rows of two numbers"
    if not isinstance(path, str) or not path:
        raise ConfigError(key, path, expect)
    file = Path(path).expanduser()
    if not file.is_file():
        raise ConfigError(key, path, f"no such file ({file.resolve()})")
    try:
        lines = [ln.strip() for ln in file.read_text().splitlines()]
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(key, path, f"cannot be read ({exc})") from None
    lines = [ln for ln in lines if ln and not ln.startswith("#")]
    if not lines:
        raise ConfigError(key, path, f"empty; {expect}")
    header = [h.strip().lower() for h in lines[0].split(",")]
    if len(header) != 2 or header[0] not in first or header[1] not in second:
        raise ConfigError(key, path, f"header {lines[0]!r} not understood; {expect}")
    try:
        rows = [[float(x) for x in ln.split(",")] for ln in lines[1:]]
    except ValueError:
        raise ConfigError(key, path, f"non-numeric row; {expect}") from None
    if len(rows) < 2 or any(len(r) != 2 for r in rows):
        raise ConfigError(key, path, f"at least two rows of two numbers needed; {expect}")
    table = np.asarray(rows, dtype=float)
    if not np.all(np.isfinite(table)):
        raise ConfigError(key, path, "finite numbers only (NaN and inf are not allowed)")
    return table[:, 0] * first[header[0]], table[:, 1], header[1]


def finite_number(params: Mapping[str, Any], key: str, prefix: str, default: float) -> float:
    """A finite real number (not a boolean), ``default`` if missing or null."""
    full = _full(key, prefix)
    value = params.get(key, default)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise ConfigError(full, value, "a finite number")
    return float(value)
