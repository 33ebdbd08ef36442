"""A real ``mlflow server`` on 127.0.0.1 for the tests that track to a server (started, waited for, stopped)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["free_port", "mlflow_server", "MlflowServer", "running_server", "running_servers"]


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class MlflowServer:
    """``mlflow server`` on 127.0.0.1: a backend store (sqlite in ``store`` unless ``backend`` names a
    database) and served artifacts in ``store/artifacts`` (uploads go through the server, as from
    another machine). :meth:`start` waits until it answers ``/health``; :meth:`stop` ends its whole
    process group; :meth:`pause` / :meth:`resume` stop and continue it (a server that hangs)."""

    def __init__(self, store: Path, backend: str | None = None, port: int | None = None, workers: int = 1) -> None:
        self.store, self.port, self.workers = store, port or free_port(), workers
        self.backend = backend or f"sqlite:///{store / 'db.sqlite'}"
        self.process: subprocess.Popen | None = None

    @property
    def uri(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self, timeout: float = 120.0) -> MlflowServer:
        """:meth:`launch`, then :meth:`wait_ready`."""
        return self.launch().wait_ready(timeout)

    def launch(self) -> MlflowServer:
        """Start the server's process (returns at once)."""
        self.store.mkdir(parents=True, exist_ok=True)
        env = {**os.environ, "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false"}
        log = open(self.store / "server.log", "ab")  # noqa: SIM115 - kept by the process
        self.process = subprocess.Popen(
            [sys.executable, "-m", "mlflow", "server", "--backend-store-uri", self.backend,
             "--artifacts-destination", (self.store / "artifacts").as_uri(), "--host", "127.0.0.1",
             "--port", str(self.port), "--workers", str(self.workers)],
            cwd=self.store, env=env, stdout=log, stderr=log, start_new_session=True)
        log.close()
        return self

    def wait_ready(self, timeout: float = 120.0) -> MlflowServer:
        """Wait until the launched server answers ``/health``; stop it and raise after ``timeout`` s."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"mlflow server exited ({self.process.returncode}): {self.log_tail()}")
            try:
                with urllib.request.urlopen(f"{self.uri}/health", timeout=2) as answer:
                    if answer.status == 200:
                        return self
            except OSError:
                time.sleep(0.3)
        self.stop()
        raise RuntimeError(f"mlflow server did not answer within {timeout:g} s: {self.log_tail()}")

    def log_tail(self) -> str:
        try:
            return (self.store / "server.log").read_text(errors="replace")[-2000:]
        except OSError:
            return ""

    def pause(self) -> None:
        os.killpg(self.process.pid, signal.SIGSTOP)

    def resume(self) -> None:
        os.killpg(self.process.pid, signal.SIGCONT)

    def stop(self) -> None:
        if self.process is None or self.process.poll() is not None:
            return
        try:
            os.killpg(self.process.pid, signal.SIGCONT)
            os.killpg(self.process.pid, signal.SIGTERM)
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=10)
        except ProcessLookupError:
            pass


@contextmanager
def running_server(store: Path, backend: str | None = None) -> Iterator[MlflowServer]:
    """A started :class:`MlflowServer`, stopped afterwards (also on failure)."""
    with running_servers([store], backend) as (server,):
        yield server


@contextmanager
def running_servers(stores: list[Path], backend: str | None = None) -> Iterator[tuple[MlflowServer, ...]]:
    """One started :class:`MlflowServer` per folder of ``stores``, started side by side (each takes
    seconds to import MLflow), all stopped afterwards (also on failure)."""
    servers = tuple(MlflowServer(store, backend) for store in stores)
    try:
        for server in servers:
            server.launch()
        for server in servers:
            server.wait_ready()
        yield servers
    finally:
        for server in servers:
            server.stop()


@contextmanager
def mlflow_server(store: Path, port: int | None = None) -> Iterator[int]:
    """Run ``mlflow server`` with a sqlite store and served artifacts in ``store``; yield its port
    once it answers (within 120 s); stop it (its whole process group) afterwards."""
    server = MlflowServer(store, port=port)
    try:
        server.start()
        yield server.port
    finally:
        server.stop()
