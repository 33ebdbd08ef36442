"""The train_noise study's solve: one wheel's case, and a frequency-chunk worker's unit of work (thesis eq. 8.4-8.6).

Case j is the track with the excitation at wheel j (positions shifted so that z_j = 0) and the
other wheels on the rail. The solver gives the port displacements of every support and wheel
per unit force; the rail head and foot along the window and the sleepers follow by superposing
the free rail's response to the unit force and to the forces the supports and wheels take up
(eq. 2.42, 8.4; continuous foundation: the supported rail's Green's function and the wheels'
forces). Only the weighted sums of squared displacements travel back (F x outputs numbers).

Kept free of xarray and the study so a worker process imports little (like
:mod:`railfw.solvers.chunks`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railfw.solvers.base import TrackProblem, TrackSolver
from railfw.solvers.continuous import foundation_stiffness
from railfw.solvers.discrete import PointSet, attachment_set, observe
from railfw.studies.engine import join_chunks, sleeper_displacement

__all__ = ["TrainCase", "CaseResult", "solve_case", "solve_cases"]

#: frequencies per block of the observation sums (bounds the (F, P, N, o, p) Green's function array)
OBSERVE_BLOCK = 32


@dataclass(frozen=True)
class TrainCase:
    """Wheel j's track (excitation at z = 0) and where its responses are summed (m, in that frame).

    ``rail_points``/``rail_weights``: the window's rail points and trapezoidal weights;
    ``sleepers``: indices of the window's supports (discrete), or their positions (continuous);
    ``sleeper_weights`` their weights.
    """

    solver: TrackSolver
    problem: TrackProblem
    rail_points: NDArray
    rail_weights: NDArray
    sleepers: NDArray
    sleeper_weights: NDArray


@dataclass(frozen=True)
class CaseResult:
    """Per unit force: rail point receptance at the contact (F,) m/N; weighted sums (F, o) and (F,) m^2/N^2."""

    point: NDArray
    rail: NDArray
    sleeper: NDArray


def solve_case(case: TrainCase, frequency: NDArray) -> CaseResult:
    """Solve wheel j's track at ``frequency`` (Hz) and sum its squared rail and sleeper displacements."""
    frequency = np.asarray(frequency, dtype=float)
    return join_chunks([_solve_block(case, frequency[i : i + OBSERVE_BLOCK])
                        for i in range(0, frequency.size, OBSERVE_BLOCK)])


def _solve_block(case: TrainCase, frequency: NDArray) -> CaseResult:
    omega = 2 * np.pi * np.asarray(frequency, dtype=float)
    problem = case.problem
    rail = problem.rail
    response = case.solver.solve(omega, problem, np.zeros(1))
    force = rail.excitation()[:, None]
    outputs = problem.output_matrix()
    ports = problem.port_matrix()
    sets, taken = [], []
    if problem.support == "discrete":
        green = rail.green_function(omega)
        stiffness = problem.support_law.dynamic_stiffness(omega, problem.values, rail.support_ports())
        sets.append(PointSet(np.asarray(problem.positions, dtype=float), ports, stiffness))
        taken.append(np.einsum("fnpq,fnq->fnp", stiffness, response.port_displacement))
    else:
        green = rail.green_function(omega, foundation_stiffness(omega, problem))
    attached = attachment_set(omega, problem)
    if attached is not None:
        sets.append(attached)
        taken.append(np.einsum("fnpq,fnq->fnp", attached.stiffness, response.attachment_displacement))
    displacement = observe(green, case.rail_points, outputs, force, sets, taken)  # (F, P, o)
    rail_sum = np.einsum("p,fpo->fo", case.rail_weights, np.abs(displacement) ** 2)
    if problem.support == "discrete":
        ports_at = response.port_displacement[:, case.sleepers]
    else:
        ports_at = observe(green, np.asarray(case.sleepers, dtype=float), ports, force, sets, taken)
    sleeper = sleeper_displacement(problem, omega, case.sleepers, ports_at)
    sleeper_sum = (np.abs(sleeper) ** 2) @ case.sleeper_weights
    return CaseResult(response.point[:, 0], rail_sum, sleeper_sum)


def solve_cases(cases: tuple[TrainCase, ...], frequency: NDArray) -> tuple[CaseResult, ...]:
    """:func:`solve_case` for every case on one frequency chunk (one worker's unit of work)."""
    return tuple(solve_case(case, frequency) for case in cases)
