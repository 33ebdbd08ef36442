"""MLflow experiment tracking: the only module that imports mlflow.

Default store: an embedded sqlite database ``<runs_dir>/mlflow.db`` with artifacts under
``<runs_dir>/mlartifacts``; ``tracking.uri`` (or ``MLFLOW_TRACKING_URI``) selects a server
instead. A fresh sqlite store is created and migrated once, by the process that starts a run or a
sweep, before any worker touches it (two processes creating one store at the same moment fail).
A sweep gets a parent run; every job is a child run tagged with its overrides. A run whose study
raises is ended with status FAILED and the error as a tag; nothing is logged as a success unless
the result was computed and saved.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from railfw.errors import ConfigError

__all__ = [
    "resolve_uri", "prepare_store", "tracked_run", "start_sweep", "finish_sweep", "flatten", "PARENT_RUN_ENV",
]

log = logging.getLogger(__name__)

#: run names of failed jobs of the sweeps finished in this process (the CLI exits non-zero)
SWEEP_FAILURES: list[str] = []
#: environment variable carrying the sweep's parent run id to the jobs
PARENT_RUN_ENV = "RAILFW_MLFLOW_PARENT_RUN_ID"
_MAX_PARAM_LENGTH = 500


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


def prepare_store(uri: str, experiment: str, runs_dir: str | Path) -> str:
    """Create or migrate the store once and make sure ``experiment`` exists; return its id."""
    import mlflow
    from mlflow.tracking import MlflowClient

    if uri.startswith("sqlite:"):
        directory = Path(runs_dir).resolve()
        directory.mkdir(parents=True, exist_ok=True)
        if not os.access(directory, os.W_OK):  # MLflow would retry for ~100 s before failing
            raise ConfigError("paths.runs_dir", str(directory), "is not writable; the MLflow store lives there")
    mlflow.set_tracking_uri(uri)
    client = MlflowClient(tracking_uri=uri)
    found = client.get_experiment_by_name(experiment)
    if found is not None:
        return found.experiment_id
    try:
        return client.create_experiment(experiment, artifact_location=_artifact_root(uri, runs_dir))
    except Exception:  # created concurrently by another process
        found = client.get_experiment_by_name(experiment)
        if found is None:
            raise
        return found.experiment_id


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


@contextmanager
def tracked_run(
    config: Mapping[str, Any], run_name: str, runs_dir: str | Path, tags: Mapping[str, str] | None = None
) -> Iterator[Any]:
    """An MLflow run around a study: params first, FAILED with the error if the body raises.

    Yields an object with ``log(metrics, artifacts)``; only the caller's successful completion
    marks the run FINISHED.
    """
    import mlflow

    tracking = config.get("tracking", {})
    uri = resolve_uri(tracking, runs_dir)
    experiment_id = prepare_store(uri, str(tracking.get("experiment", "railfw")), runs_dir)
    parent = os.environ.get(PARENT_RUN_ENV)
    run_tags = {"railfw.study": str(config.get("study", {}).get("name")), **(tags or {})}
    if parent:
        run_tags["mlflow.parentRunId"] = parent
    client = mlflow.tracking.MlflowClient(tracking_uri=uri)
    run = client.create_run(experiment_id, run_name=run_name, tags=run_tags)
    run_id = run.info.run_id
    params = flatten({k: v for k, v in config.items() if k not in ("hydra", "paths")})
    from mlflow.entities import Param

    items = [Param(k, v) for k, v in params.items()]
    for start in range(0, len(items), 100):  # MLflow's batch limit
        client.log_batch(run_id, params=items[start : start + 100])
    log.info("MLflow run %s (%s) in %s", run_id, run_name, uri)
    recorder = _Recorder(client, run_id)
    try:
        yield recorder
    except BaseException as exc:
        client.set_tag(run_id, "railfw.error", f"{type(exc).__name__}: {exc}"[:5000])
        client.set_terminated(run_id, status="FAILED")
        raise
    client.set_terminated(run_id, status="FINISHED")


class _Recorder:
    def __init__(self, client: Any, run_id: str) -> None:
        self.client = client
        self.run_id = run_id

    def log(self, metrics: Mapping[str, float], artifacts: list[Path]) -> None:
        import time

        from mlflow.entities import Metric

        now = int(time.time() * 1000)
        batch = [Metric(k, float(v), now, 0) for k, v in metrics.items()]
        for start in range(0, len(batch), 500):
            self.client.log_batch(self.run_id, metrics=batch[start : start + 500])
        for path in artifacts:
            self.client.log_artifact(self.run_id, str(path))


def start_sweep(config: Any) -> tuple[str, str] | None:
    """Prepare the store and open the sweep's parent run; its id goes to the jobs via the environment."""
    from omegaconf import OmegaConf

    tracking = OmegaConf.to_container(config.tracking, resolve=True) if "tracking" in config else {}
    if not tracking.get("enabled", True):
        return None
    runs_dir = OmegaConf.select(config, "paths.runs_dir", default="runs")
    uri = resolve_uri(tracking, runs_dir)
    experiment_id = prepare_store(uri, str(tracking.get("experiment", "railfw")), runs_dir)
    from mlflow.tracking import MlflowClient

    overrides = " ".join(OmegaConf.select(config, "hydra.overrides.task", default=[]) or [])
    run = MlflowClient(tracking_uri=uri).create_run(experiment_id, run_name="sweep", tags={"railfw.sweep": overrides})
    os.environ[PARENT_RUN_ENV] = run.info.run_id
    return uri, run.info.run_id


def finish_sweep(uri: str, run_id: str) -> None:
    """Close the parent run: FAILED if any job failed (recorded in :data:`SWEEP_FAILURES`)."""
    from mlflow.tracking import MlflowClient

    client = MlflowClient(tracking_uri=uri)
    children = client.search_runs(
        [client.get_run(run_id).info.experiment_id], filter_string=f"tags.mlflow.parentRunId = '{run_id}'"
    )
    failed = [child.info.run_name for child in children if child.info.status != "FINISHED"]
    client.set_terminated(run_id, status="FAILED" if failed else "FINISHED")
    os.environ.pop(PARENT_RUN_ENV, None)
    SWEEP_FAILURES.extend(failed)
    if failed:
        log.error("%d of %d sweep jobs failed: %s", len(failed), len(children), ", ".join(failed))
