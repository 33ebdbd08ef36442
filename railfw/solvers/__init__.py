"""Track response solvers: discrete supports (Green's function superposition or wave scattering), continuous."""

from __future__ import annotations

from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver
from railfw.solvers.continuous import ContinuousSolver
from railfw.solvers.discrete import DiscreteGreenSolver
from railfw.solvers.wave import WaveScatteringSolver

__all__ = [
    "TrackProblem",
    "TrackResponse",
    "TrackSolver",
    "ContinuousSolver",
    "DiscreteGreenSolver",
    "WaveScatteringSolver",
    "solver_for",
    "SOLVER_NAMES",
    "FAR_FIELDS",
]

SOLVER_NAMES = ("auto", "wave", "dense")
FAR_FIELDS = ("free", "periodic")


def solver_for(
    problem: TrackProblem, name: str = "auto", far_field: str = "free", symmetry: str = "auto"
) -> TrackSolver:
    """The solver for a track.

    Continuous foundation: :class:`ContinuousSolver`. Discrete supports: ``"wave"`` scattering
    (O(N), ``far_field`` free or periodic), ``"dense"`` Green's function superposition (any rail,
    finite layout only), ``"auto"``: wave scattering when the rail has waves
    (:meth:`~railfw.interfaces.RailModel.has_waves`: waveguide matrices or closed-form waves).
    """
    if problem.support == "continuous":
        return ContinuousSolver()
    if name == "wave" or (name == "auto" and problem.rail.has_waves()):
        return WaveScatteringSolver(far_field=far_field)
    if far_field != "free":
        from railfw.errors import ConfigError

        raise ConfigError(
            "solver.far_field", far_field,
            "the dense solver models the finite layout only: add solver.far_field=free (or use solver.name=wave)",
        )
    return DiscreteGreenSolver(symmetry=symmetry)
