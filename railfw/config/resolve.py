"""A configuration as a plain dict: resolved, without the ``hydra`` node, errors naming the key."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from typing import Any

from railfw.errors import ConfigError

__all__ = ["resolved_config"]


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
