"""End to end through the command line: runs/, NetCDF, PNG, MLflow (sqlite and server), sweeps."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

FAST = ["frequency.num=60", "track.num_supports=160"]


def _railfw(args, runs_dir: Path, cwd: Path, env_extra=None, check=True):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), **(env_extra or {})}
    env.pop("MLFLOW_TRACKING_URI", None) if "MLFLOW_TRACKING_URI" not in (env_extra or {}) else None
    proc = subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, check=False,
                          text=True, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"railfw {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    return proc


def _runs(uri: str):
    import mlflow

    mlflow.set_tracking_uri(uri)
    return mlflow.search_runs(experiment_names=["railfw"], output_format="list")


def _sqlite(runs_dir: Path) -> str:
    return f"sqlite:///{runs_dir / 'mlflow.db'}"


@pytest.mark.slow
def test_default_run_writes_result_plot_and_mlflow_run(tmp_path, runs_dir):
    _railfw(FAST, runs_dir, tmp_path)
    results = list(runs_dir.glob("*/*/result.nc"))
    assert len(results) == 1 and (results[0].parent / "result.png").stat().st_size > 10_000
    [run] = _runs(_sqlite(runs_dir))
    assert run.info.status == "FINISHED"
    assert run.data.params["track.pad.stiffness"] == "68800000.0"
    assert 120 < run.data.metrics["first_peak_frequency"] < 140
    from mlflow.tracking import MlflowClient

    names = {a.path for a in MlflowClient(_sqlite(runs_dir)).list_artifacts(run.info.run_id)}
    assert {"result.nc", "result.png", "config.yaml"} <= names


@pytest.mark.slow
def test_joblib_sweep_on_fresh_and_existing_store(tmp_path, runs_dir):
    sweep = ["-m", "track.pad.stiffness=68.8e6,344e6", "study.excitation=midspan,sleeper",
             "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", *FAST]
    for round_ in (1, 2):
        _railfw(sweep, runs_dir, tmp_path)
        runs = _runs(_sqlite(runs_dir))
        parents = [r for r in runs if r.info.run_name == "sweep"]
        children = [r for r in runs if "mlflow.parentRunId" in r.data.tags]
        assert len(parents) == round_ and len(children) == 4 * round_
        assert all(r.info.status == "FINISHED" for r in runs)
        newest = max(parents, key=lambda r: r.info.start_time)
        mine = [c for c in children if c.data.tags["mlflow.parentRunId"] == newest.info.run_id]
        assert sorted(c.data.params["study.excitation"] for c in mine) == ["midspan", "midspan", "sleeper", "sleeper"]
    assert len(list(runs_dir.glob("multirun/*/*/*/result.nc"))) == 8


@pytest.mark.slow
def test_bad_input_fails_cleanly_and_keeps_earlier_results(tmp_path, runs_dir):
    _railfw(FAST, runs_dir, tmp_path)
    proc = _railfw([*FAST, "track.spacing=600"], runs_dir, tmp_path, check=False)
    assert proc.returncode == 2
    assert "track.spacing=600" in proc.stderr and "plausible range" in proc.stderr
    runs = sorted(_runs(_sqlite(runs_dir)), key=lambda r: r.info.start_time)
    assert [r.info.status for r in runs] == ["FINISHED", "FAILED"]
    assert "track.spacing" in runs[1].data.tags["railfw.error"]
    assert len(list(runs_dir.glob("*/*/result.nc"))) == 1


@pytest.mark.slow
def test_sweep_with_a_failing_job_marks_it_and_exits_non_zero(tmp_path, runs_dir):
    proc = _railfw(["-m", "track.spacing=0.6,600", *FAST], runs_dir, tmp_path, check=False)
    assert proc.returncode != 0
    runs = _runs(_sqlite(runs_dir))
    [parent] = [r for r in runs if r.info.run_name == "sweep"]
    assert parent.info.status == "FAILED"
    status = {r.data.params["track.spacing"]: r.info.status for r in runs if r is not parent}
    assert status == {"0.6": "FINISHED", "600": "FAILED"}
    assert "1 sweep job(s) failed" in proc.stderr


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_tracking_server_by_configuration(tmp_path, runs_dir):
    port = _free_port()
    store = tmp_path / "server"
    store.mkdir()
    env = {**os.environ, "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false"}
    server = subprocess.Popen(
        [sys.executable, "-m", "mlflow", "server", "--backend-store-uri", f"sqlite:///{store / 'db.sqlite'}",
         "--default-artifact-root", (store / "artifacts").as_uri(), "--host", "127.0.0.1", "--port", str(port),
         "--workers", "1"], cwd=store, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True)
    try:
        uri = f"http://127.0.0.1:{port}"
        deadline = time.time() + 120
        while time.time() < deadline:
            try:
                with socket.create_connection(("127.0.0.1", port), timeout=1):
                    break
            except OSError:
                time.sleep(0.5)
        time.sleep(2)
        _railfw([*FAST, f"tracking.uri={uri}"], runs_dir, tmp_path)
        _railfw([*FAST, "study.excitation=sleeper"], runs_dir, tmp_path, env_extra={"MLFLOW_TRACKING_URI": uri})
        runs = _runs(uri)
        assert len(runs) == 2 and all(r.info.status == "FINISHED" for r in runs)
        assert not (runs_dir / "mlflow.db").exists()  # nothing went to the embedded store
    finally:
        os.killpg(server.pid, 15)
        server.wait(timeout=30)


def test_plugin_listing_shows_every_group():
    out = subprocess.run([sys.executable, "-c", "from railfw.cli import list_plugins_main; list_plugins_main()"],
                         capture_output=True, text=True, check=True).stdout
    for group in ("railfw.rails", "railfw.supports", "railfw.wheels", "railfw.radiation", "railfw.roughness",
                  "railfw.studies"):
        assert group in out
    assert "timoshenko" in out and "receptance" in out
