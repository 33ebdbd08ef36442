"""The frequency axis of a study from the ``frequency`` config node."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError

__all__ = ["frequency_axis"]


def frequency_axis(node: Mapping[str, Any]) -> NDArray[np.float64]:
    """Frequencies in Hz: ``start``, ``stop`` (Hz, inclusive), ``num`` points, ``spacing`` linear|log."""
    start = p.positive(node, "start", "frequency", 0.1, 1e5, "Hz")
    stop = p.positive(node, "stop", "frequency", 0.1, 1e5, "Hz")
    num = p.integer(node, "num", "frequency", low=1, high=1_000_000)
    spacing = p.choice(node, "spacing", ("linear", "log"), "frequency")
    if stop < start:
        raise ConfigError("frequency.stop", stop, f"must not be below frequency.start={start:g} Hz")
    if spacing == "log":
        return np.geomspace(start, stop, num)
    return np.linspace(start, stop, num)
