"""The forked tracking worker of the command line: the same MLflow run as in-process tracking, never
FINISHED without its results, FAILED/KILLED as the study ended, store damage reported, orphan-safe."""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from railfw.app import tracking
from railfw.app.startup import sqlite_likely, tracking_off
from railfw.app.tracking_worker import TrackingError, TrackingWorker

CONFIG = {"study": {"name": "receptance", "tdr": False}, "rail": {"E": 2.1e11, "loss_factor": 0.01},
          "frequency": {"num": 10}, "tracking": {"enabled": True, "uri": None, "experiment": "railfw"},
          "paths": {"runs_dir": "ignored"}}
METRICS = {"max_receptance_db": -160.6, "mean_decay_rate": 2.2}


@pytest.fixture(scope="module")
def migrated_db(tmp_path_factory):
    runs_dir = tmp_path_factory.mktemp("template") / "runs"
    tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)
    return runs_dir / "mlflow.db"


@pytest.fixture
def runs_dir(tmp_path, migrated_db):
    path = tmp_path / "runs"
    path.mkdir()
    shutil.copy(migrated_db, path / "mlflow.db")
    return path


@pytest.fixture
def artifacts(tmp_path):
    files = [tmp_path / "result.nc", tmp_path / "result.png"]
    for i, path in enumerate(files):
        path.write_bytes(bytes(range(256)) * (i + 1))
    return files


def _client(runs_dir):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=tracking.resolve_uri({}, runs_dir))


def _runs(runs_dir):
    client = _client(runs_dir)
    return {r.info.run_name: r for r in client.search_runs([client.get_experiment_by_name("railfw").experiment_id])}


def _tags(name):
    return {**tracking.process_tags(), "railfw.output_dir": f"/x/{name}", "railfw.config.overrides": name}


def _by_worker(runs_dir, name, exc=None, metrics=None, files=None):
    worker = TrackingWorker.start()
    worker.open(CONFIG, name, runs_dir, _tags(name))
    worker.end(exc, metrics, files)
    assert worker.pid == 0  # reaped


def test_the_worker_logs_the_same_run_as_in_process_tracking(runs_dir, artifacts):
    _by_worker(runs_dir, "worker", metrics=METRICS, files=artifacts)
    with tracking.tracked_run(CONFIG, "in_process", runs_dir, tags=_tags("in_process")) as recorder:
        recorder.log(METRICS, artifacts)
    runs = _runs(runs_dir)
    a, b = runs["worker"], runs["in_process"]
    assert a.info.status == b.info.status == "FINISHED"
    assert a.data.params == b.data.params and a.data.params["rail.E"] == "210000000000.0"
    assert "paths.runs_dir" not in a.data.params
    assert a.data.metrics == b.data.metrics == METRICS
    differ = {k for k in a.data.tags if a.data.tags[k] != b.data.tags.get(k)}
    assert set(a.data.tags) == set(b.data.tags)
    assert differ == {"mlflow.runName", "railfw.output_dir", "railfw.config.overrides"}
    assert a.data.tags["railfw.pid"] == str(os.getpid())  # this process's, not the worker's: stale checks see it
    client = _client(runs_dir)
    sizes = {x.path: x.file_size for x in client.list_artifacts(a.info.run_id)}
    assert sizes == {x.path: x.file_size for x in client.list_artifacts(b.info.run_id)} == {
        "result.nc": 256, "result.png": 512}


def test_a_failed_study_ends_failed_with_its_error_and_no_results(runs_dir, artifacts):
    _by_worker(runs_dir, "job", exc=ValueError("boom"), metrics=METRICS, files=artifacts)
    run = _runs(runs_dir)["job"]
    assert run.info.status == "FAILED" and run.data.tags["railfw.error"] == "ValueError: boom"
    assert run.data.metrics == {} and not _client(runs_dir).list_artifacts(run.info.run_id)


def test_an_interrupted_study_ends_killed(runs_dir):
    _by_worker(runs_dir, "job", exc=KeyboardInterrupt())
    run = _runs(runs_dir)["job"]
    assert run.info.status == "KILLED" and run.data.tags["railfw.error"] == "interrupted"


def test_a_run_whose_results_cannot_be_logged_is_failed_not_finished(runs_dir, tmp_path):
    with pytest.raises(TrackingError, match="missing.nc"):
        _by_worker(runs_dir, "job", metrics=METRICS, files=[tmp_path / "missing.nc"])
    run = _runs(runs_dir)["job"]
    assert run.info.status == "FAILED" and "missing.nc" in run.data.tags["railfw.error"]


def test_a_half_migrated_store_is_reported_early_unless_another_process_migrates(runs_dir):
    with sqlite3.connect(runs_dir / "mlflow.db") as con:
        con.execute("CREATE TABLE _alembic_tmp_experiments (x INTEGER)")
    uri = tracking.resolve_uri({}, runs_dir)
    with pytest.raises(tracking.StoreError, match=r"_alembic_tmp_experiments.*move it aside"):
        tracking.check_store(uri, runs_dir)
    from railfw.app.locking import file_lock

    with file_lock(runs_dir / tracking.LOCK_FILE):  # a migration in progress elsewhere: not damage
        tracking.check_store(uri, runs_dir)
    worker = TrackingWorker.start()  # the worker checks under the lock and reports it as well
    worker.open(CONFIG, "job", runs_dir, _tags("job"))
    with pytest.raises(tracking.StoreError, match="_alembic_tmp_experiments"):
        worker.end(None, METRICS, [])


def test_an_unused_worker_ends_at_once():
    worker = TrackingWorker.start()
    start = time.perf_counter()
    worker.close()
    assert time.perf_counter() - start < 0.5 and worker.pid == 0


def test_a_run_left_by_a_killed_process_stays_running_until_the_next_start(runs_dir):
    """kill -9 of the process that asked for the run: the worker exits, the run is marked stale later."""
    script = ("import sys, time\nfrom railfw.app.tracking_worker import TrackingWorker\nfrom railfw.app import tracking\n"
              "w = TrackingWorker.start()\nprint(w.pid, flush=True)\n"
              f"w.open({CONFIG!r}, 'orphan', {str(runs_dir)!r}, tracking.process_tags())\ntime.sleep(120)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    worker_pid = int(proc.stdout.readline())
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and "orphan" not in _runs(runs_dir):
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and _alive(worker_pid):
        time.sleep(0.1)
    assert not _alive(worker_pid)
    assert _runs(runs_dir)["orphan"].info.status == "RUNNING"
    tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)
    run = _runs(runs_dir)["orphan"]
    assert run.info.status == "KILLED" and f"process {proc.pid} on" in run.data.tags["railfw.stale"]


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.parametrize(("argv", "off"), [
    (["frequency.num=10"], False), (["tracking.enabled=false"], True), (["++tracking.enabled='False'"], True),
    (["tracking.enabled=false", "tracking.enabled=true"], False), (["tracking.enabled=${oc.env:X}"], False),
])
def test_the_command_line_starts_no_worker_when_it_turns_tracking_off(argv, off):
    assert tracking_off(argv) is off


def test_the_sqlite_hint(monkeypatch):
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    assert sqlite_likely([]) and sqlite_likely(["tracking.uri=null"])
    assert not sqlite_likely(["tracking.uri=http://127.0.0.1:5000"])
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "http://127.0.0.1:5000")
    assert not sqlite_likely([]) and sqlite_likely(["tracking.uri=sqlite:///x.db"])
