"""railfw against a real ``mlflow server`` on 127.0.0.1: two sweeps at once on a fresh experiment
(sqlite backend store, and PostgreSQL where its binaries are), a server that does not answer, one
that hangs or goes away mid-sweep, and interrupts during all of that."""

from __future__ import annotations

import hashlib
import logging
import os
import signal
import socket
import threading
import time
from pathlib import Path

import pytest
from mlflow_server import MlflowServer, free_port
from pg_cluster import postgres_cluster
from railfw_process import MLFLOW_RUN_LINE, RailfwProcess

from railfw.app import tracking

pytestmark = pytest.mark.slow

FAST = ["frequency.num=20", "study.tdr=false"]
#: a computation of minutes (to be interrupted or cut off), far longer than opening its run takes
LONG = ["frequency.num=1000000", "track.num_supports=2000", "solver.far_field=free", "study.tdr=false"]
#: MLflow's own HTTP settings (7 retries, backoff factor 2: minutes of retrying a server that is gone)
MLFLOW_DEFAULT_RETRIES = {"MLFLOW_HTTP_REQUEST_MAX_RETRIES": "7", "MLFLOW_HTTP_REQUEST_BACKOFF_FACTOR": "2",
                          "MLFLOW_HTTP_REQUEST_TIMEOUT": "120"}


@pytest.fixture(scope="module")
def postgres():
    """A throw-away PostgreSQL cluster (its SQLAlchemy URI), or the reason it cannot run here."""
    try:
        with postgres_cluster() as (database, _version):
            yield database
    except pytest.skip.Exception as exc:
        yield f"skip: {exc}"


@pytest.fixture(scope="module")
def servers(tmp_path_factory, postgres):
    """Started side by side (each takes seconds to import MLflow): two sqlite-backed servers (one kept
    running, one to be stopped) and, where PostgreSQL runs, one on it (else the reason it does not)."""
    started = [MlflowServer(tmp_path_factory.mktemp("mlflow")), MlflowServer(tmp_path_factory.mktemp("mlflow-gone"))]
    if not postgres.startswith("skip: "):
        started.append(MlflowServer(tmp_path_factory.mktemp("mlflow-pg"), postgres))
    try:
        for server in started:
            server.launch()
        for server in started:
            server.wait_ready()
        yield {"kept": started[0], "gone": started[1], "postgres": started[2] if len(started) > 2 else postgres}
    finally:
        for server in started:
            server.stop()


@pytest.fixture
def server(servers):
    """The server kept running (paused for a while by one test)."""
    return servers["kept"]


def _client(uri: str):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _two_sweeps_at_once(uri: str, experiment: str, tmp_path: Path) -> None:
    """Two ``railfw -m`` sweeps of 2 jobs started together on the fresh ``experiment``: both succeed,
    every run FINISHED, each job with its artifacts, byte for byte the files of its run folder."""
    args = ["-m", *FAST, "seed=1,2", f"tracking.uri={uri}", f"tracking.experiment={experiment}"]
    sweeps = [RailfwProcess(args, tmp_path / "runs", tmp_path) for _ in range(2)]
    try:
        for sweep in sweeps:
            assert sweep.finish() == 0, sweep.text()
    finally:
        for sweep in sweeps:
            sweep.kill()
    client = _client(uri)
    [found] = [e for e in client.search_experiments() if e.name == experiment]
    runs = client.search_runs([found.experiment_id])
    parents = [r for r in runs if "mlflow.parentRunId" not in r.data.tags]
    jobs = [r for r in runs if "mlflow.parentRunId" in r.data.tags]
    assert len(parents) == 2 and len(jobs) == 4
    assert sorted(r.data.tags["mlflow.parentRunId"] for r in jobs) == sorted(2 * [p.info.run_id for p in parents])
    assert {r.info.status for r in runs} == {"FINISHED"}
    for job in jobs:
        names = {a.path for a in client.list_artifacts(job.info.run_id)}
        assert {"result.nc", "result.png", "config.yaml"} <= names, names
        folder = Path(job.data.tags["railfw.output_dir"])
        copy = client.download_artifacts(job.info.run_id, "result.nc", str(tmp_path / job.info.run_id))
        assert _sha256(copy) == _sha256(folder / "result.nc")


def test_two_sweeps_at_once_on_a_fresh_experiment_lose_no_run(server, tmp_path):
    _two_sweeps_at_once(server.uri, "concurrent", tmp_path)


