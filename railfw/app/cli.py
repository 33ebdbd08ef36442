"""Command line: ``railfw [overrides]``, ``railfw -m ...`` (Hydra multirun), ``railfw-plugins``.

The only module that imports Hydra's application machinery. Overrides are screened first
(:mod:`railfw.config.overrides`); each run then resolves its configuration and prepares it once
(:func:`railfw.api.prepare`: validation and the study's plan) before anything is tracked,
computes, writes ``result.nc`` and ``result.png`` into its run directory under ``runs/`` and logs
them to MLflow (see :mod:`railfw.app.tracking`). Exit status: 0 done, 1 a bug (traceback) or
failed sweep jobs (named), 2 bad input (one line naming the key) or a file system that refuses (a
runs directory or store that is not writable, a full disk: one line naming the file, nothing
half-written left), 128 + signal when interrupted (one line; open MLflow runs end KILLED). What
makes a single run start and end sooner is :mod:`railfw.app.startup`.
"""

from __future__ import annotations

import errno
import logging
import os
import shutil
import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from railfw.api import CONFIG_DIR, PreparedStudy, prepare, run_study
from railfw.app import startup
from railfw.app.held_logs import held_log_records
from railfw.config.resolve import resolved_config
from railfw.errors import ConfigError, RailfwError

__all__ = ["main", "console_main", "list_plugins_main", "prepare_run", "one_case_warning"]

log = logging.getLogger("railfw")


def main() -> None:
    """Entry point of ``railfw`` and ``python -m railfw``: a Hydra application over ``conf/``."""
    from railfw.app import reaper
    from railfw.app.precheck import check_composition, composition_error, replace_plugin_nodes
    from railfw.app.signals import interrupts_raise
    from railfw.config.overrides import screen_overrides

    reaper.start()
    argv = sys.argv[1:]
    multirun = startup.is_multirun(argv)
    helpers = startup.Helpers() if multirun else startup.Helpers.start(argv)

    started: list[bool] = []

    def _execute(cfg: Any) -> None:  # the Hydra task; Hydra names the job after its module (cli.log)
        started.append(True)
        _run_job(cfg, helpers)

    with interrupts_raise():
        try:
            try:
                screen_overrides(argv)
                argv = sys.argv[1:] = replace_plugin_nodes(argv)  # key={model: ...} replaces the node
                if multirun:  # a sweep opens its parent run before composing its jobs: check first
                    check_composition(argv)
            except RailfwError as exc:
                _refuse(exc)
            import hydra
            from hydra.errors import HydraException
            from omegaconf.errors import OmegaConfBaseException

            logging.getLogger("alembic").setLevel(logging.WARNING)
            os.environ.setdefault("MLFLOW_LOGGING_LEVEL", "WARNING")  # no store-creation notices; warnings show
            # a single run's composition errors propagate to here (one line below), not Hydra's report
            os.environ.setdefault("HYDRA_FULL_ERROR", "1")
            from railfw.config.location import register_search_path

            register_search_path()  # the installed plugins' config folders after CONFIG_DIR (railfw.config.location)
            from railfw.app import help as help_text

            help_text.register()  # ${railfw_keys:} of the --help template (conf/config.yaml)
            task = hydra.main(version_base="1.3", config_path=str(CONFIG_DIR), config_name="config")(_execute)
            try:
                with startup.composed_once(argv):
                    task()
            except (HydraException, OmegaConfBaseException) as exc:
                _refuse(composition_error(exc, argv))
            except OSError as exc:  # Hydra could not make the run (or sweep) folder or its files: before the task
                if started or (exc.filename is None and exc.errno not in _FULL):
                    raise
                _refuse(_run_folder_error(exc))
        except KeyboardInterrupt as exc:
            _interrupted(exc, helpers)
        finally:
            helpers.close()  # whatever was never used (an error, --cfg, ...)
    from railfw.app.jobstatus import SWEEP_FAILURES

    if SWEEP_FAILURES:
        print(f"railfw: error: {sweep_failure_line(SWEEP_FAILURES)}", file=sys.stderr)
        raise SystemExit(1)


#: failed jobs a sweep's last line names one by one; the rest are counted
SHOWN_FAILURES = 3


