"""Continuously supported rail: Green's function of the supported waveguide (eq. 2.20-2.34, 3.20)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railfw.kernels.waveguide import green_matrix, waveguide_modes
from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["ContinuousSolver", "supported_modes"]


def supported_modes(omega: NDArray, problem: TrackProblem):
    """Waves of the rail on its continuous foundation: K = K_R + B Z_c B^T (eq. 2.23, 3.7)."""
    mats = problem.rail.matrices(omega)
    ports = problem.rail.support_ports()
    per_length = problem.values.mean().scaled(1.0 / problem.spacing)
    z_cont = problem.support_law.dynamic_stiffness(omega, per_length, ports)[:, 0]  # (F, p, p)
    b = problem.port_matrix()
    stiffness = np.asarray(mats.stiffness, dtype=complex) + np.einsum("ia,fab,jb->fij", b, z_cont, b)
    return waveguide_modes(omega, mats.mass, mats.d2, mats.d1, stiffness)


class ContinuousSolver(TrackSolver):
    """Point and transfer responses of a rail on a continuous foundation."""

    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        modes = supported_modes(omega, problem)
        force = problem.rail.excitation()[:, None]
        outputs = problem.output_matrix()
        point = green_matrix(modes, 0.0, outputs=outputs, inputs=force)[:, 0, :, 0]
        transfer = green_matrix(modes, positions, outputs=outputs[:, :1], inputs=force)[:, :, 0, 0]
        ports = len(problem.rail.support_ports())
        return TrackResponse(point, transfer, np.zeros((omega.size, 0, ports), dtype=complex))
