"""The MLflow store under concurrency, damage, interrupts and dead processes (in-process, fast)."""

from __future__ import annotations

import fcntl
import os
import shutil
import socket
import sqlite3
import subprocess
import sys
import time

import pytest

from railfw.app import tracking
from railfw.app.locking import file_lock


@pytest.fixture(scope="module")
def migrated_db(tmp_path_factory):
    """One freshly created and migrated store, copied by each test (migrating takes seconds)."""
    runs_dir = tmp_path_factory.mktemp("template") / "runs"
    tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)
    return runs_dir / "mlflow.db"


@pytest.fixture
def runs_dir(tmp_path, migrated_db):
    path = tmp_path / "runs"
    path.mkdir()
    shutil.copy(migrated_db, path / "mlflow.db")
    return path


def _store(runs_dir):
    uri = tracking.resolve_uri({}, runs_dir)
    return uri, tracking.prepare_store(uri, "railfw", runs_dir)


def _client(uri):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def test_file_lock_excludes_other_processes(tmp_path):
    lock = tmp_path / "runs" / ".mlflow.lock"
    holder = [sys.executable, "-c", "import sys, time; from railfw.app.locking import file_lock\n"
              f"with file_lock({str(lock)!r}):\n    print('held', flush=True); time.sleep(30)"]
    proc = subprocess.Popen(holder, stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        fd = os.open(lock, os.O_RDWR)
        with pytest.raises(BlockingIOError):
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        proc.kill()  # a dead holder releases the lock
        proc.wait()
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.close(fd)
    finally:
        proc.kill()
        proc.wait()
    with file_lock(lock):
        pass


def test_half_migrated_store_is_reported_not_reused(runs_dir):
    with sqlite3.connect(runs_dir / "mlflow.db") as con:
        con.execute("CREATE TABLE _alembic_tmp_experiments (x INTEGER)")
    with pytest.raises(tracking.StoreError, match=r"_alembic_tmp_experiments.*move it aside \(mv .*mlflow\.db"):
        tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)


def test_unreadable_store_is_reported(tmp_path):
    runs_dir = tmp_path / "runs"
    runs_dir.mkdir()
    (runs_dir / "mlflow.db").write_bytes(b"this is not an sqlite database" * 100)
    with pytest.raises(tracking.StoreError, match="damaged"):
        tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_running_runs_of_dead_processes_are_marked_killed(runs_dir):
    uri, experiment_id = _store(runs_dir)
    client = _client(uri)
    host = socket.gethostname()
    dead = client.create_run(experiment_id, tags={"railfw.pid": str(_dead_pid()), "railfw.host": host}).info.run_id
    alive = client.create_run(experiment_id, tags=tracking.process_tags()).info.run_id
    remote = client.create_run(experiment_id, tags={"railfw.pid": "1", "railfw.host": "elsewhere"}).info.run_id
    foreign = client.create_run(experiment_id).info.run_id  # not railfw's: no process tags
    tracking.prepare_store(uri, "railfw", runs_dir)
    status = {run_id: client.get_run(run_id).info.status for run_id in (dead, alive, remote, foreign)}
    assert status == {dead: "KILLED", alive: "RUNNING", remote: "RUNNING", foreign: "RUNNING"}
    assert "ended without closing it" in client.get_run(dead).data.tags["railfw.stale"]


def test_reused_pid_counts_as_gone():
    tags = {**tracking.process_tags(), "railfw.pid_start": "1"}  # our pid, another start time
    assert tracking._process_gone(tags)
    assert not tracking._process_gone(tracking.process_tags())


def test_interrupted_run_and_open_sweep_end_killed(runs_dir):
    uri = tracking.resolve_uri({}, runs_dir)
    config = {"tracking": {"enabled": True}, "study": {"name": "receptance"}, "rail": {"E": 1.0}}
    with pytest.raises(KeyboardInterrupt), tracking.tracked_run(config, "job", runs_dir):
        raise KeyboardInterrupt
    from omegaconf import OmegaConf

    sweep = OmegaConf.create({"tracking": {"enabled": True, "uri": None}, "paths": {"runs_dir": str(runs_dir)}})
    _, parent = tracking.start_sweep(sweep)
    try:
        client = _client(uri)
        experiment_id = client.get_run(parent).info.experiment_id
        child = client.create_run(experiment_id, tags={"mlflow.parentRunId": parent}).info.run_id
        tracking.end_interrupted()
    finally:
        os.environ.pop(tracking.PARENT_RUN_ENV, None)
    runs = {r.info.run_name: r for r in client.search_runs([experiment_id])}
    assert runs["job"].info.status == "KILLED" and runs["job"].data.tags["railfw.error"] == "interrupted"
    assert client.get_run(parent).info.status == "KILLED"
    assert client.get_run(child).info.status == "KILLED"
    assert not tracking._ACTIVE


def test_failed_run_is_failed_with_the_error(runs_dir):
    config = {"study": {"name": "receptance"}}
    with pytest.raises(ValueError), tracking.tracked_run(config, "job", runs_dir):
        raise ValueError("boom")
    client = _client(tracking.resolve_uri({}, runs_dir))
    [run] = client.search_runs([client.get_experiment_by_name("railfw").experiment_id])
    assert run.info.status == "FAILED" and run.data.tags["railfw.error"] == "ValueError: boom"
    assert int(run.data.tags["railfw.pid"]) == os.getpid()


def test_reaper_ends_descendants_of_a_killed_process(tmp_path):
    pidfile = tmp_path / "grandchild"
    script = ("import subprocess, sys, time\nfrom railfw.app import reaper\nreaper.start()\n"
              "p = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
              f"open({str(pidfile)!r}, 'w').write(str(p.pid))\nprint('ready', flush=True)\ntime.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    grandchild = int(pidfile.read_text())
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _alive(grandchild):
        time.sleep(0.1)
    assert not _alive(grandchild)


def _alive(pid: int) -> bool:
    try:
        state = open(f"/proc/{pid}/stat").read().rpartition(")")[2].split()[0]
    except OSError:
        return False
    return state != "Z"
