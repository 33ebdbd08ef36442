"""railfw's launchers for Hydra's submitit plugin: ``railfw -m hydra/launcher=submitit_slurm`` (a
Slurm cluster) and ``hydra/launcher=submitit_local`` (the same machinery on this machine).

:class:`~railfw.app.hydra_callbacks.SweepCallback` swaps the plugin's two launchers for railfw's
subclasses of them (:data:`REPLACES`; every ``hydra.launcher.*`` setting of the plugin keeps its
meaning). Hydra instantiates launchers only from the ``hydra_plugins`` package, so the subclasses
are declared in ``hydra_plugins/railfw_submitit/launchers.py``; what they do is :class:`RailfwSubmitit`
here. What they change, and why:

- **A job whose process ends without a result** (out of memory, its time limit, ``scancel``, a node
  lost, ``kill -9``) is a failed job: its run folder gets ``railfw-status.json`` saying so
  (:mod:`railfw.app.jobstatus`; a job's own status is kept), the other jobs are waited for, and the
  sweep ends as with any failed job (exit status 1, one line per failed job). The plugin instead
  raised submitit's error for the first such job: a traceback, the other jobs' results dropped.
- **A batch that cannot be submitted** (``sbatch`` refuses a partition, an account, a limit) fails
  each of its jobs the same way, with the submission's error as the reason, instead of a traceback.
- **An interrupt** of railfw (SIGINT/SIGTERM) cancels every job still queued or running before
  railfw ends the sweep's runs KILLED.
- **The job's process** (pickled by submitit, started by Slurm or by a local controller) takes
  ``RAILFW_RUNS_DIR``, ``MLFLOW_TRACKING_URI`` (without credentials) and the sweep's parent run from
  the launching process where its own environment lacks them (a cluster whose ``sbatch`` does not
  export it), so every job writes its run folder under the same runs directory and logs to the same
  tracking server. Its inner maps stay serial (``RAILFW_INNER_SERIAL=1``) where jobs share cores:
  always with ``submitit_local`` (every job at once on this machine), and on Slurm unless
  ``hydra.launcher.cpus_per_task`` gives the job more than one core.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from railfw.app.jobstatus import STATUS_FILE, record

__all__ = ["RailfwSubmitit", "REPLACES", "CARRIED_ENV", "INNER_SERIAL_ENV"]

log = logging.getLogger("railfw")

_PLUGIN = "hydra_plugins.hydra_submitit_launcher.submitit_launcher"
_RAILFW = "hydra_plugins.railfw_submitit.launchers"
#: the plugin's launcher classes (``_target_``) -> railfw's
REPLACES = {f"{_PLUGIN}.LocalLauncher": f"{_RAILFW}.LocalLauncher",
            f"{_PLUGIN}.SlurmLauncher": f"{_RAILFW}.SlurmLauncher"}
#: environment variables a job's process takes from the launching process where it lacks them (the
#: last one: :data:`railfw.app.tracking.PARENT_RUN_ENV`, not imported here: Hydra imports this module
#: at every start, while it looks for plugins)
CARRIED_ENV = ("RAILFW_RUNS_DIR", "MLFLOW_TRACKING_URI", "RAILFW_MLFLOW_PARENT_RUN_ID")
#: forces the frequency maps of a job serial (:func:`railfw.parallel.sweep.effective_jobs`)
INNER_SERIAL_ENV = "RAILFW_INNER_SERIAL"


class RailfwSubmitit:
    """What railfw adds to the plugin's launcher (module text); mixed in before the plugin's class."""

    _EXECUTOR: str
    params: dict[str, Any]
    config: Any
    hydra_context: Any
    _carried: dict[str, str]

    def __call__(self, sweep_overrides: list[str], job_dir_key: str, job_num: int, job_id: str,
                 singleton_state: dict[Any, Any]) -> Any:
        """Run one job in submitit's process: the carried environment first, then the plugin's job."""
        for name, value in getattr(self, "_carried", {}).items():
            os.environ.setdefault(name, value)
        if self._EXECUTOR == "local" or int(os.environ.get("SLURM_CPUS_PER_TASK", "1") or 1) <= 1:
            os.environ[INNER_SERIAL_ENV] = "1"
        return super().__call__(sweep_overrides, job_dir_key, job_num, job_id, singleton_state)  # type: ignore[misc]

    def _executor(self) -> Any:
        """submitit's executor with the launcher's settings: the plugin's shared keys as they are, the
        others prefixed by the executor's name, ``submitit_folder`` as the folder."""
        import submitit
        from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf

        shared = {f.name for f in dataclasses.fields(BaseQueueConf)}
        params = dict(self.params)
        folder = params.pop("submitit_folder")
        init = {}
        if "max_num_timeout" in params:  # an argument of the executor itself, not a job parameter
            init[f"{self._EXECUTOR}_max_num_timeout"] = params.pop("max_num_timeout")
        executor = submitit.AutoExecutor(folder=folder, cluster=self._EXECUTOR, **init)
        executor.update_parameters(**{k if k in shared else f"{self._EXECUTOR}_{k}": v for k, v in params.items()})
        return executor

    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> list[Any]:
        """Submit every job as one array, wait for all of them; a job that died is a failed job (module text)."""
        from hydra.core.singleton import Singleton
        from hydra.core.utils import filter_overrides

        from railfw.config.resolve import strip_userinfo

        self._carried = {name: strip_userinfo(os.environ[name]) for name in CARRIED_ENV if os.environ.get(name)}
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        if "mode" in self.config.hydra.sweep:
            os.chmod(sweep_dir, int(str(self.config.hydra.sweep.mode), 8))
        numbered = [(initial_job_idx + i, list(overrides)) for i, overrides in enumerate(job_overrides)]
        log.info("submitit %s: %d job(s) in %s", self._EXECUTOR, len(numbered), sweep_dir)
        for number, overrides in numbered:
            log.info("\t#%d : %s", number, " ".join(filter_overrides(overrides)))
        state = Singleton.get_state()
        try:
            jobs = self._executor().map_array(self, [o for _, o in numbered], ["hydra.sweep.dir"] * len(numbered),
                                              [n for n, _ in numbered], [f"job_id_for_{n}" for n, _ in numbered],
                                              [state] * len(numbered))
        except Exception as exc:  # e.g. sbatch refused a setting: every job of the batch failed, one line each
            first = (str(exc).strip().splitlines() or [""])[0][:300]
            return [self._failed(number, overrides, f"could not be submitted ({type(exc).__name__}: {first})")
                    for number, overrides in numbered]
        try:
            return [self._outcome(job, number, overrides)
                    for job, (number, overrides) in zip(jobs, numbered, strict=True)]
        except BaseException:  # an interrupt: no job goes on without its launcher
            for job in jobs:
                with contextlib.suppress(Exception):
                    if not job.done():
                        job.cancel(check=False)
            raise

    def _outcome(self, job: Any, number: int, overrides: list[str]) -> Any:
        """The job's JobReturn; for a job that ended without one, :meth:`_failed`."""
        if self._EXECUTOR == "local" and hasattr(job, "_results_timeout_s"):
            job._results_timeout_s = 2  # submitit waits 15 s for a slow cluster file system's result file
        try:
            return job.results()[0]
        except Exception as exc:  # submitit's UncompletedJobError / FailedJobError: the job's process died or raised
            log.debug("job %d: %s", number, exc)
            return self._failed(number, overrides, f"its process ended without a result ({type(exc).__name__} of "
                                f"submitit job {job.job_id}, state {job.state}; its log: {job.paths.stderr})")

    def _failed(self, number: int, overrides: list[str], reason: str) -> Any:
        """Record job ``number`` failed for ``reason`` in its run folder (unless the job recorded its own
        status there); a JobReturn that lets Hydra's sweeper go on (the status file counts the failure)."""
        from hydra.core.utils import JobReturn, JobStatus

        name = ",".join(sorted(overrides)) or "default"
        folder = self._job_dir(number, overrides)
        if not (folder / STATUS_FILE).exists():  # the job's own status (e.g. FAILED with its error) wins
            record(folder, name, "FAILED", reason)
        log.error("job %s failed: %s", name, reason)
        returned = JobReturn(overrides=overrides, status=JobStatus.COMPLETED)
        returned.return_value = None
        return returned

    def _job_dir(self, number: int, overrides: list[str]) -> Path:
        """The run folder of job ``number`` (``hydra.sweep.dir``/``hydra.sweep.subdir``, as the job makes it)."""
        from omegaconf import open_dict

        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        try:
            job_config = self.hydra_context.config_loader.load_sweep_config(self.config, list(overrides))
            with open_dict(job_config.hydra.job):
                job_config.hydra.job.num = number
            return Path(str(job_config.hydra.sweep.dir)) / str(job_config.hydra.sweep.subdir)
        except Exception as exc:  # noqa: BLE001 - the default layout then
            log.debug("could not compose job %d's folder (%s); using %s/%d", number, exc, sweep_dir, number)
            return sweep_dir / str(number)
