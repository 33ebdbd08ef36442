"""Continuously supported rail: Green's function of the supported waveguide (eq. 2.20-2.34, 3.20)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["ContinuousSolver", "foundation_stiffness"]


def foundation_stiffness(omega: NDArray, problem: TrackProblem) -> NDArray:
    """Per-length foundation dynamic stiffness at the rail's ports, (F, p, p): mean values / spacing."""
    per_length = problem.values.mean().scaled(1.0 / problem.spacing)
    return problem.support_law.dynamic_stiffness(omega, per_length, problem.rail.support_ports())[:, 0]


class ContinuousSolver(TrackSolver):
    """Point and transfer responses of a rail on a continuous foundation (eq. 2.20-2.34)."""

    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        green = problem.rail.green_function(omega, foundation_stiffness(omega, problem))
        force = problem.rail.excitation()[:, None]
        outputs = problem.output_matrix()
        point = green(np.zeros(1), outputs, force)[:, 0, :, 0]
        transfer = green(np.asarray(positions, float), outputs[:, :1], force)[:, :, 0, 0]
        at_ports = green(np.zeros(1), problem.port_matrix(), force)[:, :, :, 0]  # (F, 1, p) at z = 0
        return TrackResponse(point, transfer, at_ports)

    def bytes_per_frequency(self, problem: TrackProblem, num_positions: int) -> float:
        """Working memory per frequency, bytes: the waveguide's eigen-decomposition and P projections."""
        n = int(problem.port_matrix().shape[0])
        outputs = len(problem.rail.outputs())
        return 16.0 * (40 * n * n + 4 * (num_positions + 1) * n * (outputs + 1))

    def estimated_seconds(self, problem: TrackProblem, positions: NDArray, num_frequencies: int) -> float:
        """Estimated run time, s: one eigen-decomposition of size 2n and P projections per frequency."""
        n = int(problem.port_matrix().shape[0])
        return num_frequencies * (1.2e-7 * (2 * n) ** 3 + 1.0e-7 * (np.size(positions) + 1) * n)
