"""Parameter checks: a plugin builds from its valid parameters, declares every key it reads, pickles,
and refuses a bad value with one line naming the full key (docs/plugins.md, "Parameters and errors")."""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from railfw.errors import MESSAGE_CHARS, ConfigError, RailfwError
from railfw.testing.registration import ConformanceError

__all__ = ["PREFIXES", "build", "check_declared", "check_pickles", "bad_cases", "check_raises", "check_refused",
           "check_missing"]

#: where each group's parameters live in a configuration (the ``prefix`` an error must name)
PREFIXES: dict[str, str] = {
    "railfw.rails": "rail", "railfw.wheels": "vehicle.wheel", "railfw.roughness": "study.roughness.rail",
    "railfw.radiation": "study.radiation.rail", "railfw.dampers": "track.damper",
}
#: keys besides ``parameter_names`` that a group's constructor receives (read by the base class)
FRAMEWORK_KEYS: dict[str, tuple[str, ...]] = {"railfw.dampers": ("offsets",)}


def build(group: str, cls: type, params: Mapping[str, Any]) -> Any:
    """An instance of ``cls`` the way railfw builds one of its group from the config node ``params``.

    Rails and wheels get the node without ``model`` (``cls(params)``); roughness, radiation and
    dampers get the node with ``model`` and the prefix naming it (``cls(node, prefix)``).
    """
    node = {k: v for k, v in params.items() if k != "model"}
    if group in ("railfw.rails", "railfw.wheels"):
        return cls(node)
    return cls({"model": cls.name, **node}, PREFIXES[group])


def check_declared(group: str, cls: type, params: Mapping[str, Any]) -> None:
    """Every key of the valid ``params`` is declared, so the config validator lets it through."""
    declared = {*getattr(cls, "parameter_names", ()), *getattr(cls, "ignored_parameter_names", ()),
                *FRAMEWORK_KEYS.get(group, ()), "model"}
    undeclared = sorted(str(key) for key in params if key not in declared)
    if undeclared:
        raise ConformanceError(f"{group}:{cls.name}: keys {undeclared} are read but not in parameter_names or "
                               "ignored_parameter_names (a configuration holding them would be refused)")


def check_pickles(instance: Any) -> Any:
    """The instance survives pickling (solves run in worker processes); returns the copy."""
    try:
        return pickle.loads(pickle.dumps(instance))
    except Exception as exc:  # noqa: BLE001 - any failure is the finding
        raise ConformanceError(f"{type(instance).__name__}: instances must pickle (worker processes): {exc!r}") from exc


def bad_cases(params: Mapping[str, Any], extra: Mapping[str, Iterable[Any]] | None = None) -> list[tuple[str, Any]]:
    """(key, bad value) pairs: NaN and a word for every numeric parameter, NaNs and a word for every
    list of numbers, plus the author's ``extra``."""
    cases: list[tuple[str, Any]] = []
    for key, value in params.items():
        if key == "model":
            continue
        if _number(value):
            cases += [(str(key), math.nan), (str(key), "not a number")]
        elif isinstance(value, list | tuple) and value and all(_number(v) for v in value):
            cases += [(str(key), [math.nan] * len(value)), (str(key), "not a list")]
    for key, values in (extra or {}).items():
        cases += [(str(key), value) for value in values]
    return cases


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_message(where: str, exc: BaseException, full_key: str) -> None:
    if not isinstance(exc, RailfwError):
        raise ConformanceError(f"{where}: raised {type(exc).__name__}({exc}) instead of a railfw.errors.RailfwError "
                               "(ConfigError naming the key)") from exc
    text = str(exc)
    if "\n" in text or len(text) > MESSAGE_CHARS:
        raise ConformanceError(f"{where}: the error must be one line of at most {MESSAGE_CHARS} characters: {text!r}")
    if full_key not in text:
        raise ConformanceError(f"{where}: the error does not name the key {full_key}: {text!r}")
    if isinstance(exc, ConfigError) and not str(exc.key).startswith(full_key):
        raise ConformanceError(f"{where}: ConfigError.key={exc.key!r} is not {full_key} (or a key below it)")


def check_raises(where: str, call: Callable[[], Any], full_key: str) -> None:
    """``call()`` raises a one-line RailfwError naming ``full_key`` (``where`` describes the input)."""
    try:
        call()
    except Exception as exc:  # noqa: BLE001 - the kind of exception is what is checked
        _check_message(where, exc, full_key)
        return
    raise ConformanceError(f"{where}: accepted; bad input must be refused before computing (ConfigError)")


def check_refused(make: Callable[[Mapping[str, Any]], Any], params: Mapping[str, Any], key: str, value: Any,
                  full_key: str) -> None:
    """``make(params with key=value)`` raises a one-line RailfwError naming ``full_key``."""
    check_raises(f"{full_key}={value!r}", lambda: make({**params, key: value}), full_key)


def check_missing(make: Callable[[Mapping[str, Any]], Any], params: Mapping[str, Any], key: str,
                  full_key: str) -> None:
    """Without ``key`` the plugin either builds (the key has a default) or raises a RailfwError naming it."""
    try:
        make({k: v for k, v in params.items() if k != key})
    except Exception as exc:  # noqa: BLE001
        _check_message(f"{full_key} missing", exc, full_key)
