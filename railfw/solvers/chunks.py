"""The unit of work a frequency-chunk worker process runs: one solver call on a chunk of frequencies.

Kept apart from the studies so that a worker imports only numpy and the solver, rail and support
modules it unpickles (no xarray, Hydra or matplotlib), and a cold worker starts quickly (see
docs/performance.md, "After integration (idle machine, one BLAS thread)").
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["solve_chunk", "solve_chunk_many"]


def solve_chunk(
    solver: TrackSolver, problem: TrackProblem, positions: NDArray, supports: NDArray | None, frequency: NDArray
) -> TrackResponse:
    """``solver.solve`` at ``frequency`` (Hz); only the port displacements of ``supports`` (indices) if given."""
    if supports is None:
        return solver.solve(2 * np.pi * frequency, problem, positions)
    # only the port displacements asked for are computed (where the solver can) and travel back
    return solver.solve_ports(2 * np.pi * frequency, problem, positions, supports)


def solve_chunk_many(
    cases: tuple[tuple[TrackSolver, TrackProblem, NDArray, NDArray | None], ...], frequency: NDArray
) -> tuple[TrackResponse, ...]:
    """:func:`solve_chunk` for several (solver, problem, positions, supports) on one frequency chunk.

    Tracks of one rail share its free waves within the process (the wave solver's cache), so a
    chunk that solves them together decomposes each frequency once.
    """
    return tuple(solve_chunk(*case, frequency) for case in cases)
