"""The engine the studies share: run settings, coverage checks and the track solves over frequency.

:func:`solve_tracks` (and :func:`solve_track`) solve track problems at a frequency axis, chunked
and mapped over the processes by the one rule of :mod:`railfw.parallel.policy`; :func:`solve_in_process`
solves one in this process (a worker's unit of work). :func:`join_chunks` joins the results of
consecutive frequency chunks; :func:`sleeper_displacement` gives the sleepers' motion from the
rail's port displacements (eq. 2.18b, 2.19).

Kept free of xarray, so that a worker process importing a study's unit of work imports little.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.interfaces import SupportValues
from railfw.parallel import policy
from railfw.solvers import FAR_FIELDS, SOLVER_NAMES, TrackProblem, TrackResponse, TrackSolver, solver_for
from railfw.solvers.chunks import solve_chunk, solve_chunk_many

__all__ = [
    "solver_options", "n_jobs", "seed", "requested_positions", "nearest_support", "check_coverage", "solve_track",
    "solve_tracks", "solve_in_process", "join_chunks", "sleeper_displacement",
    "sleeper_receptance", "COVERAGE_MARGIN_SPANS", "COVERAGE_CAUSES",
]

T = TypeVar("T")

#: supports needed beyond the farthest response position (spans) before a response counts as converged
COVERAGE_MARGIN_SPANS = 10
#: config key asking for far response positions -> (what it asks for, how to ask for less)
COVERAGE_CAUSES = {
    "study.decay_spans": ("the decay-rate position (study.decay_spans spans from the excitation)",
                          "lower study.decay_spans"),
    "study.tdr": ("the EN 15461 track-decay positions (study.tdr=true, 66 bays)", "set study.tdr=false"),
    "study.positions": ("the farthest of study.positions", "drop far study.positions"),
}


# --- run settings (the configuration reaching a study's prepare was validated once already) --------


def solver_options(cfg: Mapping[str, Any]) -> dict[str, str]:
    """The ``solver.*`` options: name, far_field, symmetry (defaults filled in; an unknown value names its key)."""
    node = cfg.get("solver") or {}
    return {
        "name": p.choice({"name": "auto", **node}, "name", SOLVER_NAMES, "solver"),
        "far_field": p.choice({"far_field": "periodic", **node}, "far_field", FAR_FIELDS, "solver"),
        "symmetry": p.choice({"symmetry": "auto", **node}, "symmetry", ("auto", "off"), "solver"),
    }


def n_jobs(cfg: Mapping[str, Any]) -> int:
    """``n_jobs`` (default 1; -1: all cores), as checked by :func:`railfw.config.validation.validate`."""
    value = cfg.get("n_jobs")
    return 1 if value is None else int(value)


def seed(cfg: Mapping[str, Any]) -> int:
    """``seed`` (default 0) of every random draw, as checked by :func:`railfw.config.validation.validate`."""
    value = cfg.get("seed")
    return 0 if value is None else int(value)


def requested_positions(study: Mapping[str, Any]) -> NDArray[np.float64]:
    """``study.positions``: response positions in m from the excitation (an empty list: none)."""
    raw = study.get("positions") or []
    if isinstance(raw, str | bytes) or not isinstance(raw, list | tuple):
        raise ConfigError("study.positions", raw, "must be a list of positions in m, e.g. [0.9, 1.8]")
    if any(isinstance(v, bool) or not isinstance(v, int | float) for v in raw):
        raise ConfigError("study.positions", list(raw), "must be a flat list of numbers (positions in m)")
    values = np.asarray(raw, dtype=float)
    if not np.all(np.isfinite(values)) or np.any(np.abs(values) > 1000):
        raise ConfigError("study.positions", list(raw), "positions must be finite, in m, within 1000 m")
    return values


# --- the track -------------------------------------------------------------------------------------


def nearest_support(problem: TrackProblem) -> int:
    """Index of the support nearest the excitation (0 for a continuous foundation)."""
    return int(np.argmin(np.abs(problem.positions))) if problem.support == "discrete" else 0


def check_coverage(problem: TrackProblem, reaches: Mapping[str, NDArray]) -> None:
    """Refuse too few supports for the farthest response position, naming the key that asks for it.

    ``reaches``: config key (one of :data:`COVERAGE_CAUSES`) -> the response positions (m) it asks
    for. A finite layout (``solver.far_field=free``) needs :data:`COVERAGE_MARGIN_SPANS` spans of
    supports beyond them; a continuous foundation needs none.
    """
    if problem.support != "discrete":
        return
    farthest = {key: float(np.max(np.abs(x))) for key, x in reaches.items() if np.size(x)}
    if not farthest:
        return
    cause = max(farthest, key=farthest.__getitem__)
    distance = farthest[cause]
    needed = distance + COVERAGE_MARGIN_SPANS * problem.spacing
    if np.max(np.abs(problem.positions)) < needed:
        minimum = int(np.ceil(2 * needed / problem.spacing)) + 1
        why, remedy = COVERAGE_CAUSES[cause]
        raise ConfigError(
            "track.num_supports",
            int(problem.positions.size),
            f"too few supports: {why} at {distance:.1f} m needs at least {minimum} "
            f"(supports {COVERAGE_MARGIN_SPANS} spans beyond); raise it, {remedy} or set "
            "solver.far_field=periodic",
        )


# --- solving over frequency ---------------------------------------------------------------------------


def solve_track(
    problem: TrackProblem,
    frequency: NDArray,
    positions: NDArray,
    n_jobs: int = 1,
    solver: TrackSolver | None = None,
    progress: bool = False,
    supports: NDArray | None = None,
) -> TrackResponse:
    """Responses of ``problem`` at ``frequency`` (Hz) and ``positions`` (m), chunked over ``n_jobs`` processes.

    ``solver``: default :func:`railfw.solvers.solver_for` of the problem. ``supports``: indices of
    the supports whose port displacements are returned (default: all), so that
    ``port_displacement`` is (F, len(supports), p). Chunks and processes: :func:`solve_tracks`.
    """
    [response] = solve_tracks([(problem, positions, solver, supports)], frequency, n_jobs, progress)
    return response


def solve_tracks(
    cases: Sequence[tuple[TrackProblem, NDArray, TrackSolver | None, NDArray | None]],
    frequency: NDArray,
    n_jobs: int = 1,
    progress: bool = False,
) -> list[TrackResponse]:
    """:func:`solve_track` for several (problem, positions, solver, supports) cases in one frequency map.

    Each chunk solves every case, so tracks of one rail share its free waves in every process.
    Processes and chunks follow :func:`railfw.parallel.policy.plan_map` from the solvers' cost and
    memory estimates.
    """
    # with attachments a chunk returns the whole response (the attachment displacements too); the
    # requested supports are picked out at the end
    picks = [supports if problem.attachments is not None and problem.support == "discrete" else None
             for problem, _, _, supports in cases]
    resolved = tuple((solver or solver_for(problem), problem, positions, None if problem.attachments else supports)
                     for problem, positions, solver, supports in cases)

    def seconds(chunks: list[slice]) -> float:
        return sum(sum(solver.estimated_seconds(problem, positions, c.stop - c.start) for c in chunks)
                   for solver, problem, positions, _ in resolved)

    per_frequency = sum(solver.bytes_per_frequency(problem, positions.size, positions)
                        for solver, problem, positions, _ in resolved)
    problem = resolved[0][1]
    count = problem.positions.size if problem.support == "discrete" else "continuous"
    label = f"{problem.rail.name} on {count} supports" + (f" ({len(resolved)} tracks)" if len(resolved) > 1 else "")
    parts = policy.map_planned(functools.partial(solve_chunk_many, resolved), frequency, seconds, per_frequency,
                               n_jobs, progress, description=label)
    joined = [join_chunks([part[k] for part in parts]) for k in range(len(resolved))]
    return [response if pick is None else
            dataclasses.replace(response, port_displacement=response.port_displacement[:, pick])
            for response, pick in zip(joined, picks, strict=True)]


def solve_in_process(solver: TrackSolver, problem: TrackProblem, frequency: NDArray,
                     positions: NDArray) -> TrackResponse:
    """``solver``'s responses at ``frequency`` (Hz) in this process, in chunks within the memory budget."""
    chunks = policy.frequency_chunks(frequency.size, solver.bytes_per_frequency(problem, positions.size, positions))
    return join_chunks([solve_chunk(solver, problem, positions, None, frequency[c]) for c in chunks])


