"""Whole-configuration checks run before any computation: known keys only, run settings, switches.

:func:`validate` is what :func:`railfw.prepare` (and so :func:`railfw.run_study` and the CLI) calls,
once, on the plain, resolved config. Every key must be read by something: the fixed top-level keys;
the fixed ``solver``, ``tracking`` and ``paths`` keys below; ``vehicle.*``
(:func:`railfw.assembly.vehicle.vehicle_keys`: :data:`~railfw.assembly.vehicle.VEHICLE_KEYS` and
the chosen wheel model's ``wheel.*`` keys); ``rail.*`` by the rail model (``parameter_names``);
``track.*`` by the track builder (:data:`railfw.assembly.track.TRACK_KEYS`) and the support law
(``parameter_names``); ``study.*`` by the study (``config_keys``); ``frequency.*``
(:data:`railfw.assembly.frequency.FREQUENCY_KEYS`). A plugin that declares nothing (None) is not
checked below its node (a debug line says so). An unknown key is refused with the closest valid one.
The study's capability hooks (:meth:`~railfw.interfaces.Study.check_rail_model`,
:attr:`~railfw.interfaces.Study.reads_random_track`) are applied here too.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterable, Mapping
from typing import Any, Literal

from railfw import params as p
from railfw import registry
from railfw.assembly.dampers import check_random_spans
from railfw.assembly.frequency import FREQUENCY_KEYS, check_frequency_node
from railfw.assembly.track import TRACK_KEYS, check_not_random
from railfw.assembly.vehicle import vehicle_keys
from railfw.errors import ConfigError
from railfw.interfaces import RailModel, Study, SupportLaw
from railfw.suggest import closest_key

__all__ = [
    "TOP_LEVEL_KEYS", "REQUIRED_NODES", "SOLVER_KEYS", "TRACKING_KEYS", "PATHS_KEYS", "PROGRESS_SETTINGS",
    "validate", "validate_keys", "tracking_enabled", "progress_setting", "n_jobs", "seed",
    "PARALLEL_KEYS", "parallel_settings",
]

log = logging.getLogger(__name__)

#: every key allowed at the top level of a configuration
TOP_LEVEL_KEYS: tuple[str, ...] = (
    "rail", "track", "study", "frequency", "vehicle", "n_jobs", "seed", "progress", "solver", "paths", "tracking",
    "fitted", "hydra", "parallel",
)
#: top-level nodes of the built-in studies' own (Study.config_nodes) -> the study, for the refusal elsewhere
_STUDY_NODES: dict[str, str] = {"calibration": "calibration"}
#: nodes every study needs (the command line refuses a configuration without one before preparing it)
REQUIRED_NODES: tuple[str, ...] = ("rail", "track", "study", "frequency")
#: ``solver.*`` keys (the one list; a new solver option is added here)
SOLVER_KEYS: tuple[str, ...] = ("name", "far_field", "symmetry")
#: ``tracking.*`` keys (read by the CLI's MLflow tracking)
TRACKING_KEYS: tuple[str, ...] = ("enabled", "uri", "experiment")
#: ``paths.*`` keys
PATHS_KEYS: tuple[str, ...] = ("runs_dir",)
#: ``parallel.*`` keys (the backend of every map: railfw.parallel.backend, docs/scaling.md)
PARALLEL_KEYS: tuple[str, ...] = ("backend", "address")
#: values of ``progress``
PROGRESS_SETTINGS: tuple[str, ...] = ("auto", "true", "false")

_NODE_HINTS = {
    "rail": "e.g. rail=ch5_timoshenko",
    "track": "e.g. track=ch5_ballasted",
    "study": "e.g. study=receptance",
    "frequency": "frequency.start, frequency.stop, frequency.num, frequency.spacing",
}


def _unknown(full: str, value: Any, node_keys: Iterable[str], all_keys: Iterable[str], reader: str) -> ConfigError:
    """The error for an unknown key, with the closest valid key of its node (else of any node)."""
    node_keys = list(node_keys)
    close = closest_key(full, node_keys, all_keys)
    parent = full.rpartition(".")[0]
    siblings = [k for k in node_keys if k.rpartition(".")[0] == parent]
    here = sorted(siblings) or sorted(node_keys)  # the keys beside it, else those of its node
    hint = f"did you mean {close}?" if close else f"valid keys here: {', '.join(here) or 'none'}"
    return ConfigError(full, value, f"unknown key, read by no {reader}; {hint} (a typo would otherwise be ignored)")


def _walk(node: Mapping[str, Any], prefix: str, allowed: tuple[str, ...]) -> list[tuple[str, Any]]:
    """(full key, value) of every entry of ``node`` not covered by the dotted ``allowed`` keys."""
    bad = []
    for key, value in node.items():
        rel = f"{prefix}.{key}" if prefix else str(key)
        if rel in allowed:
            continue
        if any(a.startswith(rel + ".") for a in allowed):
            if isinstance(value, Mapping):
                bad.extend(_walk(value, rel, allowed))
            continue  # a non-mapping where a node belongs: the builder names it
        bad.append((rel, value))
    return bad


def _check(node: Any, name: str, allowed: tuple[str, ...], reader: str, everything: list[str]) -> None:
    if not isinstance(node, Mapping):
        return
    bad = _walk(node, "", allowed)
    if bad:
        rel, value = bad[0]
        raise _unknown(f"{name}.{rel}", value, [f"{name}.{a}" for a in allowed], everything, reader)


def _node(plain: Mapping[str, Any], name: str) -> Mapping[str, Any]:
    node = plain.get(name)
    if node is None:
        raise ConfigError(name, None, f"missing config node; restore it ({_NODE_HINTS[name]})")
    if not isinstance(node, Mapping):
        raise ConfigError(name, node, f"must be a config node (mapping), {_NODE_HINTS[name]}")
    return node


def _declared(obj: Any, attribute: str, where: str) -> tuple[str, ...] | None:
    keys = getattr(obj, attribute, None)
    if keys is None:
        log.debug("%s does not declare %s; its keys are not checked", where, attribute)
        return None
    return tuple(keys)


#: the contract every plugin of a group implements
_CONTRACTS = {"studies": Study, "rails": RailModel, "supports": SupportLaw}


def _plugin(kind: str, name: Any, key: str) -> Any:
    if not isinstance(name, str) or not name:
        raise ConfigError(key, name, f"select one of {', '.join(registry.available(kind)) or 'none installed'}")
    cls = registry.load(kind, name, config_key=key)
    contract = _CONTRACTS[kind]
    if not (isinstance(cls, type) and issubclass(cls, contract)):
        raise ConfigError(key, name, f"the registered plugin is not a railfw.interfaces.{contract.__name__}")
    return cls


def validate_keys(plain: Mapping[str, Any]) -> None:
    """Refuse every key no model, law, study or the framework reads (naming the closest valid key).

    Also refuses missing ``rail``/``track``/``study``/``frequency`` nodes and unknown plugin names
    (:class:`~railfw.errors.PluginError`). Computes nothing.
    """
    study_node = plain.get("study")
    study_cls = None
    if isinstance(study_node, Mapping) and study_node.get("name") is not None:
        study_cls = _plugin("studies", study_node.get("name"), "study.name")
    own_nodes = dict(getattr(study_cls, "config_nodes", None) or {})
    for key, value in plain.items():
        if key not in TOP_LEVEL_KEYS and key not in own_nodes:
            if key in _STUDY_NODES:
                raise ConfigError(str(key), value, f"is read only by study={_STUDY_NODES[key]}; drop it or set "
                                  f"study={_STUDY_NODES[key]}")
            raise _unknown(str(key), value, (*TOP_LEVEL_KEYS, *own_nodes), (*TOP_LEVEL_KEYS, *own_nodes),
                           "part of railfw")
    required = {name: _node(plain, name) for name in REQUIRED_NODES}
    rail, track, study = required["rail"], required["track"], required["study"]

    study_cls = _plugin("studies", study.get("name"), "study.name")
    rail_cls = _plugin("rails", rail.get("model"), "rail.model")
    law_cls = _plugin("supports", track.get("law", "pad_sleeper_ballast"), "track.law")
    study_cls.check_rail_model(rail_cls)  # e.g. the dispersion study needs waveguide matrices

    nodes: dict[str, tuple[tuple[str, ...] | None, str]] = {
        "solver": (SOLVER_KEYS, "solver"),
        "tracking": (TRACKING_KEYS, "tracking option"),
        "paths": (PATHS_KEYS, "path option"),
        "parallel": (PARALLEL_KEYS, "parallel option"),
        "vehicle": (vehicle_keys(plain.get("vehicle")), "vehicle option or wheel model"),
        "frequency": (FREQUENCY_KEYS, "frequency option"),
        "study": (_declared(study_cls, "config_keys", f"study {study_cls.name!r}"), f"{study_cls.name!r} study"),
        **{name: (tuple(keys), f"{study_cls.name!r} study") for name, keys in own_nodes.items()},
    }
    rail_keys = _declared(rail_cls, "parameter_names", f"rail model {rail_cls.name!r}")
    ignored = tuple(rail_cls.ignored_parameter_names)  # read and deliberately unused
    nodes["rail"] = (
        None if rail_keys is None else ("model", *rail_keys, *ignored), f"rail model {rail_cls.name!r}"
    )
    law_keys = _declared(law_cls, "parameter_names", f"support law {law_cls.name!r}")
    nodes["track"] = (
        None if law_keys is None else (*TRACK_KEYS, *law_keys),
        f"track builder or support law {law_cls.name!r}",
    )
    everything = [f"{name}.{key}" for name, (keys, _) in nodes.items() for key in keys or ()]
    if law_keys is None and isinstance(track, Mapping):  # still check the builder's flat keys
        extra = [k for k, v in track.items() if k not in TRACK_KEYS and not isinstance(v, Mapping)]
        if extra:
            raise _unknown(f"track.{extra[0]}", track[extra[0]], [f"track.{k}" for k in TRACK_KEYS], everything,
                           "track builder")
    for name, (keys, reader) in nodes.items():
        if keys is not None:
            _check(plain.get(name), name, keys, reader, everything)
    if not study_cls.reads_random_track and isinstance(track, Mapping):
        check_not_random(track, f"study={study_cls.name}", study_cls.random_realisation)  # else ignored
    if study_cls.reads_random_track and isinstance(track, Mapping):
        check_random_spans(track)  # its track is built without track.random: the dampers against the spacing law
    check_frequency_node(plain.get("frequency"), study_cls.name)  # frequency.values/file: not where a grid of its own
    for name in ("solver", "tracking", "paths", "vehicle", "parallel"):
        if plain.get(name) is not None and not isinstance(plain[name], Mapping):
            raise ConfigError(name, plain[name], f"must be a config node (keys: {', '.join(nodes[name][0] or ())})")


def tracking_enabled(plain: Mapping[str, Any]) -> bool:
    """``tracking.enabled`` (default true): a boolean or the string true/false, else ConfigError."""
    node = plain.get("tracking") or {}
    if not isinstance(node, Mapping):
        raise ConfigError("tracking", node, f"must be a config node (keys: {', '.join(TRACKING_KEYS)})")
    return p.boolean(node, "enabled", "tracking", default=True)


def progress_setting(plain: Mapping[str, Any]) -> bool | Literal["auto"]:
    """``progress``: True, False or ``"auto"`` (show a bar when stderr is a terminal; the default)."""
    value = plain.get("progress", "auto")
    if value is None or (isinstance(value, str) and value.strip().lower() == "auto"):
        return "auto"
    try:
        return p.boolean(plain, "progress")
    except ConfigError:
        raise ConfigError("progress", value, f"must be one of {', '.join(PROGRESS_SETTINGS)}") from None


def n_jobs(plain: Mapping[str, Any]) -> int:
    """``n_jobs``: -1 (all cores) or a count >= 1 of worker processes (default 1)."""
    if plain.get("n_jobs") is None:
        return 1
    value = p.integer(plain, "n_jobs", low=-1, high=1024)
    if value == 0:
        raise ConfigError("n_jobs", 0, "must be -1 (all cores) or a number of processes >= 1")
    return value


def seed(plain: Mapping[str, Any]) -> int:
    """``seed``: an integer >= 0 (default 0) for every random draw of a study."""
    if plain.get("seed") is None:
        return 0
    return p.integer(plain, "seed", low=0, high=2**32 - 1)


#: ``parallel.address``: a Dask scheduler, ``tcp://`` host (name, IPv4 or [IPv6]) and port (``tls://`` needs a
#: security context railfw has no keys for: refused, docs/scaling.md)
_ADDRESS = re.compile(r"(tcp)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9]([A-Za-z0-9.-]*[A-Za-z0-9])?):([0-9]{1,5})")


def parallel_settings(plain: Mapping[str, Any]) -> tuple[str, str | None]:
    """``(parallel.backend, parallel.address)``: ``joblib`` (the default) or ``dask`` (installed),
    and None (a local cluster) or a scheduler's ``tcp://host:port`` (docs/scaling.md)."""
    from railfw.parallel.backend import BACKENDS, DASK_EXTRA, dask_installed

    node = plain.get("parallel") or {}
    if not isinstance(node, Mapping):
        raise ConfigError("parallel", node, f"must be a config node (keys: {', '.join(PARALLEL_KEYS)})")
    backend = p.choice({"backend": "joblib" if node.get("backend") is None else node["backend"]}, "backend",
                       BACKENDS, "parallel")
    address = node.get("address")
    if address is not None:
        match = _ADDRESS.fullmatch(address) if isinstance(address, str) else None
        if isinstance(address, str) and address.startswith("tls://"):
            raise ConfigError("parallel.address", address, "tls:// needs a Dask security context (certificates) "
                              "railfw does not configure: reach the scheduler over tcp:// through an SSH tunnel "
                              "or a private network (docs/scaling.md)")
        if match is None or not 1 <= int(match.group(4)) <= 65535:
            raise ConfigError("parallel.address", address, "a Dask scheduler's tcp://host:port (port 1-65535), "
                              "or null for a local cluster")
        if backend != "dask":
            raise ConfigError("parallel.address", address, "is read by parallel.backend=dask only; set it or drop "
                              "the address")
    if backend == "dask" and not dask_installed():
        raise ConfigError("parallel.backend", backend, f"needs the dask extra: {DASK_EXTRA}")
    return backend, address


def validate(plain: Mapping[str, Any]) -> None:
    """All framework-level checks: :func:`validate_keys`, ``n_jobs``, ``seed``, ``progress``, ``tracking.enabled``,
    ``parallel.*``."""
    validate_keys(plain)
    n_jobs(plain)
    seed(plain)
    progress_setting(plain)
    tracking_enabled(plain)
    parallel_settings(plain)
