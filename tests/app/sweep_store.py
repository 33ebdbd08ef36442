"""A store shared by the naming and comparison tests: a 2 x 2 sweep of the thesis's chapter 5 preset
and one plain run of the default study, each through the command line (about 15 s in all)."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

PADS = ("1e8", "3e8")
BALLASTS = ("1e8", "2e8")
#: a tiny grid: 30 frequencies, 50 Hz apart (steps of the curve histories: 50, 100, ..., 1500)
GRID = ["frequency.num=30", "solver.far_field=periodic"]


@dataclass(frozen=True)
class Store:
    runs_dir: Path
    uri: str
    sweep_log: str
    single_log: str


def _railfw(args: list[str], runs_dir: Path, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir)}
    env.pop("MLFLOW_TRACKING_URI", None)
    proc = subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300, check=False)
    assert proc.returncode == 0, f"railfw {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    return proc


@pytest.fixture(scope="session")
def sweep_store(tmp_path_factory) -> Store:
    """The store after ``railfw -m +experiment=thesis/ch5_uniform track.pad.stiffness=1e8,3e8
    track.ballast.stiffness=1e8,2e8`` (tiny grid) and ``railfw track.pad.stiffness=344e6`` (tiny grid)."""
    root = tmp_path_factory.mktemp("naming")
    runs_dir = root / "runs"
    sweep = _railfw(["-m", "+experiment=thesis/ch5_uniform", f"track.pad.stiffness={','.join(PADS)}",
                     f"track.ballast.stiffness={','.join(BALLASTS)}", *GRID], runs_dir, root)
    single = _railfw(["track.pad.stiffness=344e6", *GRID], runs_dir, root)
    return Store(runs_dir, f"sqlite:///{runs_dir / 'mlflow.db'}", sweep.stdout + sweep.stderr,
                 single.stdout + single.stderr)
