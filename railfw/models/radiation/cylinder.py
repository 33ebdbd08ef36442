"""Rail radiation: 2-D vibrating cylinder of equivalent radius, dipole and monopole terms."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from numpy.typing import NDArray

from railfw import params as p
from railfw.interfaces import RadiationModel
from railfw.kernels.radiation import rail_power_per_velocity
from railfw.models.radiation._air import AIR_KEYS, air
from railfw.parameter_tables import check_keys

__all__ = ["CylinderRail"]


class CylinderRail(RadiationModel):
    """Sound power per metre of rail per unit mean-square velocity, W/(m/s)^2 per m.

    Parameters: ``radius`` a (m, default 0.08), ``monopole_fraction`` mu (0..1, default 0: vertical
    motion is a dipole), ``perimeter`` L (m, default pi a), ``air_density``, ``sound_speed``.
    P = rho c L [(1 - mu) sigma_1(ka) + mu sigma_0(ka)];
    docs/theory/noise.md#4-rail-vibrating-cylinder-of-equivalent-radius-cylinder.
    """

    name: ClassVar[str] = "cylinder"
    description: ClassVar[str] = "rail: 2-D cylinder of equivalent radius, dipole (+ monopole), sigma -> 1"
    reference: ClassVar[str] = "2-D cylinder radiation (Hankel functions); cf. Thompson, Railway Noise and Vibration"
    parameter_names: ClassVar[tuple[str, ...]] = ("radius", "monopole_fraction", "perimeter", *AIR_KEYS)
    applies_to: ClassVar[tuple[str, ...]] = ("rail",)

    def __init__(self, params: Mapping[str, Any], prefix: str = "radiation.rail") -> None:
        super().__init__(params, prefix)
        check_keys(params, self.parameter_names, prefix)
        filled = {"radius": 0.08, "monopole_fraction": 0.0, **{k: v for k, v in params.items() if v is not None}}
        self.radius = p.positive(filled, "radius", prefix, low=0.005, high=0.5, unit="m")
        self.monopole_fraction = p.fraction(filled, "monopole_fraction", prefix, high=1.0)
        self.perimeter = None if params.get("perimeter") is None else \
            p.positive(params, "perimeter", prefix, low=0.01, high=3.0, unit="m")
        self.air_density, self.sound_speed = air(params, prefix)

    def sound_power_per_velocity(self, frequency: NDArray) -> NDArray:
        return rail_power_per_velocity(frequency, self.radius, self.monopole_fraction, self.perimeter,
                                       self.air_density, self.sound_speed)
