"""MLflow experiment tracking: with :mod:`railfw.app.compare`, the only module that imports mlflow (lazily).

Default store: an embedded sqlite database ``<runs_dir>/mlflow.db`` with artifacts under
``<runs_dir>/mlartifacts``; ``tracking.uri`` (or ``MLFLOW_TRACKING_URI``) selects a server
instead. Creating or migrating a sqlite store, and creating the experiment, happen under an
exclusive file lock (``<runs_dir>/.mlflow.lock``), so any number of processes may start on a fresh
store at once; a store left half-migrated is reported, never reused. A sweep gets a parent run;
every job is a child run tagged with its overrides. Runs carry the pid, process start time and
host of their process: a run found RUNNING whose process is gone is marked KILLED at the next
start. A run whose study raises is ended FAILED with the error as a tag, an interrupted one KILLED;
nothing is logged as a success unless the result was computed and saved. A single command-line
run does all of this in a forked helper (:mod:`railfw.app.tracking_worker`) while it computes.

A store that is not writable (a read-only file system or file, root included) is refused before
computing; a full disk under it becomes one :class:`StoreError` naming it, and a fresh store that
could not be created is removed, never left empty. What is recorded holds no credentials: params
are the configuration's recorded form (values from the environment as ``<env:X>``, no URI
user-info; :class:`railfw.config.resolve.ResolvedConfig`), and the run name, tags and log lines
are stripped of URI user-info (docs/operations.md, "Secrets").

A tracking server (``http(s)://``) is probed before it is used (:func:`probe_server`: one line
naming ``tracking.uri`` within seconds if it does not answer); MLflow's requests to it give up
within seconds (:data:`HTTP_DEFAULTS`), and a failure to reach it becomes one :class:`ServerError`;
an interrupt never waits for it (:func:`fail_fast`, :func:`end_interrupted`); processes that create
the same experiment at once all get it (:func:`ensure_experiment`). docs/tracking_server.md.
"""

from __future__ import annotations

import errno
import fcntl
import logging
import os
import socket
import sqlite3
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager, nullcontext
from pathlib import Path
from typing import Any

from railfw.app import mlflow_names
from railfw.app.locking import file_lock
from railfw.app.signals import interrupts_deferred
from railfw.config.resolve import ResolvedConfig, strip_userinfo
from railfw.errors import ConfigError, RailfwError

__all__ = [
    "StoreError", "resolve_uri", "import_mlflow", "check_store", "prepare_store", "open_run", "log_results",
    "outcome", "terminate", "end_run", "tracked_run", "start_sweep", "finish_sweep", "end_interrupted",
    "mark_stale_runs", "process_tags", "flatten", "run_params", "disk_full", "PARENT_RUN_ENV", "LOCK_FILE",
    "ServerError", "HTTP_DEFAULTS", "PROBE_TIMEOUT_S", "FAIL_FAST", "server_uri", "probe_server", "ensure_experiment",
    "fail_fast",
]

log = logging.getLogger(__name__)

#: environment variable carrying the sweep's parent run id to the jobs
PARENT_RUN_ENV = "RAILFW_MLFLOW_PARENT_RUN_ID"
#: lock file (in the runs directory) serialising store creation, migration and experiment creation
LOCK_FILE = ".mlflow.lock"
_MAX_PARAM_LENGTH = 500
#: runs opened by this process and not yet ended: run id -> tracking URI
_ACTIVE: dict[str, str] = {}


class StoreError(RailfwError):
    """The MLflow store cannot be used (damaged by an interrupted migration, or not writable)."""


class ServerError(StoreError):
    """The MLflow tracking server at ``tracking.uri`` does not answer, or stopped answering."""


#: MLflow's HTTP client settings railfw uses unless the environment sets them: MLflow's own (7 retries,
#: backoff factor 2, 120 s timeout) retry a server that is down for minutes; these give up within ~10 s
HTTP_DEFAULTS = {"MLFLOW_HTTP_REQUEST_MAX_RETRIES": "3", "MLFLOW_HTTP_REQUEST_BACKOFF_FACTOR": "1",
                 "MLFLOW_HTTP_REQUEST_TIMEOUT": "20"}
