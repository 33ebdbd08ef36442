"""Registration and contract checks: the entry point loads, ``railfw-plugins`` lists it, the class
fulfils its group's contract (docs/plugins.md, "The conformance suite")."""

from __future__ import annotations

import inspect
from typing import Any

from railfw import registry
from railfw.errors import PluginError
from railfw.interfaces import (
    DamperModel,
    RadiationModel,
    RailModel,
    RoughnessModel,
    Study,
    SupportLaw,
    WheelModel,
)

__all__ = ["CONTRACTS", "ConformanceError", "group_of", "check_registration"]

#: entry-point group -> the contract (base class) its plugins implement
CONTRACTS: dict[str, type] = {
    "railfw.rails": RailModel, "railfw.supports": SupportLaw, "railfw.wheels": WheelModel,
    "railfw.roughness": RoughnessModel, "railfw.radiation": RadiationModel, "railfw.dampers": DamperModel,
    "railfw.studies": Study,
}


class ConformanceError(AssertionError):
    """A plugin breaks its group's contract; the message names the plugin, the check and the numbers."""


def group_of(kind: str) -> str:
    """The entry-point group of ``kind`` (``"rails"`` or ``"railfw.rails"``); ValueError if unknown."""
    group = registry.GROUPS.get(kind, kind)
    if group not in CONTRACTS:
        raise ValueError(f"unknown plugin group {kind!r}; groups: {', '.join(CONTRACTS)}")
    return group


def _fail(group: str, name: str, what: str) -> ConformanceError:
    return ConformanceError(f"{group}:{name}: {what}")


def check_registration(kind: str, name: str) -> type:
    """The class registered as ``name``, after checking that it loads, is listed by ``railfw-plugins``
    (:func:`railfw.registry.describe`) as active, implements every abstract method of its contract
    and declares ``name`` (equal to the entry-point name) and a one-line ``description``."""
    group = group_of(kind)
    names = registry.available(group)
    if name not in names:
        raise _fail(group, name, f"not registered (registered: {', '.join(names) or 'none'}); is the distribution "
                    "installed (pip install -e .) and its [project.entry-points] table right?")
    try:
        cls = registry.load(group, name)
    except PluginError as exc:
        raise _fail(group, name, f"the entry point does not load: {exc}") from exc
    contract = CONTRACTS[group]
    if not (isinstance(cls, type) and issubclass(cls, contract)):
        raise _fail(group, name, f"the entry point gives {cls!r}, not a subclass of "
                    f"railfw.interfaces.{contract.__name__}")
    if inspect.isabstract(cls):
        raise _fail(group, name, f"abstract methods not implemented: {', '.join(sorted(cls.__abstractmethods__))}")
    if getattr(cls, "name", None) != name:
        raise _fail(group, name, f"class attribute name={getattr(cls, 'name', None)!r} differs from the "
                    "entry-point name")
    description = getattr(cls, "description", None)
    if not isinstance(description, str) or not description.strip() or "\n" in description:
        raise _fail(group, name, f"description must be one non-empty line, got {description!r}")
    rows = [row for row in registry.describe(group) if row[0] == name]
    listed = [text for _, _, text in rows]
    if not listed or any(text.startswith(("BROKEN", "REFUSED", "SHADOWS")) for text in listed):
        raise _fail(group, name, f"railfw-plugins lists it as {listed!r}")
    for attribute in ("parameter_names", "ignored_parameter_names", "config_keys"):
        _check_names(group, name, attribute, getattr(cls, attribute, ()))
    return cls


def _check_names(group: str, name: str, attribute: str, value: Any) -> None:
    if value is None and attribute in ("config_keys", "parameter_names") and group in ("railfw.studies",
                                                                                      "railfw.supports"):
        return  # undeclared: allowed for studies and support laws (their keys are then not checked)
    if not (isinstance(value, tuple) and all(isinstance(v, str) and v for v in value)):
        raise _fail(group, name, f"{attribute} must be a tuple of key names, got {value!r}")
