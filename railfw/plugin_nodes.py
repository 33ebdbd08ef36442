"""Build a roughness or radiation plugin from its config node ``{model: <name>, <parameters>...}``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from railfw import registry
from railfw.errors import ConfigError, PluginError

__all__ = ["build_plugin"]


def build_plugin(kind: str, node: Any, prefix: str, base: type) -> Any:
    """Instantiate the ``kind`` plugin named by ``node["model"]`` with ``node`` as parameters.

    An unknown name, a missing ``model`` or a class that is not a ``base`` is a ConfigError naming
    ``prefix.model`` and listing the registered names.
    """
    key = f"{prefix}.model"
    if not isinstance(node, Mapping):
        raise ConfigError(prefix, node, f"a config node with model: one of {', '.join(registry.available(kind))}")
    name = node.get("model")
    names = registry.available(kind)
    if not isinstance(name, str) or name not in names:
        raise ConfigError(key, name, f"no {kind} model of that name; registered: {', '.join(names) or 'none'}")
    try:
        cls = registry.load(kind, name, config_key=key)
    except PluginError as exc:
        raise ConfigError(key, name, str(exc)) from None
    if not (isinstance(cls, type) and issubclass(cls, base)):
        raise ConfigError(key, name, f"the registered plugin is not a {base.__name__}")
    return cls(dict(node), prefix)
