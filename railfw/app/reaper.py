"""Descendants never outlive the railfw process, however it ends (``kill -9`` included).

loky workers notice a dead parent only between tasks, so after ``kill -9`` they finished their
frequency chunk first (tens of seconds of CPU on big tracks). :func:`start` marks the process tree
with ``RAILFW_ROOT_PID`` in the environment and forks a tiny watchdog that blocks on a pipe; when
the railfw process ends, the pipe closes and the watchdog terminates every process still carrying
the mark (SIGTERM, then SIGKILL after a grace period). Linux only (``/proc``); a no-op elsewhere.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

__all__ = ["ROOT_ENV", "start", "marked_processes"]

#: environment variable naming the railfw process whose descendants the watchdog ends
ROOT_ENV = "RAILFW_ROOT_PID"
_GRACE_S = 1.0


def marked_processes(root: int) -> list[int]:
    """Pids (other than this process) whose environment carries ``RAILFW_ROOT_PID=<root>``."""
    mark = f"{ROOT_ENV}={root}".encode()
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            environ = (entry / "environ").read_bytes()
        except OSError:
            continue
        if mark in environ.split(b"\0"):
            found.append(int(entry.name))
    return found


def _watch(read_end: int, root: int) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is for the railfw process, not for us
    devnull = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):  # never hold the caller's pipes open
        os.dup2(devnull, fd)
    while os.read(read_end, 1):
        pass
    pending = marked_processes(root)
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in pending:
            try:
                os.kill(pid, sig)
            except OSError:
                pass
        deadline = time.monotonic() + _GRACE_S
        while pending and time.monotonic() < deadline:
            time.sleep(0.05)
            pending = [pid for pid in pending if Path(f"/proc/{pid}").exists() and not _zombie(pid)]
        if not pending:
            break


def _zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] == "Z"
    except OSError:
        return True


def start() -> bool:
    """Mark this process tree and fork the watchdog; False where unsupported or already running."""
    if not Path("/proc/self/environ").exists() or not hasattr(os, "fork") or os.environ.get(ROOT_ENV) == str(
        os.getpid()
    ):
        return False
    root = os.getpid()
    os.environ[ROOT_ENV] = str(root)
    read_end, write_end = os.pipe()
    if os.fork() == 0:  # the watchdog
        try:
            os.close(write_end)
            _watch(read_end, root)
        finally:
            os._exit(0)
    os.close(read_end)
    os.set_inheritable(write_end, False)  # only this process holds the pipe open
    return True
