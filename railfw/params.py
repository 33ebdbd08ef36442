"""Reading and checking physical parameters from configuration mappings.

Each check names the full config key (e.g. ``track.pad.stiffness``) so a user can fix it at once.
Plausibility ranges catch unit mistakes such as a spacing of 600 (mm instead of m).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from railfw.errors import ConfigError

__all__ = ["positive", "non_negative", "fraction", "choice", "integer"]


def _number(params: Mapping[str, Any], key: str, prefix: str) -> float:
    full = f"{prefix}.{key}" if prefix else key
    if key not in params or params[key] is None:
        raise ConfigError(full, None, "missing; set it in the config or on the command line")
    value = params[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ConfigError(full, params[key], "must be a number") from None
    value = float(value)
    if not math.isfinite(value):
        raise ConfigError(full, params[key], "must be a finite number (NaN and inf are not allowed)")
    return value


def _check_range(full: str, value: float, low: float | None, high: float | None, unit: str) -> None:
    if low is not None and value < low or high is not None and value > high:
        span = f"between {low:g} and {high:g} {unit}".strip()
        raise ConfigError(full, value, f"outside the plausible range ({span}); values are SI units")


def positive(
    params: Mapping[str, Any], key: str, prefix: str = "", low: float | None = None,
    high: float | None = None, unit: str = "",
) -> float:
    """A finite value > 0, optionally within a plausibility range [low, high] in ``unit``."""
    full = f"{prefix}.{key}" if prefix else key
    value = _number(params, key, prefix)
    if value <= 0:
        raise ConfigError(full, value, f"must be positive ({unit or 'SI units'})")
    _check_range(full, value, low, high, unit)
    return value


def non_negative(
    params: Mapping[str, Any], key: str, prefix: str = "", high: float | None = None, unit: str = ""
) -> float:
    """A finite value >= 0, optionally <= ``high``."""
    full = f"{prefix}.{key}" if prefix else key
    value = _number(params, key, prefix)
    if value < 0:
        raise ConfigError(full, value, f"must not be negative ({unit or 'SI units'})")
    _check_range(full, value, 0.0, high, unit)
    return value


def fraction(params: Mapping[str, Any], key: str, prefix: str = "", high: float = 1.0) -> float:
    """A loss factor or ratio in [0, high]."""
    return non_negative(params, key, prefix, high=high, unit="(dimensionless)")


def integer(params: Mapping[str, Any], key: str, prefix: str = "", low: int = 1, high: int | None = None) -> int:
    """An integer >= ``low`` (and <= ``high``)."""
    full = f"{prefix}.{key}" if prefix else key
    value = _number(params, key, prefix)
    if value != int(value):
        raise ConfigError(full, params[key], "must be an integer")
    _check_range(full, value, low, high, "")
    return int(value)


def choice(params: Mapping[str, Any], key: str, allowed: tuple[str, ...], prefix: str = "") -> str:
    """One of ``allowed`` (strings)."""
    full = f"{prefix}.{key}" if prefix else key
    value = params.get(key)
    if value not in allowed:
        raise ConfigError(full, value, f"must be one of {', '.join(allowed)}")
    return str(value)
