"""A forked process that imports MLflow and opens its store while the command line computes.

Importing MLflow's client and sqlite store costs a single run about 2 s of CPU, opening the
store a little more; done in the main process it adds up with the computation. The command line
forks this worker at start-up (:meth:`TrackingWorker.start`); the child imports MLflow
(:func:`railfw.app.tracking.import_mlflow`) on the second core, then serves two requests, each answered once:

1. ``open`` (sent when the configuration is valid): prepare the store under its lock, mark stale
   runs, create the run with the main process's tags (its pid: a ``kill -9`` of the main process
   leaves a run that the next start marks stale, as before) and log the params;
   :func:`railfw.app.tracking.open_run`.
2. ``end``: FINISHED after logging the metrics and artifacts (sent only once ``result.nc`` is
   saved), FAILED with the error, or KILLED. A run ends once; a later ``end`` is a no-op.

The worker ignores SIGINT/SIGTERM (the main process tells it how the run ends) and forwards the
``railfw`` log records to the main process, which logs them (Hydra's console and ``cli.log``).
If the main process goes away the request pipe closes and the worker exits, leaving any open run
RUNNING for the stale-run check. POSIX only; elsewhere :meth:`start` returns None and the
command line tracks in-process (:func:`railfw.app.tracking.tracked_run`).
"""

from __future__ import annotations

import contextlib
import logging
import os
import pickle
import queue
import signal
import struct
import threading
import time
import traceback
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from railfw.app.fork_server import fork_server
from railfw.app.tracking import PARENT_RUN_ENV
from railfw.errors import RailfwError

__all__ = ["TrackingWorker", "TrackingError"]

log = logging.getLogger(__name__)

_HEADER = struct.Struct("!I")
#: seconds to wait for the worker to mark an interrupted run KILLED
INTERRUPT_WAIT_S = 30.0
#: the same on a tracking server (which answered the quick probe); one that does not answer is not waited for
SERVER_INTERRUPT_WAIT_S = 5.0


class TrackingError(RuntimeError):
    """The tracking worker failed (its message carries the worker's traceback) or ended unexpectedly."""


