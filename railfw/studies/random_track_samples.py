"""The random_track study's solve: a sample's responses, and a sample worker's unit of work (thesis ch. 5).

Sample k's track is :meth:`railfw.assembly.random_layout.RandomTrack.layout`; it is solved at all
frequencies in the process it lands in (chunks within the solver's memory budget,
:func:`railfw.studies.engine.solve_in_process`), and only its point receptance, decay-point transfer
receptance and eq. 5.8 sums travel back.

Kept free of xarray and the study so a worker process imports little (like :mod:`railfw.solvers.chunks`).
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw.assembly.random_layout import RandomTrack
from railfw.interfaces import SupportValues
from railfw.kernels.vibration import rail_vibration_sum, sleeper_vibration_sum
from railfw.solvers.base import TrackProblem, TrackSolver
from railfw.studies.engine import sleeper_displacement, solve_in_process

__all__ = ["SampleJob", "SampleResult", "loaded_sample", "solve_layout", "solve_samples", "UNIFORM"]

#: sample index that stands for the uniform (mean) track in :func:`solve_samples`
UNIFORM = -1


@dataclass(frozen=True)
class SampleJob:
    """Everything a worker needs to build and solve samples (picklable).

    ``positions``: response points (m) solved besides the point receptance, ``decay_index`` the
    one of the decay rate; ``vibration``: (first index of the eq. 5.8 points in ``positions``,
    their dz in m, the number of sleepers nearest the force) or None.
    """

    track: RandomTrack
    solver: TrackSolver
    frequency: NDArray
    positions: NDArray
    decay_index: int
    vibration: tuple[int, float, int] | None = None
    #: static wheel loads on every sample: (the wheels, the preload settings), or None (unloaded)
    preload: tuple[Any, Any] | None = None


@dataclass(frozen=True)
class SampleResult:
    """One sample's outputs per unit force: point receptance (with the passive wheels), decay-point transfer, sums."""

    positions: NDArray
    values: SupportValues
    point: NDArray
    decay_transfer: NDArray
    rail_vibration: NDArray | None
    sleeper_vibration: NDArray | None


def loaded_sample(job: SampleJob, positions: NDArray, values: SupportValues) -> TrackProblem:
    """Sample's track; under static wheel loads (``job.preload``) every support at its preload on
    this layout (the static beam on the sample's own positions), the sample's random pad and ballast
    factors then acting on the preloaded stiffnesses (docs/theory/random_track.md, "Under load")."""
    problem = job.track.problem(positions, values)
    if job.preload is None:
        return problem
    from railfw.assembly.preload import loaded_problem

    wheels, settings = job.preload
    logger = logging.getLogger("railfw")
    level = logger.level
    logger.setLevel(logging.ERROR)  # the preload's notes were given once, for the mean track
    try:
        loaded, _ = loaded_problem(problem, wheels, settings)
    finally:
        logger.setLevel(level)
    # the factors of every support of the problem: the sample's own and, with the periodic far
    # field, the mean track's on the supports continuing it (with_mean_far_field)
    count = problem.positions.size
    drawn, base = problem.values.broadcast(count), job.track.base  # base: uniform, the configured values
    pad = np.asarray(drawn.pad_stiffness) / float(np.asarray(base.pad_stiffness).ravel()[0])
    ballast = np.asarray(drawn.ballast_stiffness) / float(np.asarray(base.ballast_stiffness).ravel()[0])
    values = loaded.values.broadcast(count)
    scaled = values.replace(pad_stiffness=np.asarray(values.pad_stiffness) * pad,
                            ballast_stiffness=np.asarray(values.ballast_stiffness) * ballast)
    return dataclasses.replace(loaded, values=scaled)


def solve_layout(job: SampleJob, positions: NDArray, values: SupportValues) -> SampleResult:
    """Solve one layout at all of the job's frequencies and sum its vibration (eq. 5.8) if asked for."""
    problem = loaded_sample(job, positions, values)
    response = solve_in_process(job.solver, problem, job.frequency, job.positions)
    rail = sleeper = None
    if job.vibration is not None:
        omega = 2 * np.pi * job.frequency
        first, dz, sleepers = job.vibration
        rail = rail_vibration_sum(omega, response.transfer[:, first:], dz)
        order = np.argsort(np.abs(problem.positions), kind="stable")[:sleepers]
        displacement = sleeper_displacement(problem, omega, order, response.port_displacement[:, order])
        sleeper = sleeper_vibration_sum(omega, displacement)
    solved = values
    if job.preload is not None:  # the support values as solved: at their preload (the sample's own supports)
        keys = np.round(np.asarray(problem.positions, dtype=float) / 1e-9).astype(np.int64)
        index = {k: i for i, k in enumerate(keys)}
        own = np.array([index[k] for k in np.round(np.asarray(positions, dtype=float) / 1e-9).astype(np.int64)])
        solved = problem.values.broadcast(keys.size).take(own)
    return SampleResult(positions, solved, response.point[:, 0], response.transfer[:, job.decay_index], rail, sleeper)


def solve_samples(job: SampleJob, samples: NDArray) -> list[SampleResult]:
    """The unit of work of a sample worker: build and solve samples ``samples`` (indices; UNIFORM: the
    uniform track, solved in a worker beside the samples rather than after them)."""
    track = job.track
    return [solve_layout(job, *(track.uniform_layout() if int(k) == UNIFORM else track.layout(int(k))))
            for k in np.asarray(samples)]
