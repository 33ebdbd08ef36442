"""Shared fixtures: thesis track parameter sets and small helpers."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from railfw.assembly.track import support_positions
from railfw.interfaces import SupportValues
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers import TrackProblem

# the session-wide MLflow store of the tests of railfw.app (a 2 x 2 sweep and a plain run, made once per
# session): a fixture of this root conftest, since a second conftest.py would shadow this one's helpers
# (``from conftest import ...``) under pytest's default import mode
sys.path.insert(0, str(Path(__file__).resolve().parent / "app"))
from sweep_store import sweep_store  # noqa: E402, F401

CH5_RAIL = dict(E=2.1e11, G=0.77e11, density=8000.0, area=7.69e-3, second_moment=30.55e-6,
                shear_coefficient=0.4, loss_factor=0.01)
CH6_RAIL = dict(CH5_RAIL, density=7850.0)
CH5_SUPPORT = dict(pad=68.8e6, pad_loss=0.25, sleeper=150.0, ballast=151e6, ballast_loss=0.6)
CH6_SUPPORT = dict(pad=350e6, pad_loss=0.25, sleeper=162.0, ballast=50e6, ballast_loss=1.0)


def uniform_values(count: int, pad, pad_loss, sleeper, ballast, ballast_loss, rotational=0.0) -> SupportValues:
    ones = np.ones(count)
    return SupportValues(pad * ones, pad_loss * ones, sleeper * ones, ballast * ones, ballast_loss * ones,
                         rotational * ones)


def make_problem(rail_params=CH5_RAIL, support=CH5_SUPPORT, count=80, excitation="midspan", kind="discrete",
                 spacing=0.6, positions=None) -> TrackProblem:
    z = support_positions(count, spacing, excitation) if positions is None else np.asarray(positions)
    return TrackProblem(TimoshenkoRail(rail_params), PadSleeperBallast(), uniform_values(z.size, **support), z,
                        kind, spacing)


@pytest.fixture(autouse=True)
def _single_blas_thread():
    """Stacked small solves run fastest, and reproducibly, on one BLAS thread."""
    with threadpool_limits(limits=1):
        yield


@pytest.fixture
def runs_dir(tmp_path, monkeypatch):
    """A fresh runs/ directory for CLI and tracking tests."""
    path = tmp_path / "runs"
    monkeypatch.setenv("RAILFW_RUNS_DIR", str(path))
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    return path
