"""Sleeper radiation: baffled rectangular piston (thesis eq. 8.7-8.8) with low-frequency grouping."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from numpy.typing import NDArray

from railfw import params as p
from railfw.interfaces import RadiationModel
from railfw.kernels.radiation import grouping_frequency, piston_cutoff, sleeper_power_per_velocity
from railfw.models.radiation._air import AIR_KEYS, air
from railfw.parameter_tables import check_keys

__all__ = ["SleeperPiston"]


class SleeperPiston(RadiationModel):
    """Sound power per sleeper per unit mean-square velocity, rho c b l sigma (W/(m/s)^2).

    Parameters: ``width`` b (m, 0.2), ``length`` l (m, 1.25: half a monobloc sleeper, one rail),
    ``spacing`` d (m, 0.6), ``grouping`` (true: sleepers within half a wavelength radiate as one
    piston below c/(2d)), ``air_density``, ``sound_speed``. Eq. 8.7-8.8 above c/(2d).
    """

    name: ClassVar[str] = "sleeper_piston"
    description: ClassVar[str] = "sleepers: baffled rectangular piston (eq. 8.7-8.8), grouped below c/(2d)"
    reference: ClassVar[str] = "Wu, thesis eq. 8.7-8.8 and ch. 8.4.4 (after TWINS)"
    parameter_names: ClassVar[tuple[str, ...]] = ("width", "length", "spacing", "grouping", *AIR_KEYS)
    applies_to: ClassVar[tuple[str, ...]] = ("sleeper",)

    def __init__(self, params: Mapping[str, Any], prefix: str = "radiation.sleeper") -> None:
        super().__init__(params, prefix)
        check_keys(params, self.parameter_names, prefix)
        filled = {"width": 0.2, "length": 1.25, "spacing": 0.6, **{k: v for k, v in params.items() if v is not None}}
        self.width = p.positive(filled, "width", prefix, low=0.05, high=1.0, unit="m")
        self.length = p.positive(filled, "length", prefix, low=0.2, high=3.0, unit="m")
        self.spacing = p.positive(filled, "spacing", prefix, low=0.2, high=2.0, unit="m")
        self.grouping = p.boolean(params, "grouping", prefix, default=True)
        self.air_density, self.sound_speed = air(params, prefix)

    @property
    def cutoff(self) -> float:
        """Critical frequency f_cs of eq. 8.8, Hz."""
        return float(piston_cutoff(self.width * self.length, self.sound_speed))

    @property
    def grouping_frequency(self) -> float:
        """c / (2 d), Hz: below it (with ``grouping``) neighbouring sleepers radiate together."""
        return grouping_frequency(self.spacing, self.sound_speed)

    def sound_power_per_velocity(self, frequency: NDArray) -> NDArray:
        return sleeper_power_per_velocity(frequency, self.width, self.length,
                                          self.spacing if self.grouping else None,
                                          self.air_density, self.sound_speed)
