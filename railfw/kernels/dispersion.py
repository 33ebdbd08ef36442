"""Dispersion analysis of waveguide rail models: branch tracking, decay rates, wave labels.

:func:`branch_order` / :func:`track_branches` follow each wave across frequency (Hungarian
assignment to a linear extrapolation of each branch); :func:`decay_rate_per_wave` is 8.686 |Im k|
dB/m (eq. 2.24); :func:`energy_fractions` / :func:`dominant_dof` label a wave by the coordinate with
the largest kinetic-energy share; :func:`tracked_waves` combines them for a waveguide (thesis
Fig. 2.4, 2.6-2.8, 3.x). Cut-on frequencies: :func:`railfw.kernels.waveguide.cuton_frequencies`.

Units: omega rad/s (F,), wavenumbers k 1/m (F, n), shapes (F, n_dof, n), decay rates dB/m.
Pure numpy plus scipy's assignment solver.

Method, symbols and units: docs/theory/rail_models.md#dispersion-curves-branch-tracking-and-wave-labels.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railfw.kernels.decay import wave_decay_rate as decay_rate_per_wave

__all__ = [
    "branch_order",
    "track_branches",
    "reorder_waves",
    "decay_rate_per_wave",
    "energy_fractions",
    "dominant_dof",
    "tracked_waves",
]



def branch_order(omega: ArrayLike, wavenumbers: ArrayLike) -> NDArray[np.intp]:
    """Column permutation per frequency that makes each column one continuous wave branch.

    Row 0 keeps the input order. At step i each branch is predicted by linear extrapolation from rows
    i-1 and i-2 (constant from row 0 at i = 1), and the roots of row i are assigned to the
    predictions minimising the summed distance |k - k_pred| (Hungarian method;
    docs/theory/rail_models.md#dispersion-curves-branch-tracking-and-wave-labels).

    Parameters
    ----------
    omega : array_like, shape (F,)
        Frequencies (any unit, monotonic; only their spacing is used).
    wavenumbers : array_like, shape (F, n), complex
        Wavenumbers (1/m), unordered within each row.

    Returns
    -------
    ndarray of intp, shape (F, n)
        ``order`` such that ``take_along_axis(wavenumbers, order, axis=1)`` has branch j in column j.
    """
    from scipy.optimize import linear_sum_assignment  # local import keeps module import cheap

    w = np.asarray(omega, dtype=float).ravel()
    k = np.asarray(wavenumbers, dtype=complex)
    if k.ndim != 2 or k.shape[0] != w.size:
        raise ValueError(f"wavenumbers of shape {k.shape} do not fit {w.size} frequencies")
    num_f, num_w = k.shape
    order = np.empty((num_f, num_w), dtype=np.intp)
    if num_f == 0:
        return order
    order[0] = np.arange(num_w)
    tracked = np.empty_like(k)
    tracked[0] = k[0]
    for i in range(1, num_f):
        if i >= 2 and w[i - 1] != w[i - 2]:
            slope = (tracked[i - 1] - tracked[i - 2]) / (w[i - 1] - w[i - 2])
            predicted = tracked[i - 1] + slope * (w[i] - w[i - 1])
        else:
            predicted = tracked[i - 1]
        cost = np.abs(k[i][:, None] - predicted[None, :])  # (root, branch)
        roots, branches = linear_sum_assignment(cost)
        order[i, branches] = roots
        tracked[i] = k[i, order[i]]
    return order


def reorder_waves(array: ArrayLike, order: NDArray[np.intp]) -> NDArray:
    """Apply a :func:`branch_order` permutation to per-wave data on the last axis.

    Parameters
    ----------
    array : array_like, shape (F, n) or (F, m, n)
        Per-wave data, e.g. wavenumbers (1/m) or wave shapes (columns per wave); any unit.
    order : ndarray of intp, shape (F, n)
        Permutation from :func:`branch_order`.

    Returns
    -------
    ndarray, shape of ``array``
        The data with wave j of every frequency in column j.
    """
    a = np.asarray(array)
    idx = order if a.ndim == 2 else order[:, None, :]
    return np.take_along_axis(a, np.broadcast_to(idx, a.shape[:-1] + order.shape[-1:]), axis=-1)


def track_branches(omega: ArrayLike, wavenumbers: ArrayLike) -> NDArray[np.complex128]:
    """Wavenumbers reordered so that each column follows one wave across frequency.

    Branches are carried through crossings unswapped (method: :func:`branch_order`).

    Parameters
    ----------
    omega : array_like, shape (F,)
        Frequencies (any unit, monotonic).
    wavenumbers : array_like, shape (F, n), complex
        Wavenumbers (1/m), unordered within each row.

    Returns
    -------
    ndarray, shape (F, n), complex
        Branch-tracked wavenumbers (1/m).
    """
    k = np.asarray(wavenumbers, dtype=complex)
    return reorder_waves(k, branch_order(omega, k))


def energy_fractions(shapes: ArrayLike, mass: ArrayLike) -> NDArray[np.float64]:
    """Share of each coordinate in the kinetic energy diag(M) |Q|^2 of each wave.

    Only the real diagonal of ``mass`` is used, so that translations and rotations are compared in the
    same unit (energy).

    Parameters
    ----------
    shapes : array_like, shape (F, n_dof, n)
        Wave shapes, one per column (m or rad per unit amplitude).
    mass : array_like, shape (n_dof, n_dof) or (F, n_dof, n_dof)
        Mass matrix per unit length M (kg/m, kg m).

    Returns
    -------
    ndarray, shape (F, n_dof, n)
        Fractions (-), summing to 1 over the coordinates of each wave.
    """
    q = np.asarray(shapes)
    m = np.real(np.diagonal(np.asarray(mass), axis1=-2, axis2=-1))  # (n_dof,) or (F, n_dof)
    energy = m[..., :, None] * np.abs(q) ** 2
    total = energy.sum(axis=-2, keepdims=True)
    return energy / np.where(total > 0, total, 1.0)


def dominant_dof(shapes: ArrayLike, mass: ArrayLike) -> NDArray[np.intp]:
    """Index of the coordinate with the largest kinetic-energy share of each wave (a wave label).

    Parameters
    ----------
    shapes, mass : array_like
        As for :func:`energy_fractions`.

    Returns
    -------
    ndarray of intp, shape (F, n)
        Coordinate index (into the rail's ``dof_names``), e.g. that of u_f for foot flapping.
    """
    return np.argmax(energy_fractions(shapes, mass), axis=-2)


def tracked_waves(
    omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Branch-tracked wavenumbers and wave shapes of the waves towards +z of a waveguide.

    Wavenumbers are those of :func:`railfw.kernels.waveguide.wavenumbers` (k = i lambda, Im k <= 0);
    shapes are the displacement parts of the state eigenvectors, reordered alike.

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    mass, d2, d1, stiffness : array_like, shape (n, n) or (F, n, n)
        M, D, G, K of eq. (2.11) (units: :mod:`railfw.kernels.waveguide`).

    Returns
    -------
    wavenumbers : ndarray, shape (F, n), complex
        k (1/m), one branch per column.
    shapes : ndarray, shape (F, n, n), complex
        Wave shapes Q (columns), in the same order.
    """
    from railfw.kernels.waveguide import waveguide_modes

    modes = waveguide_modes(omega, mass, d2, d1, stiffness)
    k = 1j * modes.exponents_right
    order = branch_order(omega, k)
    return reorder_waves(k, order), reorder_waves(modes.shapes_right, order)
