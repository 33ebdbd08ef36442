"""Hydra callbacks (configured in ``conf/config.yaml`` under ``hydra.callbacks``)."""

from __future__ import annotations

import logging
import sys
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback

from railfw.errors import RailfwError

__all__ = ["SweepCallback"]

log = logging.getLogger("railfw")


class SweepCallback(Callback):
    """Per multirun: an MLflow parent run (store prepared before any job starts) and failure accounting.

    Failures come from the jobs' status files (:mod:`railfw.app.jobstatus`), with or without tracking,
    and land in :data:`railfw.app.jobstatus.SWEEP_FAILURES` for the CLI's exit status.
    """

    def __init__(self) -> None:
        self._sweep: tuple[str, str] | None = None
        self._sweep_dir: Path | None = None

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        from railfw.app.jobstatus import SWEEP_FAILURES
        from railfw.app.tracking import start_sweep

        self._sweep_dir = Path(str(config.hydra.sweep.dir))
        try:
            self._sweep = start_sweep(config)
        except RailfwError as exc:  # a damaged or unwritable store: stop before any job starts
            print(f"railfw: error: {exc}", file=sys.stderr)
            raise SystemExit(2) from None
        except Exception as exc:  # e.g. a tracking server down: jobs go on, the sweep counts as failed
            log.error("could not open the sweep's MLflow run: %s: %s", type(exc).__name__, exc)
            SWEEP_FAILURES.append(f"sweep parent run: {type(exc).__name__}: {exc}")

    def on_multirun_end(self, config: Any, **kwargs: Any) -> None:
        from railfw.app.jobstatus import SWEEP_FAILURES, failed_jobs

        failed = failed_jobs(self._sweep_dir) if self._sweep_dir is not None else []
        SWEEP_FAILURES.extend(failed)
        if failed:
            log.error("%d sweep job(s) failed: %s", len(failed), "; ".join(failed))
        if self._sweep is not None:
            from railfw.app.tracking import finish_sweep

            uri, run_id = self._sweep
            self._sweep = None
            try:
                finish_sweep(uri, run_id, failed)
            except Exception as exc:
                log.error("could not close the sweep's MLflow run %s: %s: %s", run_id, type(exc).__name__, exc)
                SWEEP_FAILURES.append(f"sweep parent run: {type(exc).__name__}: {exc}")
