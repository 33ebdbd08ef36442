"""The solver interface: a track problem in, responses to a unit force out (pure numerics)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from railfw.interfaces import RailModel, SupportLaw, SupportValues

__all__ = ["TrackProblem", "TrackResponse", "TrackSolver"]


@dataclass(frozen=True)
class TrackProblem:
    """An infinite rail on supports, excited by a unit force at z = 0.

    ``positions`` (N,) are the support positions in m relative to the excitation point; every
    support has its own values in ``values`` (per support, SI). For ``support == "continuous"``
    the foundation is uniform with per-length values = mean per-support values / ``spacing``.
    """

    rail: RailModel
    support_law: SupportLaw
    values: SupportValues
    positions: NDArray
    support: Literal["discrete", "continuous"]
    spacing: float

    def port_matrix(self) -> NDArray:
        """Columns: the rail's support-port vectors, shape (n, p)."""
        return np.stack([port.vector for port in self.rail.support_ports()], axis=1).astype(float)

    def output_matrix(self) -> NDArray:
        """Columns: the rail's output observables, shape (n, n_out); column 0 is the receptance."""
        return np.stack([out.vector for out in self.rail.outputs()], axis=1).astype(float)


@dataclass(frozen=True)
class TrackResponse:
    """Responses to a unit excitation at z = 0 for F frequencies.

    point : (F, n_out) every output observable at the excitation point, m/N.
    transfer : (F, P) the primary observable at the requested positions, m/N.
    port_displacement : (F, N, p) rail displacement at each support's ports; for a continuous
        foundation (F, 1, p), the rail at its ports at the excitation point.
    """

    point: NDArray
    transfer: NDArray
    port_displacement: NDArray


class TrackSolver(ABC):
    """Computes :class:`TrackResponse` for a chunk of angular frequencies.

    Implementations may exploit structure (symmetry, periodicity) but must return the response of
    the same physical model; models and studies never depend on which solver ran.
    """

    @abstractmethod
    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        """Responses at angular frequencies ``omega`` (F,) rad/s and response ``positions`` (P,) m."""
