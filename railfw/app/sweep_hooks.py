"""What a sweep adds to its MLflow parent run, called by :class:`railfw.app.hydra_callbacks.SweepCallback`.

Before the parent run opens, ``tracking.experiment: auto`` is settled (:func:`before_start`) and
passed to the jobs (:data:`railfw.app.run_naming.SWEEP_EXPERIMENT_ENV`); once it is open, the swept
keys become its params (:func:`after_start`: ``track.pad.stiffness`` = ``1e8,3e8``); at the end the
comparison of its finished jobs (:func:`railfw.app.compare.compare`) goes into its artifacts and the
sweep folder, and where it was logged is printed (:func:`at_end`). None of them fails a sweep: a
failure is one warning line.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

from railfw.app import run_naming

__all__ = ["before_start", "after_start", "at_end"]

log = logging.getLogger("railfw")


def before_start(config: Any) -> None:
    """Settle the sweep's experiment in ``config`` and hand it to the jobs through the environment."""
    for name in (run_naming.SWEEP_EXPERIMENT_ENV, run_naming.SWEPT_KEYS_ENV):
        os.environ.pop(name, None)
    try:
        keys = _swept(config)
        if keys:
            os.environ[run_naming.SWEPT_KEYS_ENV] = ",".join(k.lstrip("+~") for k in keys)
    except Exception as exc:  # noqa: BLE001 - the jobs' run names then show all their overrides
        log.warning("could not read the sweep's keys: %s: %s", type(exc).__name__, exc)
    try:
        from omegaconf import OmegaConf

        choices = OmegaConf.select(config, "hydra.runtime.choices", default=None)
        run_naming.settle_experiment(config, choices)
        name = OmegaConf.select(config, "tracking.experiment", default=None)
        if name:
            os.environ[run_naming.SWEEP_EXPERIMENT_ENV] = str(name)
    except Exception as exc:  # noqa: BLE001 - the jobs then choose their own experiment
        log.warning("could not choose the sweep's MLflow experiment: %s: %s", type(exc).__name__, exc)


def after_start(config: Any, sweep: tuple[str, str] | None) -> None:
    """Log the swept keys (:func:`railfw.app.run_naming.swept_keys`) as params of the parent run."""
    if sweep is None:
        return
    try:
        from railfw.app.compare import client

        keys = _swept(config)
        mlflow = client(sweep[0])
        for key, value in keys.items():
            mlflow.log_param(sweep[1], key, str(value)[:500])
    except Exception as exc:  # noqa: BLE001
        log.warning("could not log the swept keys to the sweep's MLflow run: %s: %s", type(exc).__name__, exc)


def _swept(config: Any) -> dict[str, str]:
    from omegaconf import OmegaConf

    task = OmegaConf.to_container(config.hydra.overrides.task, resolve=False) or []
    params = OmegaConf.select(config, "hydra.sweeper.params", default=None)
    params = OmegaConf.to_container(params, resolve=False) if params is not None else {}
    return run_naming.swept_keys([str(t) for t in task], params)


def at_end(sweep: tuple[str, str] | None, sweep_dir: Path | None) -> None:
    """Compare the finished jobs into the parent run and ``sweep_dir``; print where it went."""
    for name in (run_naming.SWEEP_EXPERIMENT_ENV, run_naming.SWEPT_KEYS_ENV):
        os.environ.pop(name, None)
    if sweep is None:
        return
    uri, run_id = sweep
    try:
        from railfw.app.compare import compare

        done = compare([run_id], uri, out_dir=sweep_dir if sweep_dir is not None else ".")
        log.info("sweep comparison of %d runs (%s): %s, %s", len(done.runs), done.variable, done.png, done.csv)
    except Exception as exc:  # noqa: BLE001 - a failed comparison never fails the sweep
        log.warning("could not compare the sweep's runs: %s: %s", type(exc).__name__, exc)
    try:
        from railfw.app.compare import client
        from railfw.app.mlflow_names import where_logged

        mlflow = client(uri)
        ident = mlflow.get_run(run_id).info.experiment_id
        log.info("%s", where_logged(uri, mlflow.get_experiment(ident).name, "sweep", what="sweep run", ident=ident,
                                    run_id=run_id))
    except Exception as exc:  # noqa: BLE001 - the comparison's warning, or closing the run, says what is wrong
        log.debug("could not read the sweep's MLflow run back: %s: %s", type(exc).__name__, exc)
