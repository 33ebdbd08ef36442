"""Summed vibration of rail and sleepers, the radiating quantities of the track (thesis 5.4.2, eq. 5.7-5.8).

Velocities follow from displacements per unit force as v = i omega u (e^{i omega t}). The rail
level is sum_z |v(z)|^2 dz over the evaluation points (eq. 5.8: 39 spans at dz = d/4), the sleeper
level sum_n |v_s,n|^2 over the sleepers (40 nearest the force). Under a relative-displacement
(roughness) input r the contact force is F = -r / (alpha_W + alpha_C + alpha_R) (eq. 5.7), so
every squared velocity per unit force scales with |F / r|^2 r^2.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["vibration_positions", "rail_vibration_sum", "sleeper_vibration_sum", "roughness_vibration"]


def vibration_positions(spacing: float, spans: int = 39, per_span: int = 4) -> NDArray[np.float64]:
    """Evaluation points (m) centred on the force: ``spans`` spans of ``spacing`` at spacing / ``per_span``.

    spans * per_span + 1 points from -spans d / 2 to +spans d / 2 (eq. 5.8: 39 spans, d / 4).
    """
    count = spans * per_span
    return (np.arange(count + 1) - count / 2) * (spacing / per_span)


def rail_vibration_sum(omega: ArrayLike, displacement: ArrayLike, dz: float) -> NDArray[np.float64]:
    """sum_z |i omega u(z)|^2 dz, (F,), m^3/s^2 per N^2 for u per unit force (m/N); eq. 5.8.

    ``omega`` (F,) rad/s; ``displacement`` (F, P) m/N at the points of :func:`vibration_positions`.
    A plain sum, as eq. 5.8.
    """
    w = np.asarray(omega, dtype=float)
    return (np.abs(np.asarray(displacement)) ** 2).sum(axis=1) * w**2 * float(dz)


def sleeper_vibration_sum(omega: ArrayLike, displacement: ArrayLike) -> NDArray[np.float64]:
    """sum_n |i omega u_s,n|^2, (F,), m^2/s^2 per N^2 for sleeper displacements (F, S) per unit force."""
    w = np.asarray(omega, dtype=float)
    return (np.abs(np.asarray(displacement)) ** 2).sum(axis=1) * w**2


def roughness_vibration(
    per_unit_force: ArrayLike, force_per_roughness: ArrayLike, roughness: float
) -> NDArray[np.float64]:
    """A squared-velocity sum for a roughness amplitude r (m): the sum per unit force times |F/r|^2 r^2 (eq. 5.7-5.8).

    ``per_unit_force`` (..., F) of :func:`rail_vibration_sum` or :func:`sleeper_vibration_sum`
    (per N^2); ``force_per_roughness`` F / r (..., F) in N/m, broadcasting against it. Returns the
    sum in m^3/s^2 (rail) or m^2/s^2 (sleepers).
    """
    scale = np.abs(np.asarray(force_per_roughness, dtype=complex)) ** 2 * float(roughness) ** 2
    return np.asarray(per_unit_force, dtype=float) * scale
