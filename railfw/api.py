"""In-process entry points: compose a configuration, run a study (no MLflow, no Hydra run dirs)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from railfw import registry
from railfw.errors import ConfigError
from railfw.overrides import screen_overrides

__all__ = ["CONFIG_DIR", "compose", "run_study", "resolved_config"]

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
    """Plain, resolved dict of a config (DictConfig or mapping), without the ``hydra`` node."""
    if isinstance(cfg, Mapping) and not hasattr(cfg, "_metadata"):
        plain = json.loads(json.dumps(dict(cfg), default=str))
    else:
        from omegaconf import OmegaConf

        plain = OmegaConf.to_container(cfg, resolve=True, throw_on_missing=True)
    plain.pop("hydra", None)
    return plain


def run_study(cfg: Any, progress: bool = False) -> Any:
    """Run the study selected by ``study.name`` and return its :class:`xarray.Dataset`.

    All inputs are validated before any computation; errors name the offending config key.
    """
    plain = resolved_config(cfg)
    study_node = plain.get("study")
    if not isinstance(study_node, Mapping) or "name" not in study_node:
        raise ConfigError("study.name", None, f"select a study; registered: {', '.join(registry.available('studies'))}")
    study = registry.load("studies", str(study_node["name"]), config_key="study.name")()
    ds = study.run(plain, progress=progress)
    from railfw.provenance import stamp

    return stamp(ds, plain)
