"""Track response solvers: discrete supports by Green's function superposition, continuous foundation."""

from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver
from railfw.solvers.continuous import ContinuousSolver
from railfw.solvers.discrete import DiscreteGreenSolver

__all__ = ["TrackProblem", "TrackResponse", "TrackSolver", "ContinuousSolver", "DiscreteGreenSolver", "solver_for"]


def solver_for(problem: TrackProblem, symmetry: str = "auto") -> TrackSolver:
    """The solver for a track: continuous foundation or discrete Green's function superposition."""
    if problem.support == "continuous":
        return ContinuousSolver()
    return DiscreteGreenSolver(symmetry=symmetry)
