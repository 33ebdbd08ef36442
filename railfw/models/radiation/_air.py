"""Air properties shared by the radiation plugins: ``air_density`` (kg/m^3) and ``sound_speed`` (m/s)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from railfw import params as p
from railfw.kernels.radiation import AIR_DENSITY, SOUND_SPEED

AIR_KEYS = ("air_density", "sound_speed")


def air(params: Mapping[str, Any], prefix: str) -> tuple[float, float]:
    """(rho, c) from the node, defaults 1.21 kg/m^3 and 343 m/s; plausible air from -40 to +50 C at sea level."""
    filled = {"air_density": AIR_DENSITY, "sound_speed": SOUND_SPEED,
              **{k: v for k, v in params.items() if k in AIR_KEYS and v is not None}}
    rho = p.positive(filled, "air_density", prefix, low=0.5, high=2.0, unit="kg/m^3")
    c = p.positive(filled, "sound_speed", prefix, low=250.0, high=450.0, unit="m/s")
    return rho, c
