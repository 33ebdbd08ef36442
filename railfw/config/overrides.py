"""Screening of command-line overrides at the trust boundary.

Hydra instantiates ``_target_`` nodes (``hydra.callbacks``, launchers, sweepers) and loads config
groups by path, so an override could run arbitrary code or read YAML from anywhere. railfw refuses
overrides that touch ``hydra.callbacks``, ``hydra.searchpath`` or any ``_target_``, and config
group choices naming a path outside ``conf/`` (``..`` or absolute). Presets in ``conf/`` are
trusted code; these checks only cover what is typed (or generated) as overrides.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from railfw.errors import ConfigError

__all__ = ["screen_overrides"]

_REFUSED_PREFIXES = ("hydra.callbacks", "hydra.searchpath")
_SPLIT_CHOICES = re.compile(r"[,\s()\[\]{}'\"]+")


def _split(override: str) -> tuple[str, str]:
    key, _, value = override.partition("=")
    return key.lstrip("+~").strip(), value


def _escapes_conf(value: str) -> bool:
    for choice in filter(None, _SPLIT_CHOICES.split(value)):
        if choice.startswith(("/", "\\", "~")) or ".." in re.split(r"[/\\]", choice) or re.match(r"[A-Za-z]:", choice):
            return True
    return False


def screen_overrides(overrides: Iterable[str]) -> None:
    """Raise :class:`~railfw.errors.ConfigError` for the first override that is refused.

    Command-line options (``-m``, ``--cfg job``) and plain words pass unchecked.
    """
    for override in overrides:
        if override.startswith("-") or ("=" not in override and not override.startswith("~")):
            continue
        group, value = _split(override)
        key = group.replace("/", ".")
        if key == "hydra" or key.startswith(_REFUSED_PREFIXES):
            raise ConfigError(key, value or None, "refused: overrides may not change hydra.callbacks, "
                              "hydra.searchpath or the hydra node (configs are code; edit a trusted preset in conf/)")
        if "_target_" in override:
            raise ConfigError(key, value or None, "refused: overrides may not set _target_ (it names code to run)")
        if "." not in group and _escapes_conf(value):
            raise ConfigError(group, value, f"refused: a config group choice must name a file inside conf/{group}/ "
                              "(no '..', no absolute path)")
