"""The ``vehicle`` config node: where the wheels stand and their static loads (thesis ch. 4, 7.2).

``vehicle.wheel_positions`` (m, on the axis of the support positions: from the excitation point)
and ``vehicle.wheel_loads`` (N, static, > 0), one load per position; empty lists (``vehicle=none``)
mean the unloaded track. Only the static loads are read today; the wheels' own dynamics will join
the same node. See docs/theory/preload.md and docs/configuration.md.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import plausibility
from railfw.errors import ConfigError

__all__ = ["VEHICLE_KEYS", "WHEEL_LOAD_LIMIT", "Wheels", "wheels", "check_on_track"]

#: ``vehicle.*`` keys (read by the studies through :func:`wheels`)
VEHICLE_KEYS: tuple[str, ...] = ("wheel_positions", "wheel_loads")
#: static wheel loads, N: refused outside 100 N - 1 MN, a warning outside 10-300 kN
WHEEL_LOAD_LIMIT = plausibility.Limit("N", (100.0, 1e6), (10e3, 300e3))


@dataclass(frozen=True)
class Wheels:
    """Validated wheels: positions (m) and static loads (N), in config order."""

    positions: NDArray
    loads: NDArray

    @property
    def loaded(self) -> bool:
        return self.loads.size > 0


def _numbers(node: Mapping[str, Any], key: str, unit: str) -> list[float]:
    full = f"vehicle.{key}"
    raw = node.get(key)
    if raw is None:
        return []
    if isinstance(raw, str | bytes) or not isinstance(raw, list | tuple):
        raise ConfigError(full, raw, f"must be a list of numbers in {unit}, e.g. [0.0]")
    out = []
    for value in raw:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(float(value)):
            raise ConfigError(full, list(raw), f"must be a flat list of finite numbers in {unit}")
        out.append(float(value))
    return out


def wheels(cfg: Mapping[str, Any]) -> Wheels:
    """``vehicle.*`` of a plain config, validated (a missing node is ``vehicle=none``)."""
    node = cfg.get("vehicle")
    if node is None:
        node = {}
    if not isinstance(node, Mapping):
        raise ConfigError("vehicle", node, f"must be a config node (keys: {', '.join(VEHICLE_KEYS)}), e.g. vehicle=none")
    positions = _numbers(node, "wheel_positions", "m")
    loads = _numbers(node, "wheel_loads", "N")
    if len(loads) != len(positions):
        raise ConfigError("vehicle.wheel_loads", loads, f"{len(positions)} loads in N, one per vehicle.wheel_positions")
    for load in loads:
        if load <= 0:
            raise ConfigError("vehicle.wheel_loads", loads, "static wheel loads in N, all > 0")
        plausibility.check("vehicle.wheel_loads", load, WHEEL_LOAD_LIMIT)
    if any(abs(z) > 1000 for z in positions):
        raise ConfigError("vehicle.wheel_positions", positions, "positions in m within 1000 m of the excitation")
    ordered = sorted(positions)
    if any(b - a <= 1e-9 for a, b in zip(ordered, ordered[1:], strict=False)):
        raise ConfigError("vehicle.wheel_positions", positions, "distinct positions (one wheel per point)")
    return Wheels(np.asarray(positions, dtype=float), np.asarray(loads, dtype=float))


def check_on_track(wheels: Wheels, support_positions: NDArray, spacing: float) -> None:
    """Refuse wheels off the modelled track (beyond half a span outside its outer supports)."""
    if not wheels.loaded or support_positions.size == 0:
        return
    lo, hi = float(support_positions.min()) - spacing / 2, float(support_positions.max()) + spacing / 2
    if wheels.positions.min() < lo or wheels.positions.max() > hi:
        raise ConfigError("vehicle.wheel_positions", wheels.positions.tolist(),
                          f"positions on the modelled track, {lo:g} to {hi:g} m (raise track.num_supports)")
