"""The frequency axis of a study from the ``frequency`` config node."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.plausibility import format_value

__all__ = ["frequency_axis", "FREQUENCY_KEYS", "warn_outside_validity"]

log = logging.getLogger(__name__)

#: the keys of the ``frequency`` node
FREQUENCY_KEYS: tuple[str, ...] = ("start", "stop", "num", "spacing")


def frequency_axis(node: Mapping[str, Any]) -> NDArray[np.float64]:
    """Frequencies in Hz: ``start``, ``stop`` (Hz, inclusive), ``num`` points, ``spacing`` linear|log."""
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
