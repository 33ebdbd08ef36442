"""Discretely supported rail by Green's function superposition (thesis ch. 2.5, 3.5, 4.5, 5.3).

Each support n at z_n is replaced by the unknown port forces -Z_n y_n, with y_n = B^T q(z_n) the
rail displacement at the support's ports (eq. 2.36, 4.15). At the supports (eq. 2.43, 4.16, 5.2)

    y_m + sum_n B^T g(z_m - z_n) B Z_n y_n = B^T g(z_m - z_F) f,

one dense complex system of size N p per frequency, solved stacked over frequency. Any support
positions work (random spacing). When the layout, the support values and the projected Green's
functions are all symmetric about the excitation point the system is folded to its half
(y_n = y_-n, eq. 2.41-2.47), an exact reduction that costs 1/8 of the dense solve.

Round-off floor
---------------
The transfer receptance is a sum of O(1) terms (eq. 2.42) of the size of the point receptance, so
its absolute error is about eps N p |alpha(0)| (measured 1.4-2.4 eps N p on the chapter 2, 3, 5
and 6 tracks, N = 200, p = 1 and 2). Far transfer receptances below that floor (strong decay, e.g. 15 m at
250-400 Hz on the chapter 6 track) are lost. :func:`roundoff_limited` flags every value whose
estimated error exceeds 1 % (0.1 dB); the receptance study records the flags and warns where a
reported result depends on them. The wave scattering solver has no such floor.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from railfw.interfaces import GreenFunction
from railfw.solvers.base import _DENSE_LU_COST, TrackProblem, TrackResponse, TrackSolver

__all__ = ["DiscreteGreenSolver", "mirror_index", "roundoff_limited"]

#: positions closer than this (m) count as equal when looking for repeated separations
_POSITION_RESOLUTION = 1e-9
#: absolute error of the dense transfer receptance in units of eps N p |point| (measured <= 2.4)
ROUNDOFF_FACTOR = 2.0
#: relative error of a transfer receptance above which it counts as lost (1 %, about 0.1 dB)
ROUNDOFF_TOLERANCE = 1e-2


def roundoff_limited(point: NDArray, transfer: NDArray, unknowns: int) -> NDArray[np.bool_]:
    """Transfer receptances (F, P) the dense solve cannot resolve: estimated relative error > 1 %.

    ``point`` (F,) and ``transfer`` (F, P) in m/N; ``unknowns`` N p of the dense system. The error
    estimate is ROUNDOFF_FACTOR eps N p |point| / |transfer| (module docstring).
    """
    floor = ROUNDOFF_FACTOR * np.finfo(float).eps * unknowns / ROUNDOFF_TOLERANCE
    return np.abs(transfer) < floor * np.abs(np.asarray(point))[:, None]


def _green_at(green: GreenFunction, separations: NDArray, outputs: NDArray, inputs: NDArray) -> NDArray:
    """Projected Green's function at an array of separations, evaluated once per distinct value.

    Returns shape (F, *separations.shape, a, b). Uniform layouts have only O(N) distinct
    separations, so the exponentials cost O(N) instead of O(N^2) per frequency.
    """
    keys = np.round(separations / _POSITION_RESOLUTION).astype(np.int64)
    unique_keys, inverse = np.unique(keys.ravel(), return_inverse=True)
    values = green(unique_keys * _POSITION_RESOLUTION, outputs, inputs)
    gathered = values[:, inverse]
    return gathered.reshape(values.shape[0], *separations.shape, *values.shape[2:])


def mirror_index(positions: NDArray) -> NDArray[np.intp] | None:
    """Index of the support mirrored about z = 0 for each support, or None if there is none."""
    keys = np.round(positions / _POSITION_RESOLUTION).astype(np.int64)
    lookup = {key: i for i, key in enumerate(keys)}
    if len(lookup) != keys.size:
        return None
    mirror = [lookup.get(-key) for key in keys]
    if any(m is None for m in mirror):
        return None
    return np.array(mirror, dtype=np.intp)


def _values_symmetric(problem: TrackProblem, mirror: NDArray[np.intp]) -> bool:
    values = problem.values
    return all(np.array_equal(arr, arr[mirror]) for arr in values.__dict__.values())


def _green_even(green: GreenFunction, probe: float, outputs: NDArray, inputs: NDArray) -> bool:
    pair = green(np.array([probe, -probe]), outputs, inputs)
    scale = np.max(np.abs(pair)) or 1.0
    return bool(np.max(np.abs(pair[:, 0] - pair[:, 1])) <= 1e-9 * scale)


class DiscreteGreenSolver(TrackSolver):
    """Green's function superposition for arbitrary support positions (dense stacked solve).

    Parameters
    ----------
    symmetry : "auto" folds symmetric problems to half size; "off" always solves the full system.
    """

    def __init__(self, symmetry: Literal["auto", "off"] = "auto") -> None:
        self.symmetry = symmetry

    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        rail = problem.rail
        green = rail.green_function(omega)
        ports = rail.support_ports()
        b = problem.port_matrix()  # (n, p)
        force = rail.excitation()[:, None]  # (n, 1)
        outputs = problem.output_matrix()  # (n, o)
        z = np.asarray(problem.positions, dtype=float)
        stiffness = problem.support_law.dynamic_stiffness(omega, problem.values, ports)  # (F, N, p, p)

        mirror = self._mirror(problem, green, b, force, outputs)
        if mirror is None:
            port_disp = self._solve_full(green, z, b, force, stiffness)
        else:
            port_disp = self._solve_folded(green, z, b, force, stiffness, mirror)

        support_force = np.einsum("fnpq,fnq->fnp", stiffness, port_disp)  # Z_n y_n, (F, N, p)
        point = self._observe(green, np.zeros(1), z, outputs, b, force, support_force)[:, 0]
        at = np.atleast_1d(np.asarray(positions, float))
        transfer = self._observe(green, at, z, outputs[:, :1], b, force, support_force)[..., 0]
        return TrackResponse(point, transfer, port_disp)

    def estimated_seconds(self, problem: TrackProblem, positions: NDArray, num_frequencies: int) -> float:
        """The dense cost model of :class:`TrackSolver`, with the LU cost / 8 for a foldable layout."""
        full = super().estimated_seconds(problem, positions, num_frequencies)
        mirror = mirror_index(np.asarray(problem.positions, dtype=float)) if self.symmetry == "auto" else None
        if mirror is None or not _values_symmetric(problem, mirror):
            return full
        unknowns = np.size(problem.positions) * len(problem.rail.support_ports())
        lu = num_frequencies * _DENSE_LU_COST * unknowns**3
        return full - lu + lu / 8

    def roundoff_limited(self, problem: TrackProblem, point: NDArray, transfer: NDArray) -> NDArray[np.bool_]:
        """Transfer receptances below the dense sum's round-off floor (module docstring), (F, P)."""
        unknowns = np.size(problem.positions) * len(problem.rail.support_ports())
        return roundoff_limited(point, transfer, unknowns)

    def _mirror(self, problem, green, b, force, outputs) -> NDArray[np.intp] | None:
        if self.symmetry == "off":
            return None
        mirror = mirror_index(np.asarray(problem.positions, dtype=float))
        if mirror is None or not _values_symmetric(problem, mirror):
            return None
        probe = float(problem.spacing) * 0.731  # any separation not a multiple of the spacing
        even = _green_even(green, probe, b, b) and _green_even(green, probe, b, force) and _green_even(
            green, probe, outputs, b
        )
        return mirror if even else None

    @staticmethod
    def _solve_full(green, z, b, force, stiffness) -> NDArray:
        num_f, num_s, num_p = stiffness.shape[:3]
        coupling = _green_at(green, z[:, None] - z[None, :], b, b)  # (F, N, N, p, p)
        rhs = _green_at(green, z, b, force)[..., 0]  # (F, N, p)
        return _solve_system(coupling, stiffness, rhs)

    @staticmethod
    def _solve_folded(green, z, b, force, stiffness, mirror) -> NDArray:
        half = np.flatnonzero(z >= -_POSITION_RESOLUTION / 2)
        partner = mirror[half]
        zh = z[half]
        coupling = _green_at(green, zh[:, None] - zh[None, :], b, b)
        folded = _green_at(green, zh[:, None] - z[partner][None, :], b, b)
        distinct = partner != half  # the support at z = 0 has no separate mirror image
        coupling = coupling + folded * distinct[None, None, :, None, None]
        rhs = _green_at(green, zh, b, force)[..., 0]
        y_half = _solve_system(coupling, stiffness[:, half], rhs)
        full = np.empty((stiffness.shape[0], z.size, stiffness.shape[2]), dtype=complex)
        full[:, half] = y_half
        full[:, partner] = y_half
        return full

    @staticmethod
    def _observe(green, at, z, outputs, b, force, support_force) -> NDArray:
        """Outputs at positions ``at``: C^T g(x) f - sum_n C^T g(x - z_n) B Z_n y_n (eq. 2.42, 4.15)."""
        direct = _green_at(green, at, outputs, force)[..., 0]  # (F, P, o)
        from_supports = _green_at(green, at[:, None] - z[None, :], outputs, b)  # (F, P, N, o, p)
        return direct - np.einsum("fxnop,fnp->fxo", from_supports, support_force)


def _solve_system(coupling: NDArray, stiffness: NDArray, rhs: NDArray) -> NDArray:
    """Solve (I + H Z) y = h stacked over frequency; H (F, N, N, p, p), Z (F, N, p, p), h (F, N, p)."""
    num_f, num_s, _, num_p, _ = coupling.shape
    if num_p == 1:
        system = coupling[..., 0, 0] * stiffness[:, None, :, 0, 0]
    else:
        system = np.einsum("fmnac,fncb->fmanb", coupling, stiffness).reshape(num_f, num_s * num_p, num_s * num_p)
    size = num_s * num_p
    system[:, np.arange(size), np.arange(size)] += 1.0
    solution = np.linalg.solve(system, rhs.reshape(num_f, size)[..., None])[..., 0]
    return solution.reshape(num_f, num_s, num_p)
