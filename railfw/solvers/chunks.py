"""The unit of work a frequency-chunk worker process runs: one solver call on a chunk of frequencies.

Kept apart from the studies so that a worker imports only numpy and the solver, rail and support
modules it unpickles (no xarray, Hydra or matplotlib): a cold worker starts in about half a second.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["solve_chunk"]


def solve_chunk(
    solver: TrackSolver, problem: TrackProblem, positions: NDArray, supports: NDArray | None, frequency: NDArray
) -> TrackResponse:
    """``solver.solve`` at ``frequency`` (Hz); only the port displacements of ``supports`` (indices) if given."""
    response = solver.solve(2 * np.pi * frequency, problem, positions)
    if supports is None:
        return response
    # only the port displacements asked for travel back from a worker process
    return TrackResponse(response.point, response.transfer, response.port_displacement[:, supports])
