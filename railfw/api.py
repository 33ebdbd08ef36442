"""In-process entry points: compose a configuration, run a study (no MLflow, no Hydra run dirs)."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from railfw import registry
from railfw.config.overrides import screen_overrides
from railfw.errors import ConfigError
from railfw.parallel import allocator

__all__ = ["CONFIG_DIR", "PreparedStudy", "compose", "prepare", "run_study", "resolved_config"]

#: the project's configuration tree (``conf/`` beside the package)
CONFIG_DIR = Path(__file__).resolve().parent.parent / "conf"


def compose(overrides: Sequence[str] | None = None) -> Any:
    """The composed Hydra configuration (an ``omegaconf.DictConfig``) for CLI-style ``overrides``."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    screen_overrides(list(overrides or []))
    with initialize_config_dir(config_dir=str(CONFIG_DIR), version_base="1.3", job_name="railfw"):
        return hydra_compose(config_name="config", overrides=list(overrides or []))


def resolved_config(cfg: Any) -> dict[str, Any]:
    """Plain, resolved dict of a config (DictConfig or mapping), without the ``hydra`` node.

    Interpolation errors (an unset ``${oc.env:...}``, a recursive reference) and missing values
    (``???``) raise :class:`ConfigError` naming the key.
    """
    if isinstance(cfg, Mapping) and not hasattr(cfg, "_metadata"):
        plain = json.loads(json.dumps(dict(cfg), default=str))
    else:
        from omegaconf import OmegaConf
        from omegaconf.errors import OmegaConfBaseException

        try:
            plain = OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)
        except OmegaConfBaseException as exc:
            key = str(getattr(exc, "full_key", None) or "config")
            reason = str(getattr(exc, "msg", None) or exc).strip().splitlines()[0]
            reason = re.sub(r"^\w+ raised while resolving interpolation: ", "", reason)
            raise ConfigError(key, _raw_value(cfg, key), f"cannot be resolved: {reason}") from None
    if not isinstance(plain, dict):
        raise ConfigError("config", plain, "must be a mapping of config nodes")
    plain.pop("hydra", None)
    return plain


def _raw_value(cfg: Any, key: str) -> Any:
    """The unresolved text of ``key`` (e.g. ``${oc.env:NOPE}``), or None."""
    from omegaconf import OmegaConf

    try:
        parent, _, leaf = key.rpartition(".")
        container = OmegaConf.select(cfg, parent) if parent else cfg
        return OmegaConf.to_container(container, resolve=False).get(leaf)
    except Exception:  # best effort: the key alone is enough to fix it
        return None


@dataclass(frozen=True)
class PreparedStudy:
    """A configuration validated once, with its study and the study's plan (nothing computed yet).

    :func:`run_study` computes it; its plan can be computed again without validating again.
    """

    config: dict[str, Any]
    study: Any
    plan: Any

    @property
    def name(self) -> str:
        """The study's registered name (``study.name``)."""
        return str(self.config["study"]["name"])


def prepare(cfg: Any) -> PreparedStudy:
    """Validate ``cfg`` (DictConfig or mapping) once and prepare its study's plan; compute nothing.

    Every check runs here (:func:`railfw.config.validation.validate`: unknown keys, run settings,
    the study's capability flags; then the study's own :meth:`~railfw.interfaces.Study.prepare`);
    errors are :class:`~railfw.errors.ConfigError` naming the offending key.
    """
    from railfw.config.validation import validate

    plain = resolved_config(cfg)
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
    run directory: the Dataset carries its provenance attributes.
    """
    prepared = cfg if isinstance(cfg, PreparedStudy) else prepare(cfg)
    allocator.tune()  # the numerics' temporaries stay in the heap (docs/performance.md, "Allocator")
    ds = prepared.study.compute(prepared.plan, progress=progress)
    from railfw.results.provenance import stamp

    return stamp(ds, prepared.config)
