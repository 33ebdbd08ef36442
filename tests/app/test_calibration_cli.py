"""The calibration study on the command line: fitted values printed as overrides, fitted.yaml in the run
folder, MLflow params / metrics / artifacts, and fitted=<file> running the next study on the fitted track."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "docs" / "examples" / "calibration"


def _railfw(args, runs: Path, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "MLFLOW_TRACKING_URI"}
    env["RAILFW_RUNS_DIR"] = str(runs)
    proc = subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc


def test_a_tracked_calibration_run_and_the_next_study_on_its_fitted_track(tmp_path):
    runs = tmp_path / "runs"
    proc = _railfw(["study=calibration", f"calibration.measurement={DATA / 'midspan.csv'}",
                    "calibration.parameters={track.pad.stiffness: [20e6, 2e9], track.pad.loss_factor: [0.05, 0.5]}",
                    "calibration.starts=2", "n_jobs=1"], runs, tmp_path)
    log = proc.stdout + proc.stderr
    assert "fitted (Hydra overrides): track.pad.stiffness=" in log and "track.pad.loss_factor=" in log
    (fitted,) = runs.glob("*/*/fitted.yaml")
    text = fitted.read_text()
    assert text.startswith("# railfw calibration") and "track.pad.stiffness:" in text
    import mlflow

    mlflow.set_tracking_uri(f"sqlite:///{runs / 'mlflow.db'}")
    (run,) = mlflow.search_runs(experiment_names=["calibration"], output_format="list")  # the study's experiment
    assert run.info.status == "FINISHED"
    stiffness = float(run.data.params["fitted.track.pad.stiffness"])
    assert stiffness == pytest.approx(2.0e8, rel=0.03)  # the example's true value
    assert run.data.metrics["fitted.track.pad.stiffness"] == pytest.approx(stiffness, rel=1e-5)
    assert {"cost", "rms_error_db", "standard_error.track.pad.loss_factor"} <= set(run.data.metrics)
    artifacts = {a.path for a in mlflow.MlflowClient().list_artifacts(run.info.run_id)}
    assert {"fitted.yaml", "result.png", "result.nc"} <= artifacts
    # the next study on the calibrated track
    _railfw([f"fitted={fitted}", "frequency.num=10", "study.tdr=false", "tracking.enabled=false", "n_jobs=1"], runs,
            tmp_path)
    import xarray as xr

    newest = max(runs.glob("*/*/result.nc"), key=lambda p: p.stat().st_mtime)
    with xr.open_dataset(newest) as ds:
        config = json.loads(ds.attrs["config"])
    assert config["fitted"] == str(fitted)
    assert config["track"]["pad"]["stiffness"] == pytest.approx(stiffness, rel=1e-5)
    import yaml  # the run folder's recorded configuration holds the fitted values too (it reproduces the run)

    recorded = yaml.safe_load((newest.parent / ".hydra" / "config.yaml").read_text())
    assert recorded["track"]["pad"]["stiffness"] == pytest.approx(stiffness, rel=1e-5)