#: seconds the reachability probe of a tracking server (:func:`probe_server`) waits for an answer
PROBE_TIMEOUT_S = 5.0


def resolve_uri(tracking: Mapping[str, Any], runs_dir: str | Path) -> str:
    """Tracking URI: ``tracking.uri`` if set, else the sqlite store under ``runs_dir`` (absolute)."""
    uri = tracking.get("uri")
    if uri:
        return str(uri)
    return f"sqlite:///{Path(runs_dir).resolve() / 'mlflow.db'}"


def _artifact_root(uri: str, runs_dir: str | Path) -> str | None:
    if uri.startswith("sqlite:"):
        return (Path(runs_dir).resolve() / "mlartifacts").as_uri()
    return None  # a server decides where artifacts go


def import_mlflow(sqlite: bool = True) -> None:
    """Import what opening, logging and ending a run needs (about 2 s of CPU, most of a run's
    tracking cost); ``sqlite``: the embedded store's modules too. Errors are left to the real use."""
    try:
        from mlflow.entities import Metric, Param  # noqa: F401
        from mlflow.tracking import MlflowClient  # noqa: F401

        if sqlite:
            from mlflow.store.artifact.local_artifact_repo import LocalArtifactRepository  # noqa: F401
            from mlflow.store.tracking.sqlalchemy_store import SqlAlchemyStore  # noqa: F401
    except Exception:  # noqa: BLE001 - reported by the call that needs the module
        pass


def _client(uri: str) -> Any:
    # MLflow logs every SQLAlchemy error (a page of SQL) before raising it; railfw reports it in one line
    logging.getLogger("mlflow.store.db.utils").setLevel(logging.CRITICAL)
    if server_uri(uri):
        for name, value in HTTP_DEFAULTS.items():  # read by MLflow at every request
            os.environ.setdefault(name, value)
        # urllib3 logs a WARNING per retry; what failed is reported once, as a ServerError
        logging.getLogger("urllib3.connectionpool").setLevel(logging.ERROR)
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def server_uri(uri: str) -> bool:
    """``uri`` names a tracking server (``http://`` or ``https://``)."""
    return uri.partition(":")[0].lower() in ("http", "https")


def probe_server(uri: str, timeout: float = PROBE_TIMEOUT_S) -> None:
    """Raise :class:`ServerError` unless the tracking server at ``uri`` answers an HTTP request
    (``GET <uri>/health``) within ``timeout`` s. Any HTTP answer counts, an error status too (the
    real requests report those), and so does a TLS handshake the probe cannot verify (MLflow's own
    TLS settings decide); a refused or reset connection, a name that does not resolve or silence
    do not. Standard library only (no MLflow import): milliseconds when the server is up."""
    import http.client
    import ssl
    import urllib.error
    import urllib.request

    plain = strip_userinfo(uri).rstrip("/")  # the health endpoint needs no credentials
    try:
        with urllib.request.urlopen(f"{plain}/health", timeout=timeout):  # noqa: S310 - http(s) only
            return
    except urllib.error.HTTPError:
        return  # it answered
    except (urllib.error.URLError, OSError, http.client.HTTPException, ValueError) as exc:
        reason = getattr(exc, "reason", exc)
        if isinstance(reason, ssl.SSLError) or isinstance(exc, ssl.SSLError):
            return  # it answered the handshake
        raise _server_error(uri, _short_reason(reason, timeout), "does not answer") from None


def _short_reason(exc: BaseException | str, timeout: float | None = None) -> str:
    text = str(exc)
    if isinstance(exc, TimeoutError) or "timed out" in text.lower():
        return f"no answer within {timeout:g} s" if timeout else "timed out"
    if isinstance(exc, ConnectionRefusedError) or "Connection refused" in text:
        return "connection refused"
    if isinstance(exc, socket.gaierror) or "Name or service not known" in text or "not resolve" in text:
        return "the host name does not resolve"
    return f"{type(exc).__name__}: {text}"[:300] if not isinstance(exc, str) else text[:300]