def sweep_failure_line(failures: list[str]) -> str:
    """The one line a sweep with failures ends with: the failed jobs counted apart from its parent
    run's failure, at most :data:`SHOWN_FAILURES` of them named."""
    parent = [f for f in failures if f.startswith("sweep parent run:")]
    jobs = [f for f in failures if not f.startswith("sweep parent run:")]
    parts = []
    if jobs:
        more = f"; and {len(jobs) - SHOWN_FAILURES} more" if len(jobs) > SHOWN_FAILURES else ""
        parts.append(f"{len(jobs)} sweep job(s) failed: {'; '.join(jobs[:SHOWN_FAILURES])}{more} "
                     "(see the jobs' cli.log files)")
    parts += parent[:1]
    return "; ".join(parts)


def console_main() -> None:
    """The ``railfw`` command: :func:`main`, then :func:`railfw.app.startup.leave` with its exit status."""
    status: Any = 0
    try:
        main()
    except SystemExit as exc:
        status = exc.code
    except BrokenPipeError:  # stdout's reader left (railfw --help | head): no traceback, nothing more written
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = 1
    startup.leave(status, sys.argv[1:])


def _run_job(cfg: Any, helpers: startup.Helpers) -> None:
    """One run (or sweep job): prepare, then compute inside its MLflow run (or untracked)."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from railfw.app import jobstatus

    hydra_cfg = HydraConfig.get()
    output_dir = Path(hydra_cfg.runtime.output_dir)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    run_name = _run_name(hydra_cfg)
    from railfw.app import run_naming  # the MLflow experiment (tracking.experiment: auto) and run name

    settled = run_naming.settle_experiment(cfg, hydra_cfg.runtime.choices) is not None
    mlflow_name = run_naming.run_name(_task_overrides(hydra_cfg), settled, hydra_cfg.job.num if multirun else None)

    def fail(exc: Exception, validating: bool) -> None:
        if multirun:  # the sweep goes on; SweepCallback reports failed jobs at the end
            log.error("job %s failed: %s", run_name, exc)
            jobstatus.record(output_dir, run_name, "FAILED", str(exc))
            return
        from railfw.app.tracking import StoreError

        if validating or isinstance(exc, StoreError):  # refused before any run was opened or computed
            _discard_run_dir(output_dir)
        print(f"railfw: error: {exc}", file=sys.stderr)
        raise SystemExit(2) from None

    _strip_credentials(output_dir / ".hydra")
    try:
        prepared = prepare_run(resolved_config(cfg))
    except RailfwError as exc:
        return fail(exc, validating=True)
    hint = None if multirun else one_case_warning(hydra_cfg)
    if hint:
        log.warning("%s", hint)
    if prepared.config.get("fitted") is not None:
        _record_fitted(output_dir / ".hydra" / "config.yaml", prepared.config["fitted"])
    try:
        from railfw.config import validation

        if validation.tracking_enabled(prepared.config):
            tags = {"railfw.output_dir": str(output_dir), "railfw.config.overrides": run_name}
            _tracked(prepared, mlflow_name, output_dir, tags, helpers)
        else:
            helpers.close_tracker()  # the config turned tracking off: free the worker's core at once
            _compute(prepared, output_dir, helpers.take_plotter())
    except RailfwError as exc:
        return fail(exc, validating=False)
    except Exception as exc:
        if not multirun:
            raise  # a bug: Hydra prints the traceback, exit status 1
        log.exception("job %s failed", run_name)
        jobstatus.record(output_dir, run_name, "FAILED", f"{type(exc).__name__}: {exc}")
        return None
    if multirun:
        jobstatus.record(output_dir, run_name, "FINISHED")
    return None


def prepare_run(plain: Mapping[str, Any]) -> PreparedStudy:
    """Everything checkable before anything is tracked or computed, once: the nodes every study
    needs, then :func:`railfw.api.prepare` (validation, the study's plan).

    The log records of preparing (e.g. a rail model's validity warning) are held back and emitted
    once it succeeded, dropped (but errors) if it refused the configuration.
    """
    from railfw.config.validation import REQUIRED_NODES  # numpy and the track modules: after the forks

    for node in REQUIRED_NODES:
        if not isinstance(plain.get(node), Mapping):
            raise ConfigError(node, plain.get(node), "missing: every study needs this config node (do not delete it)")
    with held_log_records():
        return prepare(plain)


def _tracked(prepared: PreparedStudy, run_name: str, output_dir: Path, tags: dict[str, str],
             helpers: startup.Helpers) -> None:
    """Compute inside an MLflow run: opened by the tracking worker meanwhile, else in-process."""
    from railfw.app import tracking

    plain, worker = prepared.config, helpers.tracker
    if worker is None:
        with tracking.tracked_run(plain, run_name, plain["paths"]["runs_dir"], tags=tags) as recorder:
            recorder.log(*_compute(prepared, output_dir, helpers.take_plotter()))  # metrics, artifacts, params
        return _say_where(plain, run_name)
    runs_dir = Path(plain["paths"]["runs_dir"]).resolve()
    tracking.check_store(tracking.resolve_uri(plain.get("tracking") or {}, runs_dir), runs_dir)  # bad store: exit 2
    worker.open(plain, run_name, runs_dir, {**tracking.process_tags(), **tags})
    try:
        metrics, artifacts, params = _compute(prepared, output_dir, helpers.take_plotter())
    except KeyboardInterrupt:
        raise  # _interrupted ends the run KILLED
    except BaseException as exc:
        try:
            worker.end(exc)  # FAILED with the error
        except Exception as err:  # the study's error is the one to report
            log.error("could not end the MLflow run FAILED: %s: %s", type(err).__name__, err)
        raise
    worker.end(None, metrics, artifacts, params=params)  # FINISHED only now, with the results
    _say_where(plain, run_name)


def _say_where(plain: Mapping[str, Any], run_name: str) -> None:
    """Log where the run went and how to browse it (:func:`railfw.app.mlflow_names.where_logged`)."""
    from railfw.app import tracking
    from railfw.app.mlflow_names import where_logged

    tracking_node = plain.get("tracking") or {}
    uri = tracking.resolve_uri(tracking_node, plain["paths"]["runs_dir"])
    log.info("%s", where_logged(uri, str(tracking_node.get("experiment", "railfw")), run_name))


def _compute(prepared: PreparedStudy, output_dir: Path,
             plotter: Any) -> tuple[dict[str, float], list[Path], dict[str, str]]:
    """Compute the prepared study, save ``result.nc``, the study's own files (e.g. ``fitted.yaml``)
    and ``result.png`` (drawn meanwhile by the ``plotter`` worker, if any), log the headline
    metrics; return the metrics, the files to keep with the run (the result, its files, its plot,
    Hydra's config) and the params the run found (:meth:`~railfw.interfaces.Study.result_params`)."""
    from railfw.config import validation
    from railfw.results.netcdf import save_result

    started = time.perf_counter()
    ds = run_study(prepared, progress=_progress(validation.progress_setting(prepared.config)))
    seconds = time.perf_counter() - started
    plotted = _start_plot(ds, output_dir / "result.png", plotter)
    try:
        artifacts = [save_result(ds, output_dir / "result.nc")]
    except BaseException:
        plotted(abort=True)
        raise
    log.info("result: %s", artifacts[0])
    try:
        artifacts += _write_files(prepared.study.result_files(ds), output_dir)
    except BaseException:
        plotted(abort=True)
        raise
    metrics = prepared.study.summary(ds)  # while the plot is drawn
    params = prepared.study.result_params(ds)
    artifacts.append(plotted())
    config_file = output_dir / ".hydra" / "config.yaml"
    if config_file.exists():
        artifacts.append(config_file)
    shown = list(metrics)[:8]  # the study's order: headline figures first, then bands by frequency
    from railfw.app.mlflow_names import metric_name

    for key in shown:  # as MLflow names them: with their unit
        log.info("  %s = %.6g", metric_name(key), metrics[key])
    if len(metrics) > len(shown):
        log.info("  ... and %d more metrics (MLflow, or the study's summary of result.nc)", len(metrics) - len(shown))
    from railfw.app.mlflow_names import tracked_metrics  # MLflow's names (with units), curves, compute_seconds

    return tracked_metrics(metrics, ds, seconds), artifacts, params


def _record_fitted(config_file: Path, fitted: str) -> None:
    """Hydra's ``config.yaml`` of the run with the values of ``fitted=<file>`` in place, so that the
    recorded configuration (run folder, MLflow artifact) reproduces the run."""
    from omegaconf import OmegaConf

    from railfw.config.fitted import read_fitted

    if not config_file.exists():
        return
    recorded = OmegaConf.load(config_file)
    for key, value in read_fitted(fitted).items():
        OmegaConf.update(recorded, key, value, merge=False)
    try:
        OmegaConf.save(recorded, config_file)
    except OSError as exc:
        raise _run_folder_error(exc) from None


def _write_files(files: dict[str, str], output_dir: Path) -> list[Path]:
    """Write a study's own result files (name -> text) into the run folder; their paths."""
    written = []
    for name, text in files.items():
        path = output_dir / Path(name).name  # a plain name: never outside the run folder
        try:
            path.write_text(text, encoding="utf-8")
        except OSError as exc:
            raise _run_folder_error(exc) from None
        log.info("%s: %s", Path(name).name, path)
        written.append(path)
    return written


def _progress(setting: Any) -> bool:
    if isinstance(setting, bool):
        return setting
    return sys.stderr.isatty()


def _start_plot(ds: Any, png: Path, worker: Any) -> Callable[..., Path]:
    """Start plotting ``ds`` into ``png``: by the forked plot ``worker``, if there is one, while the
    caller saves the result; returns a callable that waits for the plot (or draws it in-process)
    and takes ``abort=True`` to drop it (the save failed)."""
    if worker is not None:
        worker.submit(ds, png)

    def finish(abort: bool = False) -> Path:
        if abort:  # the save failed: no plot
            if worker is not None:
                worker.abort()
            png.unlink(missing_ok=True)  # what a worker stopped while writing left
            return png
        if worker is not None:
            from railfw.app.plot_worker import PlotError

            try:
                return worker.wait()
            except (OSError, PlotError) as exc:  # the in-process plot below raises any real error
                log.debug("plot worker failed (%s); plotting in-process", exc)
        from railfw.results.netcdf import write_error
        from railfw.results.plots import plot_result

        try:
            return plot_result(ds, png)
        except OSError as exc:  # a full or read-only file system: one line, no partial plot
            png.unlink(missing_ok=True)
            raise write_error(png, exc) from None

    return finish


def one_case_warning(hydra_cfg: Any) -> str | None:
    """The WARNING line for a single run (no ``-m``) of a preset that sweeps (``hydra.sweeper.params``
    of the Hydra config ``hydra_cfg``, e.g. ``thesis/fig4_11``): it computes one of the sweep's N
    cases, and ``railfw -m ...`` computes them all. None without such a sweep; keys the command line
    sets itself are not counted."""
    import shlex

    from hydra.core.override_parser.overrides_parser import OverridesParser
    from omegaconf import OmegaConf

    params = OmegaConf.select(hydra_cfg, "sweeper.params", default=None)
    if not params:
        return None
    parser = OverridesParser.create()
    task = [str(o) for o in (OmegaConf.to_container(hydra_cfg.overrides.task, resolve=False) or [])]
    given = {o.key_or_group for o in parser.parse_overrides([t for t in task if "=" in t])}
    cases, keys = 1, []
    for key, value in params.items():
        override = parser.parse_override(f"{key}={value}")
        if override.is_sweep_override() and override.key_or_group not in given:
            cases *= len(list(override.sweep_string_iterator()))
            keys.append(f"{key}={value}")
    if not keys:
        return None
    preset = hydra_cfg.runtime.choices.get("experiment")
    what = f"+experiment={preset}" if preset else "this configuration"
    return (f"{what} is a sweep of {cases} cases ({'; '.join(keys)}): this run without -m computes one of them; "
            f"for all {cases}: {shlex.join(['railfw', '-m', *task])}")


def _task_overrides(hydra_cfg: Any) -> list[str]:
    """The job's task overrides as typed (unresolved)."""
    from omegaconf import OmegaConf

    return [str(o) for o in OmegaConf.to_container(hydra_cfg.overrides.task, resolve=False) or []]


def _run_name(hydra_cfg: Any) -> str:
    """Hydra's override_dirname (sorted ``key=value`` joined by commas), built unresolved: an override
    holding a bad interpolation must still name its run."""
    from omegaconf import OmegaConf

    overrides = OmegaConf.to_container(hydra_cfg.overrides.task, resolve=False) or []
    return ",".join(sorted(str(o) for o in overrides)) or "default"


def _strip_credentials(folder: Path) -> None:
    """Remove the user-info of URIs (``http://user:password@host``, e.g. a ``tracking.uri`` typed on
    the command line) from Hydra's records of the run in ``folder`` (``config.yaml`` is logged to
    MLflow with the run)."""
    from railfw.config.resolve import strip_userinfo

    for name in ("config.yaml", "overrides.yaml", "hydra.yaml"):
        path = folder / name
        try:
            text = path.read_text()
        except (OSError, UnicodeDecodeError):
            continue
        clean = strip_userinfo(text)
        if clean != text:
            part = path.with_name(path.name + ".part")
            try:
                part.write_text(clean)
                part.replace(path)
            except OSError as exc:  # e.g. a full disk: the run goes on to report it where it matters
                part.unlink(missing_ok=True)
                log.warning("could not remove credentials from %s: %s", path, exc)


def _discard_run_dir(output_dir: Path) -> None:
    """Remove a run directory holding only Hydra's files (and its date folder, if left empty)."""
    if not output_dir.is_dir() or any(p.name != ".hydra" and p.suffix != ".log" for p in output_dir.iterdir()):
        return
    shutil.rmtree(output_dir, ignore_errors=True)
    try:
        output_dir.parent.rmdir()
    except OSError:
        pass  # not empty: other runs of the day


#: errno values of a full file system (no space, quota exceeded)
_FULL = (errno.ENOSPC, errno.EDQUOT)


def _run_folder_error(exc: OSError) -> RailfwError:
    """The one-line error for a run folder that Hydra could not create or write (a read-only or
    full file system, no permission), before anything was computed or tracked. A run folder left
    holding only Hydra's (partly written) files is removed."""
    making, folder = _hydra_output_dir(exc)
    if folder is not None:
        _discard_run_dir(folder)
    where = exc.filename or folder or "the run folder"
    if exc.errno in _FULL:
        return RailfwError(f"no space left on device writing {where} (the file system is full; free some space, "
                           "or set paths.runs_dir to another disk)")
    if not making:  # not the run folder (e.g. a file Hydra reads): say what failed on which file
        return RailfwError(f"cannot use {where}: {exc.strerror or exc}")
    return RailfwError(f"cannot create the run folder {where}: {exc.strerror or exc} (paths.runs_dir, or "
                       "RAILFW_RUNS_DIR, must be a writable directory)")


def _hydra_output_dir(exc: BaseException) -> tuple[bool, Path | None]:
    """Whether Hydra raised ``exc`` while making a run or sweep folder (in its ``run_job`` or a
    launcher's ``launch``; Hydra 1.3), and the run folder ``run_job`` was making (its local
    ``output_dir``), else None: a failed buffered write names no file."""
    making, tb = False, exc.__traceback__
    while tb is not None:
        frame = tb.tb_frame
        module = str(frame.f_globals.get("__name__", ""))
        if frame.f_code.co_name == "launch" and module.startswith("hydra"):
            making = True
        if frame.f_code.co_name == "run_job" and module == "hydra.core.utils":
            folder = frame.f_locals.get("output_dir")
            return True, Path(folder) if isinstance(folder, str | Path) else None
        tb = tb.tb_next
    return making, None


def _refuse(exc: Exception) -> None:
    print(f"railfw: error: {exc}", file=sys.stderr)
    raise SystemExit(2) from None


def _interrupted(exc: KeyboardInterrupt, helpers: startup.Helpers) -> None:
    """Ctrl-C or SIGTERM: end the open MLflow runs KILLED, one line, exit 128 + signal."""
    from railfw.app.signals import exit_status, ignore_interrupts

    ignore_interrupts()
    worker = helpers.tracker
    if worker is not None and worker.opened and not worker.ended:
        from railfw.app.tracking_worker import INTERRUPT_WAIT_S

        try:
            worker.end(exc, timeout=INTERRUPT_WAIT_S)  # KILLED, tag railfw.error=interrupted
        except Exception as err:
            print(f"railfw: could not mark the MLflow run KILLED: {type(err).__name__}: {err}", file=sys.stderr)
    tracking = sys.modules.get("railfw.app.tracking")  # its open runs, if this process imported it
    if tracking is not None:
        try:
            tracking.end_interrupted()
        except Exception as err:  # the store itself may be what was interrupted
            print(f"railfw: could not mark the open MLflow runs KILLED: {type(err).__name__}: {err}", file=sys.stderr)
    print("railfw: interrupted", file=sys.stderr)
    raise SystemExit(exit_status(exc))


def list_plugins_main(argv: list[str] | None = None) -> int:
    """``railfw-plugins``: every registered plugin per entry-point group, with its source."""
    from railfw.registry import GROUPS, available, bundled_plugins, describe

    listing = {group: describe(kind) for kind, group in GROUPS.items()}
    width = max([22, *(len(name) + 1 for rows in listing.values() for name, _, _ in rows)])
    for group, rows in listing.items():
        print(f"{group} ({len(rows)})")
        for name, source, text in rows:
            print(f"  {name:<{width}} {text}")
            print(f"  {'':<{width}} [{source}]")
    missing = [(group, name, folder) for group, name, folder in bundled_plugins() if name not in available(group)]
    if missing:
        print("not installed, from this checkout's plugins/ folder")
        for group, name, folder in missing:
            print(f"  {name:<{width}} {group}: pip install -e {folder}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    main()