def test_postgresql_backend_store_takes_two_sweeps_at_once(servers, tmp_path, capsys):
    """The same on a PostgreSQL backend store (skipped, saying why, where PostgreSQL cannot run); the CI
    log says which (the skip's reason under -rs, or the line printed here)."""
    pg_server = servers["postgres"]
    if isinstance(pg_server, str):
        pytest.skip(f"PostgreSQL backend store not tested: {pg_server.removeprefix('skip: ')}")
    assert pg_server.backend.startswith("postgresql+psycopg2://")
    _two_sweeps_at_once(pg_server.uri, "concurrent", tmp_path)
    with capsys.disabled():
        print(f"\n[PostgreSQL backend store tested: two sweeps at once on {pg_server.backend.split('@')[-1]}]")


def test_processes_creating_one_experiment_at_once_all_get_it(server):
    """Eight clients at once on each of four fresh names: one experiment each, every caller its id."""
    client = _client(server.uri)
    for name in ("race-a", "race-b", "race-c", "race-d"):
        got, errors = [], []

        def make(name=name, got=got, errors=errors):
            try:
                got.append(tracking.ensure_experiment(_client(server.uri), name))
            except Exception as exc:  # noqa: BLE001 - the assertion below names it
                errors.append(exc)

        threads = [threading.Thread(target=make) for _ in range(8)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(60)
        assert not errors and len(got) == 8 and set(got) == {client.get_experiment_by_name(name).experiment_id}


def test_a_server_that_does_not_answer_is_refused_in_seconds_before_computing(tmp_path):
    """Nothing listening, or a socket that accepts and never answers: one line naming tracking.uri,
    exit status 2, no result, within seconds (measured 1.0 s refused, 6 s silent, on a 2-core machine)."""
    down = f"http://127.0.0.1:{free_port()}"
    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen(16)  # the kernel accepts connections; nobody reads them
        hung = f"http://127.0.0.1:{silent.getsockname()[1]}"
        cases = {"run": ([*FAST, f"tracking.uri={down}"], "connection refused"),
                 "sweep": (["-m", *FAST, "seed=1,2", f"tracking.uri={down}"], "connection refused"),
                 "silent": ([*FAST, f"tracking.uri={hung}"], f"no answer within {tracking.PROBE_TIMEOUT_S:g} s")}
        started = {name: RailfwProcess(args, tmp_path / "runs", tmp_path) for name, (args, _) in cases.items()}
        try:
            for name, process in started.items():
                status = process.finish(timeout=120)
                took = time.monotonic() - process.started
                uri = down if name != "silent" else hung
                assert status == 2, process.text()
                assert process.errors == [f"railfw: error: tracking.uri={uri}: the MLflow tracking server does not "
                                          f"answer ({cases[name][1]}); start it or point tracking.uri at a running one "
                                          "(docs/tracking_server.md), or set tracking.enabled=false"], process.text()
                assert took < 30 + tracking.PROBE_TIMEOUT_S, took
        finally:
            for process in started.values():
                process.kill()
    assert not list((tmp_path / "runs").rglob("result.nc"))
    assert not [p for p in (tmp_path / "runs").rglob("cli.log") if "multirun" not in p.parts]  # no run folder left


def test_sigterm_ends_railfw_at_once_while_the_server_hangs(server, tmp_path):
    """A run and a sweep computing, their runs open; the server stops answering (SIGSTOP); SIGTERM
    ends each within seconds (measured about 2 s; MLflow alone would wait 120 s per request)."""
    track = [f"tracking.uri={server.uri}", "tracking.experiment=hung"]
    started = [RailfwProcess([*LONG, *track], tmp_path / "runs", tmp_path),
               RailfwProcess(["-m", *LONG, "seed=1,2", *track], tmp_path / "runs", tmp_path)]
    try:
        for process in started:
            process.wait_for(MLFLOW_RUN_LINE)
        server.pause()
        sent = [process.terminate() for process in started]
        for process, when in zip(started, sent, strict=True):
            status = process.finish(timeout=120)
            took = time.monotonic() - when
            assert status == 143 and process.errors[-1] == "railfw: interrupted", process.text()
            assert took < 15, f"{took:.1f} s after SIGTERM:\n{process.text()}"
    finally:
        server.resume()
        for process in started:
            process.kill()


def test_a_server_gone_mid_sweep_fails_its_jobs_in_one_line_each(servers, tmp_path):
    """The server stops while a sweep's first job computes: both jobs fail with one line each, the
    first job's result stays in its run folder, the sweep ends in seconds with exit status 1. A run
    whose worker is inside MLflow's own minutes of retries by then ends on SIGTERM at once."""
    runs, gone = tmp_path / "runs", servers["gone"]
    track = [f"tracking.uri={gone.uri}", "tracking.experiment=gone"]
    sweep = RailfwProcess(["-m", "frequency.num=200", "n_jobs=1", "seed=1,2", *track], runs, tmp_path)
    single = RailfwProcess(["frequency.num=200", "n_jobs=1", *track], runs, tmp_path, env=MLFLOW_DEFAULT_RETRIES)
    try:
        for process in (sweep, single):
            process.wait_for(MLFLOW_RUN_LINE)
            process.signal_group(signal.SIGSTOP)  # held while the server goes away
        gone.stop()
        for process in (sweep, single):
            process.signal_group(signal.SIGCONT)
        resumed = time.monotonic()
        single.wait_for(r"\]\[railfw\]\[INFO\] - result: ")  # saved; the worker now logs it, and retries
        time.sleep(1.0)
        sent = single.terminate()
        assert single.finish(timeout=120) == 143, single.text()
        assert time.monotonic() - sent < 10, single.text()
        assert single.errors[-1] == "railfw: interrupted"
        assert sweep.finish(timeout=300) == 1, sweep.text()
        took = time.monotonic() - resumed
    finally:
        for process in (sweep, single):
            process.kill()
    output = "\n".join(sweep.lines)
    assert "Traceback" not in output and "Retrying" not in output, output
    failures = [line for line in sweep.lines if "][railfw][ERROR] - job " in line]
    assert len(failures) == 2 and all(f"tracking.uri={gone.uri}: the MLflow tracking server" in line
                                      for line in failures), output
    last = sweep.errors[-1]
    assert last.startswith("railfw: error: 2 sweep job(s) failed: "), sweep.errors  # the jobs, not the parent
    assert last.endswith("the MLflow tracking server does not answer (connection refused); start it or point "
                         "tracking.uri at a running one (docs/tracking_server.md), or set tracking.enabled=false"), last
    assert last.count("sweep parent run:") == 1 and len(last) < 1500, last
    [first] = [p for p in runs.rglob("multirun/*/*/0/result.nc")]
    assert first.with_name("result.nc.sha256").is_file()
    assert took < 60, took


def test_the_probe_counts_any_http_answer_and_nothing_else():
    import http.server

    class NotFound(http.server.BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802 - http.server's name
            self.send_error(404)

        def log_message(self, *args):
            pass

    web = http.server.HTTPServer(("127.0.0.1", 0), NotFound)
    thread = threading.Thread(target=web.serve_forever, daemon=True)
    thread.start()
    try:
        tracking.probe_server(f"http://user:secret@127.0.0.1:{web.server_port}/mlflow/")  # a 404 is an answer
    finally:
        web.shutdown()
        web.server_close()
    down = f"http://127.0.0.1:{free_port()}"
    with pytest.raises(tracking.ServerError, match=r"^tracking\.uri=http://127\.0\.0\.1:\d+: the MLflow tracking "
                                                   r"server does not answer \(connection refused\)"):
        tracking.probe_server(down)
    with socket.socket() as silent:
        silent.bind(("127.0.0.1", 0))
        silent.listen(4)
        began = time.monotonic()
        with pytest.raises(tracking.ServerError, match=r"no answer within 0\.5 s"):
            tracking.probe_server(f"http://127.0.0.1:{silent.getsockname()[1]}", timeout=0.5)
        assert time.monotonic() - began < 3


def test_http_settings_give_up_in_seconds_unless_the_environment_says_otherwise(server, tmp_path, monkeypatch,
                                                                                caplog):
    for logger in ("urllib3.connectionpool", "mlflow.store.db.utils"):  # railfw quiets them: restored afterwards
        caplog.set_level(logging.WARNING, logger=logger)
    for name in tracking.HTTP_DEFAULTS:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("MLFLOW_HTTP_REQUEST_TIMEOUT", "45")
    tracking.prepare_store(server.uri, "settings", tmp_path)
    assert os.environ["MLFLOW_HTTP_REQUEST_TIMEOUT"] == "45"  # the user's value stays
    assert os.environ["MLFLOW_HTTP_REQUEST_MAX_RETRIES"] == tracking.HTTP_DEFAULTS["MLFLOW_HTTP_REQUEST_MAX_RETRIES"]
    with tracking.fail_fast(server.uri):
        assert os.environ["MLFLOW_HTTP_REQUEST_MAX_RETRIES"] == "0"
        assert os.environ["MLFLOW_HTTP_REQUEST_TIMEOUT"] == tracking.FAIL_FAST["MLFLOW_HTTP_REQUEST_TIMEOUT"]
    assert os.environ["MLFLOW_HTTP_REQUEST_TIMEOUT"] == "45"
