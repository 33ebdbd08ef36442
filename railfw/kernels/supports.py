"""Pad-sleeper-ballast support dynamic stiffness (thesis eq. 4.14, 2.21/2.37, 3.7, 3.28).

The pad is split over the rail's translational ports (fractions phi_i, sum 1) and joins them to
one sleeper mass M_s, which rests on the ballast K_b. Condensing the sleeper gives the port
stiffness matrix

    Z = diag(k) - k k^T / (sum(k) + K_b' - M_s omega^2),   k_i = phi_i K_p',

where primes mark complex stiffnesses K (1 + i eta). One port reproduces eq. (4.14),
Z_s = K_p'(K_b' - M_s w^2) / (K_p' + K_b' - M_s w^2); two ports with phi = 1/2 give eq. (2.37).
A rotational port gets the pad's rotational stiffness K_pr (1 + i eta_p), grounded (eq. 3.28).

=========  ==========================  ===========================================
symbol     variable                    unit (per support; per metre if continuous)
=========  ==========================  ===========================================
K_p        ``pad_stiffness``           N/m (N/m^2)
eta_p      ``pad_loss_factor``         -
M_s        ``sleeper_mass``            kg (kg/m)
K_b        ``ballast_stiffness``       N/m (N/m^2)
eta_b      ``ballast_loss_factor``     -
K_pr       ``pad_rotational``          N m/rad (N m/rad per m)
=========  ==========================  ===========================================
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["pad_sleeper_ballast_stiffness", "sleeper_displacement_ratio"]


def _sleeper_terms(
    omega: ArrayLike, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor
):
    w = np.asarray(omega, dtype=float)[:, None]
    pad = np.asarray(pad_stiffness, dtype=float) * (1 + 1j * np.asarray(pad_loss_factor))
    ballast = np.asarray(ballast_stiffness, dtype=float) * (1 + 1j * np.asarray(ballast_loss_factor))
    sleeper = ballast[None, :] - np.asarray(sleeper_mass, dtype=float)[None, :] * w**2  # (F, N)
    return pad, sleeper


def pad_sleeper_ballast_stiffness(
    omega: ArrayLike,
    pad_stiffness: ArrayLike,
    pad_loss_factor: ArrayLike,
    sleeper_mass: ArrayLike,
    ballast_stiffness: ArrayLike,
    ballast_loss_factor: ArrayLike,
    pad_fractions: ArrayLike,
    rotational_mask: ArrayLike | None = None,
    pad_rotational: ArrayLike | None = None,
) -> NDArray[np.complex128]:
    """Port dynamic stiffness matrices Z, shape (F, N, p, p), eq. (4.14)/(2.37)/(3.28).

    Parameters
    ----------
    omega : (F,) rad/s.
    pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor : (N,).
    pad_fractions : (p,) share of the pad under each port (0 for rotational ports).
    rotational_mask : (p,) bool, ports that carry the pad rotational stiffness.
    pad_rotational : (N,) pad rotational stiffness K_pr, N m/rad.
    """
    fractions = np.asarray(pad_fractions, dtype=float)
    pad, sleeper = _sleeper_terms(
        omega, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor
    )
    k = pad[:, None] * fractions[None, :]  # (N, p)
    denominator = pad[None, :] * fractions.sum() + sleeper  # (F, N)
    z = np.einsum("np,pq->npq", k, np.eye(fractions.size))[None] - (
        k[None, :, :, None] * k[None, :, None, :] / denominator[:, :, None, None]
    )
    if rotational_mask is not None and np.any(rotational_mask):
        rotational = np.asarray(pad_rotational, dtype=float) * (1 + 1j * np.asarray(pad_loss_factor))
        idx = np.flatnonzero(rotational_mask)
        z[:, :, idx, idx] += rotational[None, :, None]
    return z


def sleeper_displacement_ratio(
    omega: ArrayLike,
    pad_stiffness: ArrayLike,
    pad_loss_factor: ArrayLike,
    sleeper_mass: ArrayLike,
    ballast_stiffness: ArrayLike,
    ballast_loss_factor: ArrayLike,
    pad_fractions: ArrayLike,
) -> NDArray[np.complex128]:
    """Sleeper displacement per unit port displacement, (F, N, p): k_i / (sum k + K_b' - M_s w^2), eq. (2.19)."""
    fractions = np.asarray(pad_fractions, dtype=float)
    pad, sleeper = _sleeper_terms(
        omega, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor
    )
    denominator = pad[None, :] * fractions.sum() + sleeper
    return pad[None, :, None] * fractions[None, None, :] / denominator[:, :, None]
