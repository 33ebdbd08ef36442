"""parallel.backend=dask: every map of a study on a real Dask cluster on 127.0.0.1, bitwise the joblib result.

A LocalCluster of two worker processes (parallel.address=null), and a scheduler and two workers
started here as processes of their own (``python -m dask scheduler`` / ``dask worker``) reached
through parallel.address; a worker killed while it computes a chunk (the scheduler runs the chunk
again on the other), a cluster left without workers (one line, no hang), bad parallel.* values.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time
from contextlib import ExitStack

import numpy as np
import pytest

pytest.importorskip("distributed", reason="the dask extra is not installed (pip install 'railfw[dask]')")

import railfw  # noqa: E402
from railfw.errors import ConfigError, RailfwError  # noqa: E402
from railfw.parallel import allocator, backend, dask_map, policy  # noqa: E402

RANDOM = ["study=random_track", "progress=false", "track.num_supports=40", "frequency.num=30",
          "track.random.spacing=[0.3,0.9]", "track.random.ballast_factor=[0,2]"]
RECEPTANCE = ["progress=false", "frequency.num=120", "frequency.stop=1500", "study.positions=[]",
              "study.uncertainty={samples: 6, parameters: {track.pad.stiffness: {distribution: lognorm, s: 0.3}}}"]
LOCAL = ["parallel.backend=dask", "n_jobs=2"]


@pytest.fixture(autouse=True)
def spread_small_maps(monkeypatch):
    """Small test grids still map over the workers (the serial shortcut is for real runs)."""
    monkeypatch.setattr(policy, "SERIAL_BELOW", 0.0)
    monkeypatch.setattr(policy, "COLD_POOL_BELOW", 0.0)


@pytest.fixture(scope="module", autouse=True)
def closed_at_the_end():
    yield
    dask_map.close()  # the local cluster's workers end, every client of this module disconnects


def _run(*overrides: str):
    return railfw.run_study(railfw.compose(list(overrides)))


def _assert_identical(a, b) -> None:
    names = [n for n in a.data_vars if a[n].dtype.kind in "fciub"]
    assert names and set(names) == {n for n in b.data_vars if b[n].dtype.kind in "fciub"}
    for name in names:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


def _computed_on_the_cluster(runner: dask_map.DaskRunner, workers: int = 2) -> None:
    record = runner.last_map
    assert record.tasks >= 2 * workers and len(record.workers) == workers, record


# --- a local cluster (parallel.address=null) ------------------------------------------------------


def test_random_track_on_a_local_cluster_is_bitwise_joblib_and_one_job():
    one = _run(*RANDOM, "study.samples=12", "n_jobs=1")
    joblib = _run(*RANDOM, "study.samples=12", "n_jobs=2")
    dask_map.close_local_cluster()
    environment = dict(os.environ)
    dask = _run(*RANDOM, "study.samples=12", *LOCAL)  # starts the local cluster
    assert dict(os.environ) == environment  # the nannies' pre-spawn settings did not stay in this process
    runner = dask_map.local_cluster(2)  # the same cluster: started once, kept
    _computed_on_the_cluster(runner)
    if sys.platform.startswith("linux") and "MALLOC_TRIM_THRESHOLD_" not in os.environ:
        assert all(runner.client.run(allocator.tune).values())  # the workers' heap is kept as joblib's
    _assert_identical(dask, one)
    _assert_identical(dask, joblib)
    assert dask["receptance"].shape == (12, 30)


def test_receptance_with_uncertainty_on_a_local_cluster_is_bitwise_one_job():
    one = _run(*RECEPTANCE, "n_jobs=1")
    dask = _run(*RECEPTANCE, *LOCAL)
    _computed_on_the_cluster(dask_map.local_cluster(2))  # the last map: the uncertainty samples
    _assert_identical(dask, one)
    assert dask["tdr_samples"].shape[0] == 6 and np.all(np.isfinite(dask["tdr_samples"].values))


def test_one_job_or_a_short_map_stays_in_this_process(monkeypatch):
    with backend.using("dask", None, 1) as runner:
        assert runner is None  # nothing to distribute: no cluster
    monkeypatch.setattr(policy, "SERIAL_BELOW", 1e9)
    with backend.using("dask", None, 2) as runner:
        plan = policy.plan_map(100, policy.per_item_seconds(1e-3), n_jobs=2)
        assert runner is not None and plan.jobs == 1 and len(plan.chunks) == 1
    monkeypatch.setattr(policy, "SERIAL_BELOW", 0.0)
    with backend.using("dask", None, 2) as runner:
        plan = policy.plan_map(100, policy.per_item_seconds(1e-3), n_jobs=2)
        assert plan.jobs == 2 and len(plan.chunks) == 4 and plan.where == runner.where
    assert backend.active() is None  # left as it was


# --- a scheduler and workers as processes of their own (parallel.address) -------------------------


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(stack: ExitStack, *args: str, log) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log, stderr=subprocess.STDOUT,
                            env={**os.environ, "PYTHONWARNINGS": "ignore"})

    def stop() -> None:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(10)

    stack.callback(stop)
    return proc


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """(address, start_worker): a ``dask scheduler`` process on 127.0.0.1; workers are started by the tests."""
    log = open(tmp_path_factory.mktemp("dask") / "cluster.log", "w")  # noqa: SIM115 - closed by the stack
    with ExitStack() as stack:
        stack.callback(log.close)
        port = _free_port()
        _start(stack, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard", log=log)
        address = f"tcp://127.0.0.1:{port}"

        def start_worker() -> subprocess.Popen:
            return _start(stack, "worker", address, "--nthreads", "1", "--no-nanny", "--no-dashboard",
                          "--host", "127.0.0.1", log=log)

        yield address, start_worker
        dask_map.close()  # disconnect before the processes are stopped


def test_a_scheduler_without_workers_is_refused_in_one_line(scheduler, monkeypatch):
    address, _ = scheduler
    monkeypatch.setattr(dask_map, "WORKER_WAIT_SECONDS", 1.0)
    monkeypatch.setattr(dask_map, "CONNECT_SECONDS", 20.0)  # the scheduler process may still be starting
    with pytest.raises(ConfigError, match=r"^parallel\.address='tcp://127\.0\.0\.1:\d+': the Dask scheduler has no "
                                          r"worker") as err:
        _run(*RANDOM, "study.samples=4", f"parallel.address={address}", "parallel.backend=dask")
    assert "\n" not in str(err.value)


def _worker_pids(address: str, count: int) -> dict[str, int]:
    """Worker address -> process id, once ``count`` workers have joined."""
    from distributed import Client

    with Client(address, timeout=20, set_as_default=False) as probe:
        probe.wait_for_workers(count, timeout=30)
        return probe.run(os.getpid)


class Killer(threading.Thread):
    """SIGKILLs each worker of ``targets`` (address -> pid) as soon as it computes a chunk of a map."""

    def __init__(self, address: str, targets: dict[str, int]) -> None:
        super().__init__(daemon=True)
        self.address, self.targets, self.killed = address, dict(targets), []
        self.ready = threading.Event()

    def run(self) -> None:
        from distributed import Client

        with Client(self.address, timeout=20, set_as_default=False) as probe:
            self.ready.set()
            deadline = time.monotonic() + 30
            while self.targets and time.monotonic() < deadline:
                processing = probe.processing()
                for victim, pid in list(self.targets.items()):
                    if any(str(key).startswith("railfw-chunk") for key in processing.get(victim, ())):
                        os.kill(pid, signal.SIGKILL)
                        self.killed.append(pid)
                        del self.targets[victim]
                time.sleep(0.01)

    def __enter__(self) -> Killer:
        self.start()
        assert self.ready.wait(20)
        return self

    def __exit__(self, *exc: object) -> None:
        self.join(35)


def test_a_cluster_of_its_own_processes_and_a_killed_worker(scheduler, monkeypatch):
    address, start_worker = scheduler
    workers = {w.pid: w for w in (start_worker(), start_worker())}
    remote = [*RANDOM, "study.samples=120", "parallel.backend=dask", f"parallel.address={address}", "n_jobs=2"]
    one = _run(*RANDOM, "study.samples=120", "n_jobs=1")
    first = _run(*remote)  # waits for a worker: the connection is kept for the next runs
    runner = dask_map.connect(address)
    _computed_on_the_cluster(runner)
    _assert_identical(first, one)

    pids = _worker_pids(address, 2)
    victim = next(iter(pids))
    with Killer(address, {victim: pids[victim]}) as killer:
        again = _run(*remote)
    assert killer.killed == [pids[victim]] and workers[pids[victim]].wait(10) == -signal.SIGKILL
    _assert_identical(again, one)  # the chunk it was computing was computed again on the other worker

    workers.update({w.pid: w for w in [start_worker()]})
    pids = _worker_pids(address, 2)
    monkeypatch.setattr(dask_map, "NO_WORKER_SECONDS", 1.0)
    start = time.monotonic()
    with Killer(address, pids) as killer, pytest.raises(RailfwError, match=(
            r"^parallel\.address=tcp://127\.0\.0\.1:\d+: no worker in the cluster for 1 s; the run is stopped")) as err:
        _run(*remote)
    assert len(killer.killed) == 2 and "\n" not in str(err.value)
    assert time.monotonic() - start < 20  # stopped, not hung


# --- bad parallel.* values: one line before anything is computed ----------------------------------


@pytest.mark.parametrize(("overrides", "message"), [
    (["parallel.backend=ray"], r"^parallel\.backend='ray': must be one of joblib, dask$"),
    (["parallel.backend=dask", "parallel.address=localhost"], r"^parallel\.address='localhost': a Dask scheduler's "
                                                              r"tcp://host:port"),
    (["parallel.backend=dask", "parallel.address=tcp://127.0.0.1:99999"], r"^parallel\.address='tcp://127\.0\.0\."
                                                                          r"1:99999': a Dask scheduler's"),
    (["parallel.address=tcp://127.0.0.1:8786"], r"is read by parallel\.backend=dask only"),
    (["parallel.backend=dask", "parallel.address=tls://127.0.0.1:1"], r"^parallel\.address='tls://127\.0\.0\.1:1': "
                                                                       r"tls:// needs a Dask security context"),
    (["+parallel.workers=4"], r"^parallel\.workers=4: unknown key"),
])
def test_bad_parallel_values_are_refused_in_one_line(overrides, message):
    with pytest.raises(ConfigError, match=message) as err:
        railfw.prepare(railfw.compose([*RANDOM, *overrides]))
    assert "\n" not in str(err.value)


def test_a_parallel_value_that_is_no_node_is_refused():
    cfg = railfw.api.resolved_config(railfw.compose(RANDOM))
    cfg["parallel"] = "dask"
    with pytest.raises(ConfigError, match=r"^parallel='dask': must be a config node"):
        railfw.prepare(cfg)


def test_the_dask_backend_without_dask_installed_names_the_extra(monkeypatch):
    monkeypatch.setattr(backend, "dask_installed", lambda: False)
    with pytest.raises(ConfigError, match=r"^parallel\.backend='dask': needs the dask extra: "
                                          r"pip install 'railfw\[dask\]'$"):
        railfw.prepare(railfw.compose([*RANDOM, "parallel.backend=dask"]))


def test_a_scheduler_that_does_not_answer_is_refused_in_one_line(monkeypatch):
    monkeypatch.setattr(dask_map, "CONNECT_SECONDS", 0.5)
    address = f"tcp://127.0.0.1:{_free_port()}"  # nothing listens there
    with pytest.raises(ConfigError, match=r"^parallel\.address='tcp://127\.0\.0\.1:\d+': no Dask scheduler answered "
                                          r"within 0\.5 s"):
        _run(*RANDOM, "study.samples=4", "parallel.backend=dask", f"parallel.address={address}")
