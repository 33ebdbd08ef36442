"""Hydra callbacks (configured in ``conf/config.yaml`` under ``hydra.callbacks``)."""

from __future__ import annotations

from typing import Any

from hydra.experimental.callback import Callback

__all__ = ["SweepCallback"]


class SweepCallback(Callback):
    """One MLflow parent run per multirun; the store is created before any job starts."""

    def __init__(self) -> None:
        self._sweep: tuple[str, str] | None = None

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        from railfw.tracking import start_sweep

        self._sweep = start_sweep(config)

    def on_multirun_end(self, config: Any, **kwargs: Any) -> None:
        if self._sweep is not None:
            from railfw.tracking import finish_sweep

            uri, run_id = self._sweep
            self._sweep = None
            finish_sweep(uri, run_id)
