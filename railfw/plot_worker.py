"""A forked process that loads matplotlib while the command line composes, validates and computes.

Plotting costs a single run about half a second of imports and first-draw set-up (fonts, text
layout) after the result is saved. :meth:`PlotWorker.start` forks at start-up; the child imports
the plotting code and draws a throw-away figure on the second core, then waits for one request:
the paths of the saved ``result.nc`` and of the PNG to write. It reads the result back, plots it
and answers ``ok`` or the error. If the parent ends first (error, Ctrl-C, ``kill -9``), the
request pipe closes and the child exits. POSIX only; elsewhere :meth:`start` returns None and the
CLI plots in-process.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path

from railfw.forked import fork_server

__all__ = ["PlotWorker", "PlotError"]


class PlotError(RuntimeError):
    """The plot worker could not write the plot (its message carries the worker's error)."""


class PlotWorker:
    """Handle on the forked plotting process: :meth:`plot` once, or :meth:`close`."""

    def __init__(self, pid: int, request: int, reply: int) -> None:
        self.pid, self._request, self._reply = pid, request, reply

    @classmethod
    def start(cls) -> PlotWorker | None:
        """Fork the worker (None where ``os.fork`` is missing)."""
        started = fork_server(_serve)
        return None if started is None else cls(*started)

    def plot(self, result: Path, png: Path) -> Path:
        """Have the worker plot ``result`` (a saved result file) into ``png``; wait for it."""
        os.write(self._request, f"{result}\0{png}".encode())
        os.close(self._request)
        self._request = -1
        answer = _read_all(self._reply).decode(errors="replace")
        self.close()
        if answer != "ok":
            raise PlotError(answer or "the plot worker ended without an answer")
        return png

    def close(self) -> None:
        """End the worker (at once if it has no request: nothing to wait for) and reap it."""
        unused = self._request >= 0
        for fd in (self._request, self._reply):
            if fd >= 0:
                os.close(fd)
        self._request = self._reply = -1
        if self.pid and unused:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if self.pid:
            try:
                os.waitpid(self.pid, 0)
            except ChildProcessError:
                pass
            self.pid = 0


def _read_all(fd: int) -> bytes:
    chunks = []
    while chunk := os.read(fd, 65536):
        chunks.append(chunk)
    return b"".join(chunks)


def _serve(request: int, reply: int) -> None:  # pragma: no cover - child process
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C ends it silently, like the parent's one line
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    status = 0
    try:
        try:
            import h5netcdf  # noqa: F401 - read back by open_result

            from railfw import plotting, registry

            for name in registry.available("studies"):  # plot_result picks the study's plot
                registry.load("studies", name)
            plotting.warm_up()
        except Exception:  # noqa: BLE001 - the real plot below reports any real problem
            pass
        data = _read_all(request)
        if data:
            result, png = data.decode().split("\0")
            try:
                from railfw.plotting import plot_result
                from railfw.results import open_result

                plot_result(open_result(result, verify=False), png)
                os.write(reply, b"ok")
            except Exception as exc:  # noqa: BLE001 - reported to the parent, which raises it
                os.write(reply, f"{type(exc).__name__}: {exc}".encode()[:4000])
    except BaseException:  # noqa: BLE001
        status = 1
    finally:
        os._exit(status)