class TrackingWorker:
    """Handle on the forked tracking process: :meth:`open`, then :meth:`end`; or :meth:`close` unused."""

    def __init__(self, pid: int, request: int, reply: int) -> None:
        self.pid, self._request, self._reply = pid, request, reply
        self._answers: queue.Queue[tuple[Any, ...]] = queue.Queue()
        self._sender: threading.Thread | None = None
        self._pending = 0  # requests sent and not yet answered
        self._uri = ""  # the run's tracking URI, once asked to open it
        self.opened = self.ended = False

    @classmethod
    def start(cls, sqlite_likely: bool = True) -> TrackingWorker | None:
        """Fork the worker (None where ``os.fork`` is missing); ``sqlite_likely``: also import the sqlite store."""
        started = fork_server(_serve, sqlite_likely)
        return None if started is None else cls(*started)

    def open(self, config: Mapping[str, Any], run_name: str, runs_dir: str | Path, tags: Mapping[str, str]) -> None:
        """Ask for the run (returns at once); ``tags`` include this process's :func:`~railfw.app.tracking.process_tags`."""
        from railfw.app.tracking import resolve_uri

        env = {k: v for k, v in os.environ.items() if k.startswith("MLFLOW_") or k == PARENT_RUN_ENV}  # as of now
        self._uri = resolve_uri(config.get("tracking") or {}, runs_dir)
        config = config if isinstance(config, dict) else dict(config)  # a ResolvedConfig stays one: its record
        message = ("open", config, run_name, str(Path(runs_dir).resolve()), dict(tags), env)
        threading.Thread(target=self._listen, name="railfw-tracking-replies", daemon=True).start()
        # a large config must not block this process while the worker is still importing
        self._sender = threading.Thread(target=_send, args=(self._request, message), daemon=True)
        self._sender.start()
        self._pending += 1
        self.opened = True

    def end(self, exc: BaseException | None = None, metrics: Mapping[str, float] | None = None,
            artifacts: list[Path] | None = None, timeout: float | None = None,
            params: Mapping[str, str] | None = None) -> None:
        """End the run as the study ended (see :func:`railfw.app.tracking.outcome`): with ``exc`` None
        log ``metrics`` and ``artifacts`` and mark it FINISHED. Waits for the worker, then reaps it.

        Raises :class:`railfw.app.tracking.StoreError` (a RailfwError: bad store or runs directory) or
        :class:`TrackingError` if the worker failed to open, log or end the run; the first failure wins.
        An interrupted run on a tracking server waits at most :data:`SERVER_INTERRUPT_WAIT_S`, and not
        at all for a server that does not answer a quick probe (the run stays RUNNING: the next start's
        stale-run check ends it), whatever the worker's requests are doing.
        """
        from railfw.app.tracking import ServerError, outcome, probe_server, server_uri

        if not self.opened or self.ended:
            return
        self.ended = True
        status, error = outcome(exc)
        if isinstance(exc, KeyboardInterrupt) and server_uri(self._uri):
            try:
                probe_server(self._uri, timeout=1.0)
            except ServerError as down:
                self.close()  # SIGKILL: it may be inside MLflow's retries
                raise down from None
            timeout = SERVER_INTERRUPT_WAIT_S if timeout is None else min(timeout, SERVER_INTERRUPT_WAIT_S)
        message = ("end", status, error, {k: float(v) for k, v in (metrics or {}).items()},
                   [str(path) for path in artifacts or []], int(time.time() * 1000),
                   {str(k): str(v) for k, v in (params or {}).items()})
        try:
            if self._sender is not None:
                self._sender.join(timeout)
            _send(self._request, message)
            self._pending += 1
        except OSError:
            pass  # the worker is gone: its answer below says so
        failure = None
        deadline = None if timeout is None else time.monotonic() + timeout
        while self._pending:
            try:
                answer = self._answers.get(timeout=None if deadline is None else max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                failure = failure or TrackingError(f"the tracking worker did not answer within {timeout:g} s")
                break
            if answer[0] == "gone":
                failure = failure or TrackingError("the tracking worker ended unexpectedly")
                break
            self._pending -= 1
            if answer[0] == "error" and failure is None:
                failure = _failure(*answer[1:])
        self.close()
        if failure is not None:
            raise failure

    def close(self) -> None:
        """End the worker: at once if it was never asked to end a run or has not answered
        (given up on, or an interrupt cut the wait short), else reap it as it exits."""
        for fd in (self._request, self._reply):
            if fd >= 0:
                with contextlib.suppress(OSError):
                    os.close(fd)
        self._request = self._reply = -1
        if self.pid and (not self.ended or self._pending):
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)  # a run it leaves RUNNING is marked stale at the next start
        if self.pid:
            with contextlib.suppress(ChildProcessError):
                os.waitpid(self.pid, 0)
            self.pid = 0

    def _listen(self) -> None:
        """Reader thread: log the worker's records, queue its answers; ``gone`` at end of file."""
        reply = self._reply
        while True:
            try:
                message = _receive(reply)
            except (OSError, EOFError, pickle.UnpicklingError):
                message = None
            if message is None:
                self._answers.put(("gone",))
                return
            if message[0] == "log":
                _, name, level, text, created = message
                logger = logging.getLogger(name)
                if logger.isEnabledFor(level):
                    record = logger.makeRecord(name, level, "(tracking worker)", 0, "%s", (text,), None)
                    record.created = created
                    logger.handle(record)
            else:
                self._answers.put(message)


def _failure(railfw_error: bool, text: str) -> Exception:
    if railfw_error:
        from railfw.app.tracking import StoreError

        return StoreError(text)
    return TrackingError(f"MLflow tracking failed in the tracking worker:\n{text}")


def _send(fd: int, message: tuple[Any, ...]) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    view = memoryview(_HEADER.pack(len(data)) + data)
    while view:
        view = view[os.write(fd, view):]


