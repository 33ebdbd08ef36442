"""Dispersion analysis of waveguide rail models: branch tracking, decay rates, wave labels.

The waveguide engine (:mod:`railfw.kernels.waveguide`) returns, at every frequency, the n
wavenumbers of the waves towards +z in no particular order (eigenvalue order). To draw
dispersion curves (thesis Fig. 2.4, 2.6-2.8, 3.x) each wave must be followed across frequency:

* :func:`branch_order` / :func:`track_branches` reorder the columns so that column j is one
  wave at all frequencies. At each frequency step the new roots are assigned to the branches by
  minimising sum |k_i(f) - k_pred,j| (Hungarian method, ``scipy.optimize.linear_sum_assignment``),
  where k_pred is the linear extrapolation of each branch from its two previous points. The
  extrapolation carries branches straight through crossings instead of swapping them.
* :func:`decay_rate_per_wave`: 8.686 |Im k| dB/m (eq. 2.24), i.e. :func:`railfw.kernels.decay.wave_decay_rate`.
* :func:`energy_fractions` / :func:`dominant_dof`: which generalised coordinate carries most of
  the kinetic energy (diag(M) |Q|^2) of each wave -- a label such as "u_f" for foot flapping.
* :func:`tracked_waves`: wavenumbers and wave shapes of a waveguide, branch-tracked.

Cut-on frequencies are :func:`railfw.kernels.waveguide.cuton_frequencies` (eq. 2.13).

=========  ===============  ======================================================
symbol     variable         meaning, unit
=========  ===============  ======================================================
omega      ``omega``        angular frequency, rad/s, shape (F,)
k          ``wavenumbers``  complex wavenumbers, 1/m, shape (F, n)
Q          ``shapes``       wave shapes (columns), shape (F, n_dof, n)
Delta      decay rate       dB/m
=========  ===============  ======================================================

Pure numpy (plus scipy's assignment solver); the loop over frequency steps is bookkeeping on
n x n problems, O(F n^3).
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

    Parameters
    ----------
    omega : (F,) frequencies (any unit, monotonic; only their spacing is used).
    wavenumbers : (F, n) complex wavenumbers, unordered within each row.

    Returns
    -------
    (F, n) integer array ``order`` such that ``take_along_axis(wavenumbers, order, axis=1)`` has
    branch j in column j. Row 0 keeps the input order; at step i each branch is predicted by
    linear extrapolation from rows i-1 and i-2 (constant from row 0 at i = 1), and the roots of
    row i are assigned to the predictions minimising the summed distance |k - k_pred|.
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

    ``array`` is (F, n) (e.g. wavenumbers) or (F, m, n) (e.g. wave shapes, columns per wave).
    """
    a = np.asarray(array)
    idx = order if a.ndim == 2 else order[:, None, :]
    return np.take_along_axis(a, np.broadcast_to(idx, a.shape[:-1] + order.shape[-1:]), axis=-1)


def track_branches(omega: ArrayLike, wavenumbers: ArrayLike) -> NDArray[np.complex128]:
    """Wavenumbers (F, n) reordered so that each column follows one wave across frequency.

    See :func:`branch_order` for the method; branches are carried through crossings unswapped.
    """
    k = np.asarray(wavenumbers, dtype=complex)
    return reorder_waves(k, branch_order(omega, k))


def energy_fractions(shapes: ArrayLike, mass: ArrayLike) -> NDArray[np.float64]:
    """Share of each DOF in the kinetic energy diag(M) |Q|^2 of each wave, (F, n_dof, n).

    ``shapes`` (F, n_dof, n) has one wave shape per column; ``mass`` is (n_dof, n_dof) or
    (F, n_dof, n_dof) (only its real diagonal is used, so that translations and rotations
    are compared in the same unit).
    """
    q = np.asarray(shapes)
    m = np.real(np.diagonal(np.asarray(mass), axis1=-2, axis2=-1))  # (n_dof,) or (F, n_dof)
    energy = m[..., :, None] * np.abs(q) ** 2
    total = energy.sum(axis=-2, keepdims=True)
    return energy / np.where(total > 0, total, 1.0)


def dominant_dof(shapes: ArrayLike, mass: ArrayLike) -> NDArray[np.intp]:
    """Index of the DOF with the largest kinetic-energy share of each wave, (F, n)."""
    return np.argmax(energy_fractions(shapes, mass), axis=-2)


def tracked_waves(
    omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Branch-tracked wavenumbers (F, n) and wave shapes (F, n_dof, n) of the +z waves.

    Wavenumbers are those of :func:`railfw.kernels.waveguide.wavenumbers` (k = i lambda, Im k <= 0);
    shapes are the displacement parts of the state eigenvectors, reordered alike.
    """
    from railfw.kernels.waveguide import waveguide_modes

    modes = waveguide_modes(omega, mass, d2, d1, stiffness)
    k = 1j * modes.exponents_right
    order = branch_order(omega, k)
    return reorder_waves(k, order), reorder_waves(modes.shapes_right, order)
