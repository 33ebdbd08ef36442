"""Command line: ``railfw [overrides]``, ``railfw -m ...`` (Hydra multirun), ``railfw-plugins``.

The only module that imports Hydra's application machinery. Each run writes ``result.nc`` (the
Dataset), ``result.png`` and Hydra's config files into its run directory under ``runs/`` and
logs them to MLflow (see :mod:`railfw.tracking`).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path
from typing import Any

from railfw.api import CONFIG_DIR, resolved_config, run_study
from railfw.errors import RailfwError

__all__ = ["main", "list_plugins_main"]

log = logging.getLogger("railfw")


def _progress(setting: Any) -> bool:
    if isinstance(setting, bool):
        return setting
    return sys.stderr.isatty()


def _execute(cfg: Any) -> None:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from railfw.plotting import plot_result
    from railfw.registry import load
    from railfw.results import save_result

    hydra_cfg = HydraConfig.get()
    output_dir = Path(hydra_cfg.runtime.output_dir)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    plain = resolved_config(cfg)
    runs_dir = plain["paths"]["runs_dir"]
    run_name = hydra_cfg.job.override_dirname or "default"
    tracking_on = bool(plain.get("tracking", {}).get("enabled", True))

    def compute(recorder: Any | None) -> None:
        ds = run_study(cfg, progress=_progress(plain.get("progress")))
        artifacts = [save_result(ds, output_dir / "result.nc"), plot_result(ds, output_dir / "result.png")]
        config_file = output_dir / ".hydra" / "config.yaml"
        if config_file.exists():
            artifacts.append(config_file)
        study = load("studies", str(plain["study"]["name"]))()
        metrics = study.summary(ds)
        if recorder is not None:
            recorder.log(metrics, artifacts)
        log.info("result: %s", artifacts[0])
        for key in sorted(metrics)[:8]:
            log.info("  %s = %.6g", key, metrics[key])

    try:
        if tracking_on:
            from railfw.tracking import tracked_run

            tags = {"railfw.output_dir": str(output_dir), "railfw.overrides": run_name}
            with tracked_run(plain, run_name, runs_dir, tags=tags) as recorder:
                compute(recorder)
        else:
            compute(None)
    except RailfwError as exc:
        log.error("%s", exc)
        if multirun:  # the sweep goes on; SweepCallback reports failed jobs at the end
            return
        print(f"railfw: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None
    except Exception:
        if multirun:
            log.exception("job %s failed", run_name)
            return
        raise


def main() -> None:
    """Entry point of ``railfw`` and ``python -m railfw``: a Hydra application over ``conf/``."""
    import hydra

    logging.getLogger("alembic").setLevel(logging.WARNING)
    task = hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")(_execute)
    task()
    from railfw import tracking

    if tracking.SWEEP_FAILURES:
        print(f"railfw: error: {len(tracking.SWEEP_FAILURES)} sweep job(s) failed: "
              f"{', '.join(tracking.SWEEP_FAILURES)} (see their MLflow runs and cli.log files)", file=sys.stderr)
        raise SystemExit(1)


def list_plugins_main(argv: list[str] | None = None) -> int:
    """``railfw-plugins``: every registered plugin per entry-point group, with its source."""
    from railfw.registry import GROUPS, describe

    for kind, group in GROUPS.items():
        rows = describe(kind)
        print(f"{group} ({len(rows)})")
        for name, source, text in rows:
            print(f"  {name:<22} {text}")
            print(f"  {'':<22} [{source}]")
    return 0


if __name__ == "__main__":  # pragma: no cover
    main()
