"""Credentials and environment values stay out of what railfw records (issue 20, item 3).

A tracking URI's user-info (``user:password@``) is stripped wherever it is logged; a value that came
from the environment (``${oc.env:X}``) is recorded as ``<env:X>`` in the MLflow params and in the
``config`` attribute of ``result.nc``, while the computation uses the resolved value.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from mlflow_server import mlflow_server

import railfw
from railfw.config.resolve import resolved_config, strip_userinfo

SECRET = "hunter2-s3cret"
FAST = ["frequency.num=10", "track.num_supports=160", "study.tdr=false", "n_jobs=1"]


def _railfw(args, runs_dir: Path, cwd: Path, env_extra=None):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), **(env_extra or {})}
    if "MLFLOW_TRACKING_URI" not in (env_extra or {}):
        env.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300, check=False)


def _client(uri: str):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _only_run(uri: str, experiment: str = "railfw"):
    client = _client(uri)
    found = client.get_experiment_by_name(experiment)
    assert found is not None, f"no experiment {experiment!r}"
    [run] = client.search_runs([found.experiment_id])
    return client, run


@pytest.mark.parametrize("text, clean", [
    ("http://alice:pw@host:5000/x", "http://host:5000/x"),
    ("https://token@mlflow.example.org", "https://mlflow.example.org"),
    ("http://a:p@ss@host/", "http://host/"),
    ("postgresql+psycopg2://u:p@db/mlflow", "postgresql+psycopg2://db/mlflow"),
    ("sqlite:////tmp/runs/mlflow.db", "sqlite:////tmp/runs/mlflow.db"),
    ("see http://u:p@h and https://v@k", "see http://h and https://k"),
    ("user@example.org", "user@example.org"),
])
def test_userinfo_is_stripped_from_uris(text, clean):
    assert strip_userinfo(text) == clean


def test_environment_values_are_recorded_unresolved_and_computed_resolved(monkeypatch):
    monkeypatch.setenv("RAILFW_TEST_PAD", "3.3e8")
    monkeypatch.setenv("MLFLOW_TRACKING_URI", f"http://railfw:{SECRET}@127.0.0.1:9")
    cfg = railfw.compose(["track.pad.stiffness='${oc.decode:${oc.env:RAILFW_TEST_PAD}}'", "n_jobs=1",
                          "frequency.num=5", "study.tdr=false"])
    plain = resolved_config(cfg)
    assert plain["track"]["pad"]["stiffness"] == 3.3e8  # the computation's value
    assert plain["tracking"]["uri"].endswith("@127.0.0.1:9")
    recorded = plain.recorded()
    assert recorded["track"]["pad"]["stiffness"] == "<env:RAILFW_TEST_PAD>"
    assert recorded["tracking"]["uri"] == "<env:MLFLOW_TRACKING_URI>"
    ds = railfw.run_study(plain)
    assert SECRET not in ds.attrs["config"] and "3.3e8" not in ds.attrs["config"]
    assert json.loads(ds.attrs["config"])["track"]["pad"]["stiffness"] == "<env:RAILFW_TEST_PAD>"
    default_pad = railfw.run_study(railfw.compose(["n_jobs=1", "frequency.num=5", "study.tdr=false"]))
    assert ds.attrs["config_hash"] != default_pad.attrs["config_hash"]  # hashed as computed
    assert abs(ds["receptance"].values - default_pad["receptance"].values).max() > 0


def test_a_value_changed_after_resolving_is_recorded_as_changed(monkeypatch):
    """The record follows the configuration it is given: an edited value is recorded as edited."""
    monkeypatch.setenv("RAILFW_TEST_PAD", "3.3e8")
    plain = resolved_config(railfw.compose(["track.pad.stiffness='${oc.decode:${oc.env:RAILFW_TEST_PAD}}'"]))
    plain["track"]["pad"]["stiffness"] = 2e8
    again = resolved_config(plain)  # what railfw.prepare does with a mapping
    assert again.recorded()["track"]["pad"]["stiffness"] == 2e8
    plain["track"]["pad"]["stiffness"] = 3.3e8
    assert resolved_config(plain).recorded()["track"]["pad"]["stiffness"] == "<env:RAILFW_TEST_PAD>"


def test_a_uri_given_directly_is_recorded_without_its_credentials():
    plain = resolved_config(railfw.compose([f"tracking.uri=http://railfw:{SECRET}@127.0.0.1:9"]))
    assert plain["tracking"]["uri"] == f"http://railfw:{SECRET}@127.0.0.1:9"  # MLflow still gets them
    assert plain.recorded()["tracking"]["uri"] == "http://127.0.0.1:9"
    from railfw.app import tracking

    params = tracking.run_params(plain)
    assert params["tracking.uri"] == "http://127.0.0.1:9"
    assert SECRET not in json.dumps(params)


@pytest.mark.slow
def test_a_tracked_run_records_environment_values_unresolved(tmp_path):
    """End to end: the store named by MLFLOW_TRACKING_URI, the experiment by another variable."""
    runs = tmp_path / "runs"
    store = tmp_path / "store"
    store.mkdir()
    uri = f"sqlite:///{store / 'mlflow.db'}"
    proc = _railfw([*FAST, "tracking.experiment=${oc.env:RAILFW_TEST_EXPERIMENT}"], runs, tmp_path,
                   {"MLFLOW_TRACKING_URI": uri, "RAILFW_TEST_EXPERIMENT": "secret-project"})
    assert proc.returncode == 0, proc.stderr[-3000:]
    client, run = _only_run(uri, "secret-project")  # the run went where the environment said
    assert run.data.params["tracking.uri"] == "<env:MLFLOW_TRACKING_URI>"
    assert run.data.params["tracking.experiment"] == "<env:RAILFW_TEST_EXPERIMENT>"
    assert str(store) not in json.dumps(run.data.params)
    [result] = runs.glob("*/*/result.nc")
    from railfw.results.netcdf import open_result

    config = json.loads(open_result(result).attrs["config"])
    assert config["tracking"]["uri"] == "<env:MLFLOW_TRACKING_URI>"
    assert config["paths"]["runs_dir"] == "<env:RAILFW_RUNS_DIR>"
    assert str(store) not in open_result(result).attrs["config"]


@pytest.mark.slow
def test_credentials_in_the_tracking_uri_never_reach_the_server_or_the_result(tmp_path):
    """A server URI with user-info, from the environment and from the command line: MLflow uses it,
    nothing railfw records (params, tags, run name, artifacts, result.nc, cli.log) holds the password."""
    with mlflow_server(tmp_path / "server") as port:
        runs = tmp_path / "runs"
        secret_uri = f"http://railfw:{SECRET}@127.0.0.1:{port}"
        first = _railfw(FAST, runs, tmp_path, {"MLFLOW_TRACKING_URI": secret_uri})
        assert first.returncode == 0, first.stderr[-3000:]
        second = _railfw([*FAST, f"tracking.uri={secret_uri}"], runs, tmp_path)
        assert second.returncode == 0, second.stderr[-3000:]
        client = _client(f"http://127.0.0.1:{port}")
        experiment = client.get_experiment_by_name("receptance")  # tracking.experiment: auto, the study
        found = client.search_runs([experiment.experiment_id])
        assert len(found) == 2 and all(r.info.status == "FINISHED" for r in found)
        params = {r.info.run_id: r.data.params for r in found}  # both runs share a name (tracking.* is not shown)
        assert {p["tracking.uri"] for p in params.values()} == {"<env:MLFLOW_TRACKING_URI>",
                                                                 f"http://127.0.0.1:{port}"}
        for run in found:
            recorded = json.dumps([run.info.run_name, run.data.params, run.data.tags])
            assert SECRET not in recorded
            for artifact in client.list_artifacts(run.info.run_id):
                local = client.download_artifacts(run.info.run_id, artifact.path, str(tmp_path / run.info.run_id))
                assert SECRET.encode() not in Path(local).read_bytes(), artifact.path
        for path in runs.rglob("*"):
            if path.is_file():
                assert SECRET.encode() not in path.read_bytes(), path
        assert SECRET not in first.stderr + second.stderr