def _read_exact(fd: int, size: int) -> bytes | None:
    chunks, left = [], size
    while left:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            return None
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _receive(fd: int) -> tuple[Any, ...] | None:
    header = _read_exact(fd, _HEADER.size)
    if header is None:
        return None
    data = _read_exact(fd, _HEADER.unpack(header)[0])
    return None if data is None else pickle.loads(data)


class _Forward(logging.Handler):
    """Send log records to the main process (which applies its own levels and handlers)."""

    def __init__(self, reply: int) -> None:
        super().__init__(logging.INFO)
        self.reply = reply

    def emit(self, record: logging.LogRecord) -> None:
        with contextlib.suppress(OSError):
            _send(self.reply, ("log", record.name, record.levelno, record.getMessage(), record.created))


def _close_inherited(keep: tuple[int, ...]) -> None:  # pragma: no cover - child process
    """Close the descriptors forked from the main process (other helpers' pipes) but stdio and ``keep``:
    a pipe end held here would keep its reader from seeing the main process go."""
    try:
        fds = [int(name) for name in os.listdir("/proc/self/fd")]
    except OSError:
        fds = list(range(3, 256))
    for fd in fds:
        if fd > 2 and fd not in keep:
            with contextlib.suppress(OSError):
                os.close(fd)


def _serve(request: int, reply: int, sqlite_likely: bool) -> None:  # pragma: no cover - child process
    for sig in (signal.SIGINT, signal.SIGTERM):  # the main process says how the run ends
        signal.signal(sig, signal.SIG_IGN)
    status = 0
    try:
        _close_inherited(keep=(request, reply))
        devnull = os.open(os.devnull, os.O_RDWR)
        os.dup2(devnull, 0)
        os.dup2(devnull, 1)  # stdout is the main process's log; stderr stays for MLflow's own warnings
        railfw_log = logging.getLogger("railfw")
        railfw_log.handlers[:] = [_Forward(reply)]
        railfw_log.setLevel(logging.INFO)
        railfw_log.propagate = False
        logging.getLogger("alembic").setLevel(logging.WARNING)
        os.environ.setdefault("MLFLOW_LOGGING_LEVEL", "WARNING")  # no store-creation notices; warnings show
        from railfw.app import tracking

        tracking.import_mlflow(sqlite_likely)

        client = run_id = None
        while (message := _receive(request)) is not None:
            try:
                if message[0] == "open":
                    _, config, run_name, runs_dir, tags, env = message
                    os.environ.update(env)  # e.g. a server's credentials, set after the fork
                    client, run_id = tracking.open_run(config, run_name, runs_dir, tags, defer_signals=False)
                    _send(reply, ("opened", run_id))
                    continue
                _, end_status, error, metrics, artifacts, timestamp_ms, params = message
                if run_id is not None:
                    current, run_id = run_id, None  # a run ends once
                    try:
                        if end_status == "FINISHED":
                            tracking.log_results(client, current, metrics, [Path(a) for a in artifacts], timestamp_ms,
                                                 params)
                    except BaseException as exc:
                        try:
                            tracking.end_run(client, current, exc)  # never FINISHED without its results
                        except Exception as err:  # noqa: BLE001 - e.g. the same full disk: report the first error
                            log.debug("could not end run %s FAILED: %s", current, err)
                        raise
                    interrupted = end_status == "KILLED"
                    with tracking.fail_fast(client.tracking_uri) if interrupted else contextlib.nullcontext():
                        tracking.terminate(client, current, end_status, error)
                _send(reply, ("ended",))
                break  # nothing more to do: exit without waiting for the request pipe to close
            except BrokenPipeError:
                raise  # the main process is gone
            except RailfwError as exc:
                _send(reply, ("error", True, str(exc)))
            except Exception:  # noqa: BLE001 - reported to the main process, which raises it
                _send(reply, ("error", False, traceback.format_exc()))
    except BaseException:  # noqa: BLE001 - e.g. the main process gone (broken pipe)
        status = 1
    finally:
        os._exit(status)
