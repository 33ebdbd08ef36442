"""Tuned-mass rail damper: masses on springs tuned to given frequencies, all at one point."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ConfigError
from railfw.interfaces import DamperModel
from railfw.parameter_tables import check_keys, number_list

__all__ = ["TunedMassDamper", "tuned_mass_stiffness"]


def tuned_mass_stiffness(omega: NDArray, masses: NDArray, frequencies: NDArray, loss_factors: NDArray) -> NDArray:
    """Point dynamic stiffness (F,) N/m of masses m_i on springs k_i (1 + i eta_i), k_i = m_i (2 pi f_i)^2.

    Each mass moves as m x'' = k* (y - x), so it pushes on the rail with -Z_i y,
    Z_i = -omega^2 m_i k*_i / (k*_i - omega^2 m_i): its mass -omega^2 m_i far below f_i, the spring
    k*_i far above; the sum over the masses acts at one point.
    """
    w2 = np.asarray(omega, dtype=float)[:, None] ** 2
    k = masses * (2 * np.pi * frequencies) ** 2 * (1 + 1j * loss_factors)
    return np.sum(-w2 * masses * k / (k - w2 * masses), axis=1)


class TunedMassDamper(DamperModel):
    """``masses`` (kg), ``frequencies`` (Hz, the tuning of each mass on its spring), ``loss_factors``
    (of each spring), one entry per mass, all acting at one point; ``offsets`` (m) place one damper
    per entry in every span (:class:`~railfw.interfaces.DamperModel`)."""

    name: ClassVar[str] = "tuned_mass"
    description: ClassVar[str] = "masses on damped springs tuned to given frequencies, at one point of the rail"
    reference: ClassVar[str] = "a tuned absorber (Thompson, Railway Noise and Vibration, 2009, ch. 6: rail dampers)"
    parameter_names: ClassVar[tuple[str, ...]] = ("masses", "frequencies", "loss_factors")

    def __init__(self, params: Mapping[str, Any], prefix: str = "track.damper") -> None:
        super().__init__(params, prefix)
        check_keys(params, (*self.parameter_names, "offsets"), prefix)
        self.masses = number_list(params, "masses", prefix, minimum=1)
        self.frequencies = number_list(params, "frequencies", prefix, minimum=1)
        self.loss_factors = number_list(params, "loss_factors", prefix, minimum=1)
        for name, what, values in (("frequencies", "frequency", self.frequencies),
                                   ("loss_factors", "loss factor", self.loss_factors)):
            if values.shape != self.masses.shape:
                count, masses = values.size, self.masses.size
                raise ConfigError(f"{prefix}.{name}", values.tolist(), f"{count} value{'s' * (count != 1)} for "
                                  f"{masses} mass{'es' * (masses != 1)} ({prefix}.masses): give one {what} per mass")
        if np.any(self.masses <= 0) or np.any(self.masses > 200):
            raise ConfigError(f"{prefix}.masses", self.masses.tolist(), "masses in kg, > 0 and at most 200")
        if np.any(self.frequencies < 10) or np.any(self.frequencies > 20000):
            raise ConfigError(f"{prefix}.frequencies", self.frequencies.tolist(), "tuning frequencies 10-20000 Hz")
        if np.any(self.loss_factors < 0) or np.any(self.loss_factors > 5):
            raise ConfigError(f"{prefix}.loss_factors", self.loss_factors.tolist(), "loss factors 0-5")

    def dynamic_stiffness(self, omega: NDArray) -> NDArray:
        return tuned_mass_stiffness(np.atleast_1d(omega), self.masses, self.frequencies, self.loss_factors)
