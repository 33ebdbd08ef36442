"""In-process entry points: compose a configuration, run a study (no MLflow, no Hydra run dirs)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from railfw import registry
from railfw.config.location import config_dir, register_search_path
from railfw.config.overrides import screen_overrides
from railfw.config.resolve import resolved_config
from railfw.errors import ConfigError
from railfw.parallel import allocator, backend, sweep

__all__ = ["CONFIG_DIR", "PreparedStudy", "compose", "prepare", "run_study", "resolved_config"]

#: the project's configuration tree: the wheel's ``railfw/conf/``, else ``conf/`` beside the package
CONFIG_DIR = config_dir()


def compose(overrides: Sequence[str] | None = None) -> Any:
    """The composed Hydra configuration (an ``omegaconf.DictConfig``) for CLI-style ``overrides``."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    screen_overrides(list(overrides or []))
    register_search_path()  # the installed plugins' config folders after CONFIG_DIR (railfw.config.location)
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3", job_name="railfw"):
        return hydra_compose(config_name="config", overrides=list(overrides or []))


@dataclass(frozen=True)
class PreparedStudy:
    """A configuration validated once, with its study and the study's plan (nothing computed yet).

    :func:`run_study` (or :meth:`run`) computes it; its plan can be computed again without
    validating again, and :meth:`with_values` gives the same study with some values replaced
    without composing the configuration again (a calibration or Monte Carlo loop).
    """

    config: dict[str, Any]
    study: Any
    plan: Any

    @property
    def name(self) -> str:
        """The study's registered name (``study.name``)."""
        return str(self.config["study"]["name"])

    def with_values(self, values: Mapping[str, Any]) -> PreparedStudy:
        """This study with the configuration values ``values`` replaced, its plan prepared again.

        ``values``: dotted keys of this configuration -> new values, e.g.
        ``{"track.pad.stiffness": 2.0e8, "track.pad.loss_factor": 0.3}``. Hydra is not run again
        (about 50-100 ms a call); the changed configuration is validated (well under a
        millisecond) and the study's :meth:`~railfw.interfaces.Study.prepare` checks what it reads,
        as for :func:`prepare`. A key this configuration does not have is refused
        (:class:`~railfw.errors.ConfigError`): structural changes (another rail model, a config
        group) go through :func:`compose`.
        """
        from railfw.params import replaced

        return prepare(replaced(self.config, values))

    def run(self, progress: bool = False) -> Any:
        """:func:`run_study` of this prepared study."""
        return run_study(self, progress=progress)


def prepare(cfg: Any) -> PreparedStudy:
    """Validate ``cfg`` (DictConfig or mapping) once and prepare its study's plan; compute nothing.

    Every check runs here (:func:`railfw.config.validation.validate`: unknown keys, run settings,
    the study's capability flags; then the study's own :meth:`~railfw.interfaces.Study.prepare`);
    errors are :class:`~railfw.errors.ConfigError` naming the offending key.
    """
    from railfw.config.fitted import apply_fitted
    from railfw.config.validation import validate

    plain = apply_fitted(resolved_config(cfg))  # fitted=<file>: a calibration's values in place
    study_node = plain.get("study")
    if not isinstance(study_node, Mapping) or "name" not in study_node:
        raise ConfigError("study.name", None, f"select a study; registered: {', '.join(registry.available('studies'))}")
    validate(plain)
    study = registry.load("studies", str(study_node["name"]), config_key="study.name")()
    return PreparedStudy(plain, study, study.prepare(plain))


def run_study(cfg: Any, progress: bool = False) -> Any:
    """Run the study selected by ``study.name`` and return its :class:`xarray.Dataset`.

    ``cfg``: a configuration (DictConfig or mapping), validated and prepared first by
    :func:`prepare`, or a :class:`PreparedStudy` from it (validated already). No tracking, no
    run directory: the Dataset carries its provenance attributes. Its maps run on ``parallel.backend``
    (joblib, or a Dask cluster: :func:`railfw.parallel.backend.using`, docs/scaling.md).
    """
    from railfw.config.validation import parallel_settings

    prepared = cfg if isinstance(cfg, PreparedStudy) else prepare(cfg)
    kind, address = parallel_settings(prepared.config)
    n_jobs = prepared.config.get("n_jobs")
    with backend.using(kind, address, 1 if n_jobs is None else int(n_jobs)) as cluster:
        if cluster is None:
            _warm_workers_for_a_loop(n_jobs)
        # the numerics' temporaries stay in the heap
        # (docs/performance.md, "Allocator and ufunc buffer (2026-12-17, second stop)")
        allocator.tune()
        ds = prepared.study.compute(prepared.plan, progress=progress)
    from railfw.results.provenance import stamp

    return stamp(ds, prepared.config)


#: studies run in this process with more than one job, per worker count
_PARALLEL_RUNS: dict[int, int] = {}


def _warm_workers_for_a_loop(n_jobs: Any) -> None:
    """From the second parallel study of this process on (a loop: calibration, Monte Carlo, a
    sequential sweep), start the worker pool if it is not running, so that runs of a fraction of a
    second use both cores too (docs/performance.md, "Warm workers for loops"). A single run never
    pays a pool's start-up for a short map (:data:`railfw.parallel.policy.COLD_POOL_BELOW`)."""
    jobs = sweep.effective_jobs(1 if n_jobs is None else int(n_jobs))
    if jobs <= 1:
        return
    _PARALLEL_RUNS[jobs] = _PARALLEL_RUNS.get(jobs, 0) + 1
    if _PARALLEL_RUNS[jobs] >= 2 and not sweep.pool_is_warm(jobs):
        sweep.warm_pool(jobs)
