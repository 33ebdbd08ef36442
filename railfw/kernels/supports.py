"""Pad-sleeper-ballast support dynamic stiffness (thesis eq. 4.14, 2.21/2.37, 3.7, 3.28).

The pad is split over the rail's translational ports (fractions phi_i, sum 1) and joins them to
one sleeper mass M_s on the ballast K_b; condensing the sleeper gives the port stiffness matrix
Z = diag(k) - k k^T / (sum(k) + K_b' - M_s omega^2), k_i = phi_i K_p', primes marking complex
stiffnesses K (1 + i eta). One port is eq. (4.14), two ports with phi = 1/2 eq. (2.37); a
rotational port gets the grounded K_pr (1 + i eta_p) (eq. 3.28).

Units per support (per metre for a continuous foundation): K_p, K_b N/m (N/m^2), M_s kg (kg/m),
K_pr N m/rad (N m/rad per m), loss factors -. Derivation and symbols: docs/theory/supports.md.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["pad_sleeper_ballast_stiffness", "sleeper_displacement_ratio"]


def _sleeper_terms(
    omega, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor, pad_fractions
):
    """phi (p,), K_p' (N,) and the condensation denominator sum(k) + K_b' - M_s omega^2 (F, N)."""
    fractions = np.asarray(pad_fractions, dtype=float)
    w = np.asarray(omega, dtype=float)[:, None]
    pad = np.asarray(pad_stiffness, dtype=float) * (1 + 1j * np.asarray(pad_loss_factor))
    ballast = np.asarray(ballast_stiffness, dtype=float) * (1 + 1j * np.asarray(ballast_loss_factor))
    sleeper = ballast[None, :] - np.asarray(sleeper_mass, dtype=float)[None, :] * w**2  # (F, N)
    return fractions, pad, pad[None, :] * fractions.sum() + sleeper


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
    """Port dynamic stiffness matrices Z of pad-sleeper-ballast supports, eq. (4.14)/(2.37)/(3.28).

    Z = diag(k) - k k^T / (sum(k) + K_b' - M_s omega^2), k_i = phi_i K_p'
    (docs/theory/supports.md#pad-split-over-several-ports); a rotational port adds K_pr (1 + i eta_p).

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    pad_stiffness : array_like, shape (N,)
        K_p (N/m per support; N/m^2 per length for a continuous foundation).
    pad_loss_factor : array_like, shape (N,)
        eta_p (-).
    sleeper_mass : array_like, shape (N,)
        M_s (kg; kg/m).
    ballast_stiffness : array_like, shape (N,)
        K_b (N/m; N/m^2).
    ballast_loss_factor : array_like, shape (N,)
        eta_b (-).
    pad_fractions : array_like, shape (p,)
        Share phi_i of the pad under each port (-, 0 for rotational ports).
    rotational_mask : array_like of bool, shape (p,), optional
        Ports that carry the pad rotational stiffness.
    pad_rotational : array_like, shape (N,), optional
        K_pr (N m/rad; N m/rad per m).

    Returns
    -------
    ndarray, shape (F, N, p, p), complex
        Z (N/m, N m/rad on rotational ports; per m for a continuous foundation).
    """
    fractions, pad, denominator = _sleeper_terms(
        omega, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor, pad_fractions
    )
    k = pad[:, None] * fractions[None, :]  # (N, p)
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
    """Sleeper displacement per unit port displacement, k_i / (sum k + K_b' - M_s omega^2) (eq. 2.19).

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor : array_like, shape (N,)
        As for :func:`pad_sleeper_ballast_stiffness`.
    pad_fractions : array_like, shape (p,)
        phi_i (-).

    Returns
    -------
    ndarray, shape (F, N, p), complex
        Ratio (m/m, -).
    """
    fractions, pad, denominator = _sleeper_terms(
        omega, pad_stiffness, pad_loss_factor, sleeper_mass, ballast_stiffness, ballast_loss_factor, pad_fractions
    )
    return pad[None, :, None] * fractions[None, None, :] / denominator[:, :, None]
