"""Hydra callbacks (configured in ``conf/config.yaml`` under ``hydra.callbacks``)."""

from __future__ import annotations

import logging
import shutil
import sys
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback

from railfw.app import sweep_hooks
from railfw.errors import RailfwError

__all__ = ["SweepCallback"]

log = logging.getLogger("railfw")


class SweepCallback(Callback):
    """Per multirun: an MLflow parent run (store prepared before any job starts) and failure accounting.

    Failures come from the jobs' status files (:mod:`railfw.app.jobstatus`), with or without tracking,
    and land in :data:`railfw.app.jobstatus.SWEEP_FAILURES` for the CLI's exit status. The submitit
    plugin's launchers run as railfw's subclasses (:mod:`railfw.app.submitit_launcher`).
    """

    def __init__(self) -> None:
        self._sweep: tuple[str, str] | None = None
        self._sweep_dir: Path | None = None

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        from railfw.app.jobstatus import SWEEP_FAILURES
        from railfw.app.tracking import start_sweep

        self._sweep_dir = Path(str(config.hydra.sweep.dir))
        _railfw_launcher(config)
        sweep_hooks.before_start(config)  # tracking.experiment: auto -> the preset or study, for the jobs too
        try:
            self._sweep = start_sweep(config)
            sweep_hooks.after_start(config, self._sweep)  # the swept keys as params; never raises
        except RailfwError as exc:  # a damaged or unwritable store, a server that does not answer: stop now
            print(f"railfw: error: {exc}", file=sys.stderr)
            raise SystemExit(2) from None
        except Exception as exc:  # any other tracking failure: jobs go on, the sweep counts as failed
            log.error("could not open the sweep's MLflow run: %s: %s", type(exc).__name__, exc)
            SWEEP_FAILURES.append(f"sweep parent run: {type(exc).__name__}: {exc}")

    def on_multirun_end(self, config: Any, **kwargs: Any) -> None:
        from railfw.app.jobstatus import SWEEP_FAILURES, failed_jobs

        failed = failed_jobs(self._sweep_dir) if self._sweep_dir is not None else []
        SWEEP_FAILURES.extend(failed)
        if failed:
            log.error("%d sweep job(s) failed: %s", len(failed), "; ".join(failed))
        if self._sweep is not None and self._sweep[0].startswith(("http://", "https://")):
            from railfw.app.tracking import StoreError, probe_server

            try:  # a server gone during the sweep: neither compare nor close against it (each would wait)
                probe_server(self._sweep[0], timeout=2.0)
            except StoreError as exc:
                log.error("could not close the sweep's MLflow run: %s", exc)
                SWEEP_FAILURES.append(f"sweep parent run: {exc}")
                self._sweep = None
        sweep_hooks.at_end(self._sweep, self._sweep_dir)  # the comparison figure; never raises
        if self._sweep is not None:
            from railfw.app.tracking import finish_sweep

            uri, run_id = self._sweep
            self._sweep = None
            try:
                finish_sweep(uri, run_id, failed)
            except Exception as exc:
                log.error("could not close the sweep's MLflow run %s: %s: %s", run_id, type(exc).__name__, exc)
                SWEEP_FAILURES.append(f"sweep parent run: {type(exc).__name__}: {exc}")


def _railfw_launcher(config: Any) -> None:
    """Replace the ``_target_`` of the submitit plugin's launchers in ``config`` by railfw's subclasses
    (:data:`railfw.app.submitit_launcher.REPLACES`) before Hydra instantiates the launcher; refuse
    ``submitit_slurm`` (one line, exit status 2) where ``sbatch`` is missing, before anything is tracked."""
    from omegaconf import OmegaConf, open_dict, read_write

    target = str(OmegaConf.select(config, "hydra.launcher._target_", default="") or "")
    if not target.startswith("hydra_plugins.hydra_submitit_launcher."):
        return
    from railfw.app.submitit_launcher import REPLACES

    if target in REPLACES:
        with read_write(config.hydra), open_dict(config.hydra):
            config.hydra.launcher._target_ = REPLACES[target]
    if target.endswith(".SlurmLauncher") and shutil.which("sbatch") is None:  # before the sweep's run is opened
        print("railfw: error: hydra/launcher=submitit_slurm: Slurm's sbatch is not on PATH (run the sweep on a "
              "machine that submits Slurm jobs; hydra/launcher=submitit_local tries the same on this one)",
              file=sys.stderr)
        raise SystemExit(2)