def join_chunks(parts: Sequence[T]) -> T:
    """One result from the results (dataclasses) of consecutive frequency chunks.

    Every array field is concatenated along its first (frequency) axis; a field that is None in
    the first part stays None. One part is returned as it is.
    """
    first = parts[0]
    if len(parts) == 1:
        return first
    joined = {field.name: None if getattr(first, field.name) is None
              else np.concatenate([getattr(part, field.name) for part in parts])
              for field in dataclasses.fields(first)}
    return type(first)(**joined)


# --- the sleepers -----------------------------------------------------------------------------------


def _sleeper_values(problem: TrackProblem, supports: NDArray) -> SupportValues:
    """Support values of the supports ``supports`` (indices); the uniform foundation's mean values if continuous."""
    if problem.support != "discrete":
        return problem.values.mean()
    return problem.values.broadcast(np.size(problem.positions)).take(supports)


def sleeper_displacement(problem: TrackProblem, omega: NDArray, supports: NDArray, ports: NDArray) -> NDArray:
    """Sleeper displacement (F, S) from the rail's displacement ``ports`` (F, S, p) at the ports of ``supports``
    (indices; for a continuous foundation S points of it), at ``omega`` (rad/s) (eq. 2.18b, 2.19).

    Zero for a support law without sleepers.
    """
    values = _sleeper_values(problem, supports)
    ratio = problem.support_law.sleeper_transfer(omega, values, problem.rail.support_ports())  # (F, S or 1, p)
    return np.einsum("fsp,fsp->fs", np.broadcast_to(ratio, ports.shape), ports)


def sleeper_receptance(problem: TrackProblem, frequency: NDArray, response: TrackResponse) -> NDArray | None:
    """Sleeper displacement per unit force (F,) m/N at the support nearest the excitation (eq. 2.18b);
    None where the sleepers do not move (a support law without sleepers).

    ``response`` holds the port displacements of that support only (``supports=[nearest_support]``).
    """
    nearest = np.array([nearest_support(problem)])
    sleeper = sleeper_displacement(problem, 2 * np.pi * frequency, nearest, response.port_displacement[:, :1])[:, 0]
    return sleeper if np.any(sleeper) else None
