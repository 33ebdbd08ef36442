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
    """Evaluation points centred on the force: ``spans`` spans of ``spacing`` at spacing / ``per_span``.

    spans * per_span + 1 points from -spans d / 2 to +spans d / 2 (eq. 5.8: 39 spans, d / 4).

    Parameters
    ----------
    spacing : float
        Sleeper spacing d (m).
    spans : int, optional
        Number of spans.
    per_span : int, optional
        Points per span.

    Returns
    -------
    ndarray, shape (spans * per_span + 1,)
        Positions (m).
    """
    count = spans * per_span
    return (np.arange(count + 1) - count / 2) * (spacing / per_span)


def rail_vibration_sum(omega: ArrayLike, displacement: ArrayLike, dz: float) -> NDArray[np.float64]:
    """Rail vibration sum, sum_z |i omega u(z)|^2 dz (eq. 5.8), a plain sum.

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    displacement : array_like, shape (F, P)
        Rail displacement per unit force (m/N) at the points of :func:`vibration_positions`.
    dz : float
        Point spacing (m).

    Returns
    -------
    ndarray, shape (F,)
        Sum (m^3/s^2 per N^2).
    """
    w = np.asarray(omega, dtype=float)
    return (np.abs(np.asarray(displacement)) ** 2).sum(axis=1) * w**2 * float(dz)


def sleeper_vibration_sum(omega: ArrayLike, displacement: ArrayLike) -> NDArray[np.float64]:
    """Sleeper vibration sum, sum_n |i omega u_s,n|^2 (eq. 5.8).

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    displacement : array_like, shape (F, S)
        Sleeper displacements per unit force (m/N).

    Returns
    -------
    ndarray, shape (F,)
        Sum (m^2/s^2 per N^2).
    """
    w = np.asarray(omega, dtype=float)
    return (np.abs(np.asarray(displacement)) ** 2).sum(axis=1) * w**2


def roughness_vibration(
    per_unit_force: ArrayLike, force_per_roughness: ArrayLike, roughness: float
) -> NDArray[np.float64]:
    """A squared-velocity sum for roughness amplitude r: the sum per unit force times |F/r|^2 r^2 (eq. 5.7-5.8).

    Parameters
    ----------
    per_unit_force : array_like, shape (..., F)
        Sum of :func:`rail_vibration_sum` (m^3/s^2 per N^2) or :func:`sleeper_vibration_sum`
        (m^2/s^2 per N^2).
    force_per_roughness : array_like, shape (..., F), complex
        F / r (N/m), broadcasting against ``per_unit_force``.
    roughness : float
        r (m).

    Returns
    -------
    ndarray, broadcast shape
        Sum in m^3/s^2 (rail) or m^2/s^2 (sleepers).
    """
    scale = np.abs(np.asarray(force_per_roughness, dtype=complex)) ** 2 * float(roughness) ** 2
    return np.asarray(per_unit_force, dtype=float) * scale
