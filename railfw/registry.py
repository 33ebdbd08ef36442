"""Plugin registry over the entry-point groups of SPEC section 10.

Built-in models register through railfw's own ``pyproject.toml`` in the same groups as
third-party packages, so there is one path for both: a plugin is active because it is installed.
Discovery is cached; :func:`refresh` clears the cache (e.g. after ``pip install`` in a notebook).
A plugin that fails to import is skipped with a warning; two distributions claiming one name warn
and the first one found wins; an unknown name raises :class:`~railfw.errors.PluginError` listing
what is registered.
"""

from __future__ import annotations

import functools
import warnings
from importlib.metadata import EntryPoint, entry_points
from typing import Any

from railfw.errors import PluginError

__all__ = ["GROUPS", "available", "load", "refresh", "describe", "distributions"]

#: short kind -> entry-point group
GROUPS: dict[str, str] = {
    "rails": "railfw.rails",
    "supports": "railfw.supports",
    "wheels": "railfw.wheels",
    "radiation": "railfw.radiation",
    "roughness": "railfw.roughness",
    "studies": "railfw.studies",
}


def _group(kind: str) -> str:
    if kind in GROUPS:
        return GROUPS[kind]
    if kind in GROUPS.values():
        return kind
    raise PluginError(f"unknown plugin kind {kind!r}; kinds: {', '.join(GROUPS)}")


def _distribution(ep: EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return getattr(dist, "name", None) or "unknown distribution"


@functools.cache
def _entry_points(group: str) -> dict[str, EntryPoint]:
    found: dict[str, EntryPoint] = {}
    for ep in entry_points(group=group):
        if ep.name in found and found[ep.name].value != ep.value:
            warnings.warn(
                f"{group}: {ep.name!r} is registered by {_distribution(found[ep.name])} ({found[ep.name].value}) "
                f"and by {_distribution(ep)} ({ep.value}); using the first",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        found.setdefault(ep.name, ep)
    return found


@functools.cache
def _load(group: str, name: str) -> Any:
    ep = _entry_points(group)[name]
    try:
        return ep.load()
    except Exception as exc:  # a broken plugin must not take the framework down
        raise PluginError(f"{group}: plugin {name!r} ({ep.value}) failed to load: {exc}") from exc


def available(kind: str) -> list[str]:
    """Sorted names registered in a group (``"rails"`` or ``"railfw.rails"``)."""
    return sorted(_entry_points(_group(kind)))


def load(kind: str, name: str, config_key: str | None = None) -> Any:
    """The class registered as ``name`` in group ``kind``.

    Raises :class:`PluginError` naming ``config_key`` and the registered names if unknown.
    """
    group = _group(kind)
    names = available(group)
    if name not in names:
        where = f"{config_key}={name!r}" if config_key else repr(name)
        hint = ", ".join(names) or "none"
        raise PluginError(f"{where}: no plugin of that name in {group}; registered: {hint}")
    return _load(group, name)


def describe(kind: str) -> list[tuple[str, str, str]]:
    """(name, source, description) for every plugin in a group; broken plugins say why."""
    group = _group(kind)
    rows = []
    for name, ep in sorted(_entry_points(group).items()):
        try:
            obj = _load(group, name)
            text = getattr(obj, "description", "") or (obj.__doc__ or "").strip().splitlines()[0:1]
            text = text if isinstance(text, str) else " ".join(text)
        except PluginError as exc:
            text = f"BROKEN: {exc.__cause__}"
        rows.append((name, f"{_distribution(ep)}: {ep.value}", text))
    return rows


def distributions() -> dict[str, str]:
    """Name -> version of every distribution that provides plugins in any group."""
    found: dict[str, str] = {}
    for group in GROUPS.values():
        for ep in _entry_points(group).values():
            dist = getattr(ep, "dist", None)
            if dist is not None:
                found[dist.name] = dist.version
    return found


def refresh() -> None:
    """Forget discovered and loaded plugins (call after installing a plugin in a running process)."""
    _entry_points.cache_clear()
    _load.cache_clear()