def _server_error(uri: str, reason: str, what: str = "stopped answering") -> ServerError:
    return ServerError(f"tracking.uri={strip_userinfo(uri)}: the MLflow tracking server {what} ({reason}); start "
                       "it or point tracking.uri at a running one (docs/tracking_server.md), or set "
                       "tracking.enabled=false")


def _unreachable(exc: BaseException) -> str | None:
    """Why ``exc`` (or an error it was raised from) says the tracking server could not be reached or
    kept failing (connection refused or reset, a timeout, HTTP 5xx after MLflow's retries), else None."""
    try:
        import requests
    except ImportError:  # pragma: no cover - a dependency of MLflow
        return None
    for err in error_chain(exc):
        if isinstance(err, requests.exceptions.Timeout):
            return f"no answer within {os.environ.get('MLFLOW_HTTP_REQUEST_TIMEOUT', '120')} s"
        if isinstance(err, requests.exceptions.RetryError):
            return f"it kept failing: {str(err)[-200:]}"
        if isinstance(err, requests.exceptions.ConnectionError):
            return _short_reason(err)
        if isinstance(err, ConnectionError | TimeoutError):
            return _short_reason(err)
    return None


def error_chain(exc: BaseException) -> Iterator[BaseException]:
    """``exc`` and every error it was raised from or during (``__cause__``, ``__context__``, and a
    SQLAlchemy wrapper's ``orig``), each once."""
    seen: set[int] = set()
    todo: list[BaseException | None] = [exc]
    while todo:
        err = todo.pop()
        if err is None or id(err) in seen:
            continue
        seen.add(id(err))
        yield err
        todo += [err.__cause__, err.__context__, getattr(err, "orig", None)]


def _sqlite_path(uri: str) -> Path | None:
    return Path(uri[len("sqlite:///"):]) if uri.startswith("sqlite:///") else None


def _leftover_tables(db: Path) -> list[str]:
    """Names of ``_alembic_tmp_*`` tables: traces of a migration that was interrupted."""
    if not db.exists():
        return []
    try:
        with sqlite3.connect(f"{db.as_uri()}?mode=ro", uri=True, timeout=30) as con:
            rows = con.execute("SELECT name FROM sqlite_master WHERE type='table' AND name LIKE '\\_alembic\\_tmp\\_%' "
                               "ESCAPE '\\'").fetchall()
    except sqlite3.DatabaseError as exc:
        raise _damaged(db, f"not readable as sqlite: {exc}") from None
    return [name for (name,) in rows]


def _damaged(db: Path, detail: str) -> StoreError:
    return StoreError(f"the MLflow store {db} is damaged ({detail}); move it aside "
                      f"(mv {db} {db}.broken, with {db.parent / 'mlartifacts'} if you keep neither) and run again "
                      "to start a fresh store")


def _store_dir(runs_dir: str | Path) -> Path:
    """The runs directory (created if missing), absolute; ConfigError if it is not writable."""
    directory = Path(runs_dir).resolve()
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError("paths.runs_dir", str(directory), f"cannot be created ({exc.strerror or exc}); "
                          "the MLflow store lives there") from None
    if not os.access(directory, os.W_OK):  # MLflow would retry for ~100 s before failing
        raise ConfigError("paths.runs_dir", str(directory), "is not writable; the MLflow store lives there")
    return directory


