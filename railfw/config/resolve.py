"""A configuration as a plain dict: resolved, without the ``hydra`` node, errors naming the key.

What is computed and what is recorded differ in two ways (docs/operations.md, "Secrets"): a value
that came from the environment (``${oc.env:X}``, also inside a longer string or through another
interpolation) is computed with its value but recorded as ``<env:X>``, and the user-info of a URI
(``http://user:password@host``) is never recorded. :func:`resolved_config` returns a
:class:`ResolvedConfig`, the resolved dict that also knows its recorded form
(:meth:`ResolvedConfig.recorded`): what the MLflow params and the ``config`` attribute of
``result.nc`` hold.
"""

from __future__ import annotations

import copy
import json
import os
import re
from collections.abc import Iterator, Mapping
from typing import Any

from railfw.errors import ConfigError

__all__ = ["resolved_config", "ResolvedConfig", "strip_userinfo", "ENV_MARK"]

#: how a value taken from the environment variable ``X`` is recorded: ``ENV_MARK.format("X")``
ENV_MARK = "<env:{}>"
#: ``scheme://user-info@``: the scheme is kept, the user-info (up to the last ``@`` of the authority) dropped
_USERINFO = re.compile(r"(?P<scheme>\b[A-Za-z][A-Za-z0-9+.\-]*://)[^/?#\s]*@")
_MARK = re.compile(r"<env:[^<>]*>")


def strip_userinfo(text: str) -> str:
    """``text`` with the user-info (``user:password@``) of every URI in it removed."""
    return _USERINFO.sub(r"\g<scheme>", text) if "@" in text else text


def _stripped(node: Any) -> Any:
    if isinstance(node, dict):
        return {key: _stripped(value) for key, value in node.items()}
    if isinstance(node, list):
        return [_stripped(value) for value in node]
    return strip_userinfo(node) if isinstance(node, str) else node


class ResolvedConfig(dict):
    """The plain, resolved configuration (a dict: what the computation reads), with the values that
    came from the environment (:attr:`env_values`) to record them unresolved.

    The record follows the dict as it is now: an environment value still equal to what was
    resolved is recorded as ``<env:X>``, one changed since (an edited copy) as it is.
    """

    def __init__(self, data: Mapping[str, Any] | None = None,
                 env_values: Mapping[tuple[Any, ...], tuple[Any, Any]] | None = None) -> None:
        super().__init__(data or {})
        #: path of keys (and list indices) -> (the resolved value, its recorded form)
        self.env_values: dict[tuple[Any, ...], tuple[Any, Any]] = dict(env_values or {})

    def recorded(self) -> dict[str, Any]:
        """What to store of this configuration (params, result attributes): a plain dict with the
        environment values as ``<env:X>`` and no URI user-info."""
        out = copy.deepcopy(dict(self))
        for path, (resolved, marked) in self.env_values.items():
            parent = _node(out, path[:-1])
            leaf = path[-1] if path else None
            if leaf is None:
                continue
            try:
                current = parent[leaf]
            except (KeyError, IndexError, TypeError):
                continue
            if _same(current, resolved):
                parent[leaf] = marked
        return _stripped(out)


def resolved_config(cfg: Any) -> ResolvedConfig:
    """Plain, resolved dict of a config (DictConfig or mapping), without the ``hydra`` node.

    Interpolation errors (an unset ``${oc.env:...}``, a recursive reference) and missing values
    (``???``) raise :class:`ConfigError` naming the key. A mapping that is a
    :class:`ResolvedConfig` keeps its environment values (:meth:`ResolvedConfig.recorded`).
    """
    if isinstance(cfg, Mapping) and not hasattr(cfg, "_metadata"):
        plain = json.loads(json.dumps(dict(cfg), default=str))
        env_values = getattr(cfg, "env_values", None) or {}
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
        env_values = _env_values(cfg, plain) if isinstance(plain, dict) else {}
    if not isinstance(plain, dict):
        raise ConfigError("config", plain, "must be a mapping of config nodes")
    plain.pop("hydra", None)
    return ResolvedConfig(plain, {path: value for path, value in env_values.items() if path[:1] != ("hydra",)})


def _env_values(cfg: Any, plain: dict[str, Any]) -> dict[tuple[Any, ...], tuple[Any, Any]]:
    """The leaves of ``cfg`` whose value came from a set environment variable: path -> (resolved,
    recorded). Found by resolving once more with ``oc.env`` answering ``<env:X>`` for every set
    variable ``X``; should that fail (a resolver that cannot take the mark), the leaves whose own
    text reads the environment are recorded as that text."""
    from omegaconf import OmegaConf
    from omegaconf.resolvers import oc

    used: list[str] = []

    def marked(key: str, *default: Any) -> Any:
        if key in os.environ:
            used.append(key)
            return ENV_MARK.format(key)
        return oc.env(key, *default)

    def decode(expr: Any, _parent_: Any, _node_: Any) -> Any:  # ${oc.decode:${oc.env:X}}: the mark as it is
        if isinstance(expr, str) and _MARK.fullmatch(expr):
            return expr
        return oc.decode(expr, _parent_, _node_)

    OmegaConf.register_new_resolver("oc.env", marked, replace=True)
    OmegaConf.register_new_resolver("oc.decode", decode, replace=True)
    try:
        marks = OmegaConf.to_container(cfg, resolve=True)
    except Exception:  # noqa: BLE001 - fall back to the leaves' own text
        marks = None
    finally:  # omegaconf's own, as omegaconf registers them
        OmegaConf.register_new_resolver("oc.env", oc.env, replace=True)
        OmegaConf.register_new_resolver("oc.decode", oc.decode, replace=True)
    if marks is None:
        raw = OmegaConf.to_container(cfg, resolve=False)
        return {path: (value, text) for path, value, text in _pairs(plain, raw)
                if isinstance(text, str) and "oc.env" in text}
    if not used:
        return {}
    return {path: (value, mark) for path, value, mark in _pairs(plain, marks) if not _same(value, mark)}


def _pairs(resolved: Any, other: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any, Any]]:
    """(path, resolved leaf, the other tree's node there), leaf by leaf where the shapes agree."""
    if isinstance(resolved, dict) and isinstance(other, dict) and resolved.keys() == other.keys():
        for key, value in resolved.items():
            yield from _pairs(value, other[key], (*path, key))
    elif isinstance(resolved, list) and isinstance(other, list) and len(resolved) == len(other):
        for i, value in enumerate(resolved):
            yield from _pairs(value, other[i], (*path, i))
    else:
        yield path, resolved, other


def _same(a: Any, b: Any) -> bool:
    if type(a) is not type(b):
        return False
    try:
        return bool(a == b) or (a != a and b != b)  # NaN equals NaN here
    except Exception:  # noqa: BLE001 - e.g. arrays
        return False


def _node(tree: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        try:
            tree = tree[key]
        except (KeyError, IndexError, TypeError):
            return None
    return tree


def _raw_value(cfg: Any, key: str) -> Any:
    """The unresolved text of ``key`` (e.g. ``${oc.env:NOPE}``), or None."""
    from omegaconf import OmegaConf

    try:
        parent, _, leaf = key.rpartition(".")
        container = OmegaConf.select(cfg, parent) if parent else cfg
        return OmegaConf.to_container(container, resolve=False).get(leaf)
    except Exception:  # best effort: the key alone is enough to fix it
        return None
