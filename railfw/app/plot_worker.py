"""A forked process that loads matplotlib while the command line composes, validates and computes.

Plotting costs a single run about half a second of imports and first-draw set-up (fonts, text
layout). :meth:`PlotWorker.start` forks first thing at start-up; the child imports xarray and the
plotting code on the second core and, if no request is waiting yet, draws a throw-away figure
(about 0.16 s, saving about 0.07 s of the real plot). Then it waits for one request: the result
Dataset itself (pickled through the pipe as soon as the study returns) and the path of the PNG to
write. It plots while the main process saves ``result.nc`` and answers ``ok`` or the error.
If the parent ends first (error, Ctrl-C, ``kill -9``), the request pipe closes and the child
exits. POSIX only; elsewhere :meth:`start` returns None and the CLI plots in-process.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import sys
import threading
import warnings
from pathlib import Path
from typing import Any

from railfw.app.fork_server import fork_server

__all__ = ["PlotWorker", "PlotError"]


#: modules the plots never use that xarray and matplotlib import when installed: pandas' optional
#: pyarrow and matplotlib's 3-D toolkit (together 0.1-0.2 s of the child's imports, which are on the
#: command line's critical path); kept out of the child, so a plot that needs them fails there and
#: the parent draws it
UNUSED_MODULES = ("pyarrow", "mpl_toolkits.mplot3d")


class PlotError(RuntimeError):
    """The plot worker could not write the plot (its message carries the worker's error)."""


class PlotWorker:
    """Handle on the forked plotting process: :meth:`plot` once, or :meth:`close`."""

    def __init__(self, pid: int, request: int, reply: int) -> None:
        self.pid, self._request, self._reply = pid, request, reply
        self._sender: threading.Thread | None = None
        self._png = Path()

    @classmethod
    def start(cls) -> PlotWorker | None:
        """Fork the worker (None where ``os.fork`` is missing)."""
        started = fork_server(_serve)
        return None if started is None else cls(*started)

    def submit(self, ds: Any, png: str | Path) -> None:
        """Hand the worker the Dataset ``ds`` to plot into ``png``; returns at once (a thread writes
        the pipe, so a large result never blocks the caller while the worker is still warming up)."""
        request, self._request = self._request, -1
        payload = pickle.dumps((str(png), ds), protocol=pickle.HIGHEST_PROTOCOL)

        def send() -> None:
            try:
                view = memoryview(payload)
                while view:
                    view = view[os.write(request, view):]
            except OSError:
                pass  # the worker is gone: wait() reports it
            finally:
                os.close(request)

        self._sender = threading.Thread(target=send, name="railfw-plot-request", daemon=True)
        self._sender.start()
        self._png = Path(png)

    def wait(self) -> Path:
        """The PNG path once the worker has written it; raises :class:`PlotError` with its error."""
        answer = _read_all(self._reply).decode(errors="replace")
        self._sender.join()
        self.close()
        if answer != "ok":
            raise PlotError(answer or "the plot worker ended without an answer")
        return self._png

    def plot(self, ds: Any, png: str | Path) -> Path:
        """:meth:`submit` then :meth:`wait`."""
        self.submit(ds, png)
        return self.wait()

    def abort(self) -> None:
        """End the worker now, whatever it is doing (the run failed before its plot was needed)."""
        if self.pid:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if self._sender is not None:
            self._sender.join()
        self.close()

    def close(self) -> None:
        """End the worker (at once if it has no request: nothing to wait for) and reap it."""
        unused = self._request >= 0  # never submitted: nothing to wait for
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
    try:
        os.nice(5)  # beside the tracking worker (three processes, two cores) MLflow's long import goes first
    except OSError:
        pass
    status = 0
    for name in UNUSED_MODULES:
        sys.modules.setdefault(name, None)  # an import of it raises ImportError, which both libraries expect
    warnings.filterwarnings("ignore", message="Unable to import Axes3D")
    try:
        try:
            import railfw.results.netcdf  # noqa: F401 - xarray, to unpickle the Dataset
            from railfw.results.plots import common as plotting

            plotting.import_matplotlib()
            if not select.select([request], [], [], 0)[0]:  # idle still: the first draw's set-up now
                plotting.warm_up()
        except Exception:  # noqa: BLE001 - the real plot below reports any real problem
            pass
        data = _read_all(request)
        if data:
            try:
                from railfw.results.plots import plot_result

                png, ds = pickle.loads(data)
                plot_result(ds, png)
                os.write(reply, b"ok")
            except Exception as exc:  # noqa: BLE001 - reported to the parent, which raises it
                os.write(reply, f"{type(exc).__name__}: {exc}".encode()[:4000])
    except BaseException:  # noqa: BLE001
        status = 1
    finally:
        os._exit(status)