def _check_writable(db: Path) -> None:
    """StoreError if the store file ``db`` exists and cannot be opened for writing (a read-only
    file system or bind mount, an immutable file: root too), or its artifact folder is not writable.
    Opening touches nothing; without this check MLflow fails only at its first write, with a
    page of SQLAlchemy text."""
    try:
        fd = os.open(db, os.O_RDWR | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        pass
    except OSError as exc:
        raise StoreError(f"the MLflow store {db} is not writable ({exc.strerror or exc}); make it writable, or "
                         "set tracking.enabled=false or paths.runs_dir elsewhere") from None
    else:
        os.close(fd)
    artifacts = db.parent / "mlartifacts"
    if artifacts.is_dir() and not os.access(artifacts, os.W_OK):
        raise StoreError(f"the MLflow artifact folder {artifacts} is not writable; make it writable, or set "
                         "tracking.enabled=false or paths.runs_dir elsewhere")


def disk_full(exc: BaseException) -> bool:
    """``exc`` (or an error it was raised from) says the file system is full: an OSError ENOSPC or
    EDQUOT, or sqlite's "database or disk is full" (also as SQLAlchemy's wrapper of it)."""
    for err in error_chain(exc):
        if isinstance(err, OSError) and err.errno in (errno.ENOSPC, errno.EDQUOT):
            return True
        if "database or disk is full" in str(err) or "No space left on device" in str(err):
            return True
    return False


def _full(where: Path) -> StoreError:
    return StoreError(f"no space left on device writing the MLflow store {where} (the file system is full; "
                      "free some space, or set tracking.enabled=false)")


@contextmanager
def _store_writes(uri: str) -> Iterator[None]:
    """A full file system under the sqlite store becomes one StoreError naming it; a tracking server
    that could not be reached or kept failing, one :class:`ServerError` naming ``tracking.uri``."""
    try:
        yield
    except RailfwError:
        raise
    except Exception as exc:
        db = _sqlite_path(uri)
        if db is not None and disk_full(exc):
            raise _full(db) from exc
        if server_uri(uri) and (reason := _unreachable(exc)) is not None:
            raise _server_error(uri, reason) from exc
        raise


def check_store(uri: str, runs_dir: str | Path) -> None:
    """The quick checks of :func:`prepare_store`, without importing MLflow (milliseconds).

    For a sqlite store: the runs directory is writable, and the file is sqlite without the
    ``_alembic_tmp_*`` traces of an interrupted migration. The file is read only while the store
    lock is free: a process migrating the store right now holds it (its temporary tables are no
    damage), and :func:`prepare_store` checks again under the lock anyway. For a tracking server:
    it answers (:func:`probe_server`, within :data:`PROBE_TIMEOUT_S`).
    """
    db = _sqlite_path(uri)
    if db is None:
        if server_uri(uri):
            probe_server(uri)
        return
    directory = _store_dir(runs_dir)
    _check_writable(db)
    try:
        fd = os.open(directory / LOCK_FILE, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise StoreError(f"cannot create the store lock {directory / LOCK_FILE}: {exc.strerror or exc}") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return
        if leftovers := _leftover_tables(db):
            raise _damaged(db, f"an interrupted schema migration left {', '.join(leftovers)}")
    finally:
        os.close(fd)  # releases the lock


def prepare_store(uri: str, experiment: str, runs_dir: str | Path, defer_signals: bool = True) -> str:
    """Create or migrate the store, make sure ``experiment`` exists, mark stale runs; return its id.

    For a sqlite store all of it happens under the file lock ``<runs_dir>/.mlflow.lock``, with
    SIGINT/SIGTERM held back until it is done (an interrupted migration would damage the store);
    ``defer_signals=False`` for a process that ignores them anyway (the tracking worker). A
    tracking server is probed first (:func:`probe_server`: one line within seconds if it does not
    answer), and an interrupt takes effect at once; the experiment is made as
    :func:`ensure_experiment` makes it, so processes starting together all get the same one.
    """
    db = _sqlite_path(uri)
    lock: Any = nullcontext()
    if db is not None:
        lock = file_lock(_store_dir(runs_dir) / LOCK_FILE)
    elif server_uri(uri):
        probe_server(uri)
    deferred = defer_signals and db is not None  # the server migrates its own database
    with interrupts_deferred() if deferred else nullcontext(), lock:
        fresh = db is not None and (not db.exists() or db.stat().st_size == 0)  # made now, under the lock
        try:
            if db is not None:
                _check_writable(db)
                if leftovers := _leftover_tables(db):
                    raise _damaged(db, f"an interrupted schema migration left {', '.join(leftovers)}")
            try:
                client = _client(uri)
                found = client.get_experiment_by_name(experiment)  # creates or migrates the store
            except Exception as exc:
                if db is None:
                    reason = _unreachable(exc) if server_uri(uri) else None
                    if reason is None:
                        raise
                    raise _server_error(uri, reason) from exc
                if disk_full(exc):
                    raise _full(db) from exc
                raise _damaged(db, f"opening or migrating it failed: {type(exc).__name__}: {exc}"[:800]) from exc
            with _store_writes(uri):
                if found is not None:
                    experiment_id = found.experiment_id
                else:
                    experiment_id = ensure_experiment(client, experiment, _artifact_root(uri, runs_dir),
                                                      mlflow_names.EXPERIMENT_TAGS)
                mark_stale_runs(client, experiment_id)
        except BaseException:
            if fresh:  # a store this call began and could not finish holds nothing: no empty or half-made file
                _remove_store(db)
            raise
    return experiment_id


def ensure_experiment(client: Any, name: str, artifact_location: str | None = None,
                      tags: Mapping[str, str] | None = None) -> str:
    """The id of the experiment ``name``, created if missing. Processes that create it at the same
    moment on a server (or a shared database) all get it: the loser's ``RESOURCE_ALREADY_EXISTS``
    (or a database's unique-constraint error) is answered by taking the experiment the winner made."""
    found = client.get_experiment_by_name(name)
    if found is not None:
        return found.experiment_id
    try:
        return client.create_experiment(name, artifact_location=artifact_location, tags=dict(tags or {}) or None)
    except Exception:
        found = client.get_experiment_by_name(name)  # made meanwhile by another process
        if found is None:
            raise
        log.debug("experiment %s was created by another process at the same moment", name)
        return found.experiment_id


def _remove_store(db: Path) -> None:
    for path in (db, db.with_name(db.name + "-journal"), db.with_name(db.name + "-wal"),
                 db.with_name(db.name + "-shm")):
        try:
            path.unlink(missing_ok=True)
        except OSError as exc:
            log.debug("could not remove %s: %s", path, exc)


def _process_start(pid: int) -> str:
    """Start time of process ``pid`` in clock ticks since boot (Linux ``/proc``), '' if unknown."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return ""
    return stat.rpartition(")")[2].split()[19]


def process_tags() -> dict[str, str]:
    """Tags identifying this process: ``railfw.pid``, ``railfw.pid_start``, ``railfw.host``."""
    pid = os.getpid()
    return {"railfw.pid": str(pid), "railfw.pid_start": _process_start(pid), "railfw.host": socket.gethostname()}


def _process_gone(tags: Mapping[str, str]) -> bool:
    try:
        pid = int(tags["railfw.pid"])
    except (KeyError, ValueError):
        return False  # not a railfw run with process tags: leave it alone
    if tags.get("railfw.host") != socket.gethostname():
        return False  # another machine's run: its process cannot be checked from here
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        pass  # exists, another user's
    started = tags.get("railfw.pid_start")
    return bool(started) and _process_start(pid) not in ("", started)  # pid reused by another process


def mark_stale_runs(client: Any, experiment_id: str) -> list[str]:
    """End KILLED (tag ``railfw.stale``) every RUNNING run of this host whose process is gone."""
    stale = []
    runs = client.search_runs([experiment_id], filter_string="attributes.status = 'RUNNING'", max_results=5000)
    for run in runs:
        if _process_gone(run.data.tags):
            note = f"process {run.data.tags['railfw.pid']} on {run.data.tags['railfw.host']} ended without closing it"
            client.set_tag(run.info.run_id, "railfw.stale", note)
            client.set_terminated(run.info.run_id, status="KILLED")
            stale.append(run.info.run_id)
    if stale:
        log.warning("marked %d stale run(s) KILLED: %s", len(stale), ", ".join(stale))
    return stale


def flatten(config: Mapping[str, Any], prefix: str = "") -> dict[str, str]:
    """Dotted keys -> string values, e.g. {"track.pad.stiffness": "68800000.0"}."""
    flat: dict[str, str] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, prefix=f"{name}."))
        else:
            flat[name] = str(value)[:_MAX_PARAM_LENGTH]
    return flat


def open_run(
    config: Mapping[str, Any], run_name: str, runs_dir: str | Path, tags: Mapping[str, str] | None = None,
    defer_signals: bool = True,
) -> tuple[Any, str]:
    """Prepare the store and open a run with its tags and params; return ``(client, run_id)``.

    Tags: ``railfw.study``, this process's (:func:`process_tags`), then ``tags`` (which may
    replace them: the command line's tracking worker passes its parent's), and the sweep's parent
    run from :data:`PARENT_RUN_ENV`. Params: the flattened config without ``hydra`` and ``paths``.
    If logging the params fails the run is ended FAILED and the error raised.
    """
    tracking = config.get("tracking", {})
    uri = resolve_uri(tracking, runs_dir)
    experiment = strip_userinfo(str(tracking.get("experiment", "railfw")))
    experiment_id = prepare_store(uri, experiment, runs_dir, defer_signals)
    parent = os.environ.get(PARENT_RUN_ENV)
    run_tags = {"railfw.study": str(config.get("study", {}).get("name")), **process_tags(), **(tags or {})}
    run_tags = {key: strip_userinfo(str(value)) for key, value in run_tags.items()}
    if parent:
        run_tags["mlflow.parentRunId"] = parent
    run_name = strip_userinfo(run_name)
    client = _client(uri)
    with _store_writes(uri):
        run_id = client.create_run(experiment_id, run_name=run_name, tags=run_tags).info.run_id
    _ACTIVE[run_id] = uri
    try:
        from mlflow.entities import Param

        items = [Param(k, v) for k, v in run_params(config).items()]
        with _store_writes(uri):
            for start in range(0, len(items), 100):  # MLflow's batch limit
                client.log_batch(run_id, params=items[start : start + 100])
    except BaseException as exc:
        try:
            end_run(client, run_id, exc)
        except Exception as err:  # noqa: BLE001 - e.g. the same full disk: the first error is the one to report
            log.debug("could not end run %s: %s", run_id, err)
        raise
    log.info("MLflow run %s (%s) in %s", run_id, run_name, strip_userinfo(uri))
    return client, run_id


def run_params(config: Mapping[str, Any]) -> dict[str, str]:
    """The MLflow params of a run of ``config``: its recorded form (values from the environment as
    ``<env:X>``, no user-info in URIs; :class:`railfw.config.resolve.ResolvedConfig`) flattened,
    without ``hydra`` and ``paths``."""
    record = config.recorded() if isinstance(config, ResolvedConfig) else config
    record = {k: v for k, v in record.items() if k not in ("hydra", "paths")}
    return {key: strip_userinfo(value) for key, value in flatten(record).items()}


def log_results(client: Any, run_id: str, metrics: Mapping[str, float], artifacts: list[Path],
                timestamp_ms: int | None = None, params: Mapping[str, str] | None = None) -> None:
    """Log ``metrics`` (step 0, at ``timestamp_ms``, default now; a ``(name, step)`` key: a point of
    a history, :func:`railfw.app.mlflow_names.metric_points`), the run's found ``params``
    (e.g. a calibration's fitted values) and copy ``artifacts`` into the run."""
    from mlflow.entities import Metric, Param

    now = int(time.time() * 1000) if timestamp_ms is None else timestamp_ms
    batch = [Metric(k, v, now, step) for k, v, step in mlflow_names.metric_points(metrics)]  # histories too
    found = [Param(k, str(v)) for k, v in (params or {}).items()]
    uri = _ACTIVE.get(run_id, "")
    with _store_writes(uri):
        for start in range(0, len(batch), 500):
            client.log_batch(run_id, metrics=batch[start : start + 500])
        for start in range(0, len(found), 100):
            client.log_batch(run_id, params=found[start : start + 100])
    for path in artifacts:
        try:
            with _store_writes(uri):
                client.log_artifact(run_id, str(path))
        except OSError as exc:
            if disk_full(exc):
                raise StoreError(f"no space left on device copying {path} into the run's artifacts (the file "
                                 "system is full; free some space, or set tracking.enabled=false)") from exc
            raise


def outcome(exc: BaseException | None) -> tuple[str, str | None]:
    """The end status of a run whose body raised ``exc`` and its ``railfw.error`` tag: FINISHED
    (no tag) if None, KILLED (``interrupted``) for a KeyboardInterrupt, else FAILED with the
    error's type and message."""
    if exc is None:
        return "FINISHED", None
    if isinstance(exc, KeyboardInterrupt):
        return "KILLED", "interrupted"
    return "FAILED", f"{type(exc).__name__}: {exc}"[:5000]


def terminate(client: Any, run_id: str, status: str, error: str | None = None) -> None:
    """End a run with ``status``, tagging ``railfw.error`` first if given."""
    uri = _ACTIVE.pop(run_id, "")
    with _store_writes(uri):
        if error is not None:
            client.set_tag(run_id, "railfw.error", error)
        client.set_terminated(run_id, status=status)


def end_run(client: Any, run_id: str, exc: BaseException | None) -> None:
    """End a run as its body ended: see :func:`outcome`."""
    terminate(client, run_id, *outcome(exc))


@contextmanager
def tracked_run(
    config: Mapping[str, Any], run_name: str, runs_dir: str | Path, tags: Mapping[str, str] | None = None
) -> Iterator[Any]:
    """An MLflow run around a study: params first; FAILED with the error if the body raises, KILLED if interrupted.

    Yields an object with ``log(metrics, artifacts)``; only the caller's successful completion
    marks the run FINISHED.
    """
    client, run_id = open_run(config, run_name, runs_dir, tags)
    try:
        yield _Recorder(client, run_id)
    except BaseException as exc:
        uri = _ACTIVE.get(run_id, "")
        if isinstance(exc, ServerError):  # the server is gone: the run stays RUNNING (the sweep's end, or the
            _ACTIVE.pop(run_id, None)     # next start's stale-run check, ends it); no second round of retries
            raise
        if isinstance(exc, KeyboardInterrupt) and server_uri(uri):
            raise  # end_interrupted ends it KILLED, after one quick probe of the server
        try:
            end_run(client, run_id, exc)
        except Exception as err:  # noqa: BLE001 - e.g. a full disk too: the body's error is the one to report
            log.debug("could not end run %s: %s", run_id, err)
            _ACTIVE.pop(run_id, None)  # left RUNNING: the next start marks it stale
        raise
    end_run(client, run_id, None)


#: MLflow's HTTP settings while an interrupted process ends its runs: one try, a short timeout
FAIL_FAST = {"MLFLOW_HTTP_REQUEST_MAX_RETRIES": "0", "MLFLOW_HTTP_REQUEST_TIMEOUT": "3"}


@contextmanager
def fail_fast(uri: str) -> Iterator[None]:
    """MLflow's requests to the server ``uri`` fail fast inside the block (:data:`FAIL_FAST`)."""
    if not server_uri(uri):
        yield
        return
    saved = {name: os.environ.get(name) for name in FAIL_FAST}
    os.environ.update(FAIL_FAST)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


class _Recorder:
    def __init__(self, client: Any, run_id: str) -> None:
        self.client = client
        self.run_id = run_id

    def log(self, metrics: Mapping[str, float], artifacts: list[Path], params: Mapping[str, str] | None = None) -> None:
        log_results(self.client, self.run_id, metrics, artifacts, params=params)


def start_sweep(config: Any) -> tuple[str, str] | None:
    """Prepare the store and open the sweep's parent run; its id goes to the jobs via the environment."""
    from omegaconf import OmegaConf

    tracking = OmegaConf.to_container(config.tracking, resolve=True) if "tracking" in config else {}
    if not tracking.get("enabled", True):
        return None
    runs_dir = OmegaConf.select(config, "paths.runs_dir", default="runs")
    uri = resolve_uri(tracking, runs_dir)
    experiment_id = prepare_store(uri, strip_userinfo(str(tracking.get("experiment", "railfw"))), runs_dir)
    overrides = strip_userinfo(" ".join(OmegaConf.select(config, "hydra.overrides.task", default=[]) or []))
    tags = {"railfw.parallel.sweep": overrides, **process_tags()}
    with _store_writes(uri):
        run = _client(uri).create_run(experiment_id, run_name="sweep", tags=tags)
    _ACTIVE[run.info.run_id] = uri
    os.environ[PARENT_RUN_ENV] = run.info.run_id
    return uri, run.info.run_id


def _children(client: Any, run_id: str) -> list[Any]:
    experiment_id = client.get_run(run_id).info.experiment_id
    return client.search_runs([experiment_id], filter_string=f"tags.mlflow.parentRunId = '{run_id}'",
                              max_results=50_000)


def finish_sweep(uri: str, run_id: str, failed: list[str]) -> None:
    """Close the parent run: FAILED (failures as the tag ``railfw.error``) if any job failed. A job run
    still RUNNING (every job has returned by now: its process died, or lost the server) ends FAILED.
    A server that does not answer is found out at once (:func:`probe_server`: :class:`ServerError`)."""
    _ACTIVE.pop(run_id, None)
    os.environ.pop(PARENT_RUN_ENV, None)
    if server_uri(uri):
        probe_server(uri)
    client = _client(uri)
    with _store_writes(uri):
        for child in _children(client, run_id):
            if child.info.status == "RUNNING":
                client.set_tag(child.info.run_id, "railfw.error", "its job ended without closing the run")
                client.set_terminated(child.info.run_id, status="FAILED")
        if failed:
            client.set_tag(run_id, "railfw.error", f"{len(failed)} job(s) failed: {'; '.join(failed)}"[:5000])
        client.set_terminated(run_id, status="FAILED" if failed else "FINISHED")


def end_interrupted() -> None:
    """After SIGINT/SIGTERM: end this process's open runs, and their RUNNING child runs, KILLED.

    On a tracking server this takes seconds at most, whatever the server does: one quick probe
    (a server that does not answer leaves the runs RUNNING, for the stale-run check of the next
    start: :class:`ServerError`), then one try per request with a short timeout (:data:`FAIL_FAST`)."""
    for run_id, uri in list(_ACTIVE.items()):
        if server_uri(uri):
            try:
                probe_server(uri, timeout=2.0)
            except ServerError:
                _ACTIVE.clear()
                raise
        with fail_fast(uri), _store_writes(uri):
            client = _client(uri)
            for child in _children(client, run_id):
                if child.info.status == "RUNNING":
                    client.set_tag(child.info.run_id, "railfw.error", "interrupted")
                    client.set_terminated(child.info.run_id, status="KILLED")
            end_run(client, run_id, KeyboardInterrupt())


def finished_runs(uri: str, experiment: str) -> list[dict[str, Any]]:
    """Params and metrics of the FINISHED runs of ``experiment`` (newest first): ``{"params", "metrics", "run_id",
    "start_time"}`` per run; an unknown experiment gives []."""
    client = _client(uri)
    found = client.get_experiment_by_name(experiment)
    if found is None:
        return []
    runs = client.search_runs([found.experiment_id], filter_string="attributes.status = 'FINISHED'",
                              max_results=50_000, order_by=["attributes.start_time DESC"])
    return [{"params": dict(r.data.params), "metrics": dict(r.data.metrics), "run_id": r.info.run_id,
             "start_time": r.info.start_time} for r in runs]
