"""``python -m railfw`` as a background process whose output lines are watched as they come (for the
tests that stop a tracking server, or railfw itself, at a chosen moment)."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

__all__ = ["RailfwProcess", "MLFLOW_RUN_LINE"]

#: the log line of a run just opened on its store (railfw.app.tracking.open_run), before it computes
MLFLOW_RUN_LINE = r"MLflow run [0-9a-f]{32} "


class RailfwProcess:
    """``python -m railfw *args`` in its own process group, runs folder ``runs_dir``; stdout and stderr
    are read by threads into :attr:`lines` (stderr's also into :attr:`errors`)."""

    def __init__(self, args: list[str], runs_dir: Path, cwd: Path, env: dict[str, str] | None = None) -> None:
        full = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), **(env or {})}
        if "MLFLOW_TRACKING_URI" not in (env or {}):
            full.pop("MLFLOW_TRACKING_URI", None)
        self.args = args
        self.lines: list[str] = []
        self.errors: list[str] = []
        self._seen = threading.Condition()
        self.started = time.monotonic()
        self.process = subprocess.Popen([sys.executable, "-m", "railfw", *args], cwd=cwd, env=full, text=True,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
        self._readers = [threading.Thread(target=self._read, args=(stream, err), daemon=True)
                         for stream, err in ((self.process.stdout, False), (self.process.stderr, True))]
        for reader in self._readers:
            reader.start()

    def _read(self, stream, is_err: bool) -> None:
        for line in stream:
            with self._seen:
                self.lines.append(line.rstrip("\n"))
                if is_err:
                    self.errors.append(line.rstrip("\n"))
                self._seen.notify_all()
        with self._seen:
            self._seen.notify_all()

    def wait_for(self, pattern: str, timeout: float = 120.0) -> str:
        """The first output line matching ``pattern``; AssertionError after ``timeout`` s or at exit."""
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout
        with self._seen:
            while True:
                found = next((line for line in self.lines if regex.search(line)), None)
                if found is not None:
                    return found
                if self.process.poll() is not None and not any(r.is_alive() for r in self._readers):
                    raise AssertionError(f"railfw ended ({self.process.returncode}) before {pattern!r}:\n{self.text()}")
                if time.monotonic() > deadline:
                    raise AssertionError(f"no {pattern!r} within {timeout:g} s:\n{self.text()}")
                self._seen.wait(0.2)

    def signal_group(self, signum: int) -> None:
        os.killpg(self.process.pid, signum)

    def terminate(self) -> float:
        """SIGTERM to railfw's main process; returns the time it was sent (monotonic)."""
        self.process.send_signal(signal.SIGTERM)
        return time.monotonic()

    def finish(self, timeout: float = 300.0) -> int:
        """Wait for the exit (its status), the output read to its end."""
        status = self.process.wait(timeout=timeout)
        for reader in self._readers:
            reader.join(10)
        return status

    def text(self) -> str:
        return "\n".join(self.lines[-60:])

    def kill(self) -> None:
        """End the process group if it is still running (test clean-up)."""
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGCONT)
                os.killpg(self.process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.process.wait(timeout=30)
