"""``track.preload.*`` settings and the loaded track (thesis ch. 4, 7.2; docs/theory/preload.md).

Config glue between the ``track``/``vehicle`` nodes and the pure kernels
(:mod:`railfw.kernels.preload_laws`, :mod:`railfw.kernels.static_beam`) and the support law
:class:`~railfw.models.supports.preloaded.PreloadedPadSleeperBallast`:

- ``track.preload.method``: ``exact`` (beam on the non-linear foundation, eq. 4.5-4.6, 7.1-7.3) or
  ``equivalent_linear`` (eq. 7.4-7.6);
- ``track.preload.domain_length``: m beyond the outer wheels where u = u' = 0 (8 m converged,
  the thesis presets 4 m);
- ``track.preload.ballast``: static ballast class ``soft`` | ``medium`` | ``stiff`` (ch. 4.2.3);
- ``track.preload.pad_dynamic_ratio``: dynamic / static pad stiffness (3.6);
- ``track.preload.pad_table.loads`` (N) / ``.static_stiffness`` (N/m): the pad's static
  load-stiffness table (null: Table 4.1);
- ``track.preload.foundation``: ``varying`` (each support at its own preload, default),
  ``uniform_soft`` (every support unloaded) or ``uniform_stiff`` (every support as the one nearest
  the wheel nearest the excitation point): the thesis's comparison tracks (Fig. 4.11-4.15);
- ``track.preload.bending_stiffness``: E I of the static beam, N m^2; null (default): the rail's,
  :func:`static_bending_stiffness` (the thesis's static beam has EI = 6.4e6 N m^2, ch. 4.3.2);
- ``track.preload.pad_table_file``: the same table from a CSV file (columns preload in N, static
  stiffness in N/m; one header line allowed; a relative path is taken from the working directory; a
  regular UTF-8 text file of at most 16 MB, :func:`railfw.parameter_tables.read_text_file`).

With wheels (``vehicle.wheel_loads``) the discrete track's pad and ballast stiffnesses become the
dynamic stiffnesses at each support's preload (eq. 4.1, 4.10; Table 4.1 x ratio); a continuous
foundation becomes uniform at the preload under the wheel nearest the excitation point (equivalent
linear foundation, eq. 4.8 / 7.4-7.6). Loss factors and sleeper masses are kept, and the solvers
are unchanged.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from railfw import params as p
from railfw.assembly.vehicle import Wheels, check_on_track
from railfw.errors import ConfigError
from railfw.interfaces import RailModel, SupportValues
from railfw.kernels.preload_laws import (
    BALLAST_STATIC_FACTORS,
    CLIP_LOAD,
    PAD_DYNAMIC_RATIO,
    RAIL_WEIGHT,
    SLEEPER_WEIGHT,
    HertzBallast,
    PreloadPad,
    initial_preloads,
)
from railfw.kernels.static_beam import RAIL_BENDING_STIFFNESS, SupportPreloads
from railfw.models.supports.preloaded import PreloadedPadSleeperBallast
from railfw.parameter_tables import numeric_row, read_text_file
from railfw.solvers.base import TrackProblem

__all__ = ["PRELOAD_KEYS", "METHODS", "FOUNDATIONS", "PreloadSettings", "preload_settings", "loaded_problem",
           "DEFAULT_DOMAIN_LENGTH", "static_bending_stiffness", "RAIL_BENDING_STIFFNESS", "BENDING_STIFFNESS_RANGE"]

log = logging.getLogger(__name__)

#: ``track.preload.*`` keys, the one list (part of :data:`railfw.assembly.track.TRACK_KEYS`)
PRELOAD_KEYS: tuple[str, ...] = (
    "preload.method", "preload.domain_length", "preload.ballast", "preload.pad_dynamic_ratio",
    "preload.pad_table.loads", "preload.pad_table.static_stiffness", "preload.pad_table_file",
    "preload.foundation",
    "preload.ballast_static_coefficient", "preload.ballast_dynamic_coefficient",
    "preload.clip_load", "preload.rail_weight", "preload.sleeper_weight", "preload.bending_stiffness",
)
METHODS: tuple[str, ...] = ("exact", "equivalent_linear")
#: ``track.preload.foundation``: the loaded track itself or a uniform one (thesis ch. 4.5.2)
FOUNDATIONS: tuple[str, ...] = ("varying", "uniform_soft", "uniform_stiff")
#: converged domain length, m (support loads balance the wheel load within 0.5 % from 6 m)
DEFAULT_DOMAIN_LENGTH = 8.0
#: accepted ``track.preload.bending_stiffness``, N m^2 (UIC 60: 6.4e6; light rails about 1e6)
BENDING_STIFFNESS_RANGE = (1e3, 1e9)


@dataclass(frozen=True)
class PreloadSettings:
    """Validated ``track.preload.*``: method, domain length (m), static ballast class, pad law, foundation."""

    method: str
    domain_length: float
    ballast: str
    pad: PreloadPad
    foundation: str = "varying"
    #: Hertz coefficients a of k_b = a F^(1/3), N^(2/3)/m: static (None: the ``ballast`` class) and dynamic
    static_coefficient: float | None = None
    dynamic_coefficient: float | None = None
    #: clip load, rail weight per span, half-sleeper weight (N, eq. 4.10)
    clip_load: float = CLIP_LOAD
    rail_weight: float = RAIL_WEIGHT
    sleeper_weight: float = SLEEPER_WEIGHT
    #: ``track.preload.bending_stiffness``, N m^2 (None: the rail's, :func:`static_bending_stiffness`)
    bending_stiffness: float | None = None

    def law(self, ballast: str | None = None) -> PreloadedPadSleeperBallast:
        """The preloaded support law with these settings (``ballast`` overrides the class; an explicit
        ``static_coefficient`` overrides both)."""
        static: str | HertzBallast = ballast or self.ballast
        if self.static_coefficient is not None:
            static = HertzBallast(self.static_coefficient)
        dynamic = HertzBallast(self.dynamic_coefficient) if self.dynamic_coefficient is not None else None
        return PreloadedPadSleeperBallast(
            pad=self.pad, static_ballast=static, dynamic_ballast=dynamic,
            clip_load=self.clip_load, rail_weight=self.rail_weight, sleeper_weight=self.sleeper_weight,
        )


def _pad_file(path: Any, ratio: float) -> PreloadPad:
    key = "track.preload.pad_table_file"
    what = "a CSV file (columns preload N, static stiffness N/m)"
    if not isinstance(path, str) or not path:
        raise ConfigError(key, path, f"a path to {what}")
    text = read_text_file(path, key, what=what)
    try:
        lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
        rows = [[float(x) for x in ln.split(",")] for ln in lines[1:]] if lines and not numeric_row(lines[0]) else \
            [[float(x) for x in ln.split(",")] for ln in lines]
        table = np.asarray(rows, dtype=float)
    except ValueError:
        raise ConfigError(key, path, "numbers in two comma-separated columns (preload N, static stiffness N/m)") from None
    if table.ndim != 2 or table.shape[1] != 2:
        raise ConfigError(key, path, "two comma-separated columns: preload in N, static stiffness in N/m")
    try:
        return PreloadPad(table[:, 0], table[:, 1], ratio)
    except ConfigError as exc:
        column = "preload" if exc.key.endswith("loads") else "static stiffness"
        raise ConfigError(key, path, f"{column} column: {exc.expected}") from None


def _pad(node: Mapping[str, Any], ratio: float) -> PreloadPad:
    table = node.get("pad_table")
    if node.get("pad_table_file") is not None:
        if table is not None:
            raise ConfigError("track.preload.pad_table_file", node["pad_table_file"],
                              "either pad_table or pad_table_file, not both")
        return _pad_file(node["pad_table_file"], ratio)
    if table is None:
        return PreloadPad(dynamic_ratio=ratio)
    if not isinstance(table, Mapping):
        raise ConfigError("track.preload.pad_table", table, "a node with loads (N) and static_stiffness (N/m)")
    try:
        return PreloadPad(table.get("loads"), table.get("static_stiffness"), ratio)
    except (ConfigError, TypeError, ValueError) as exc:
        key = getattr(exc, "key", "pad.loads")
        raise ConfigError(f"track.preload.pad_table.{key.rpartition('.')[2]}", getattr(exc, "value", table),
                          getattr(exc, "expected", str(exc))) from None


def preload_settings(track: Mapping[str, Any]) -> PreloadSettings:
    """``track.preload.*`` validated, defaults filled in (a missing node means all defaults)."""
    node = track.get("preload")
    if node is None:
        node = {}
    if not isinstance(node, Mapping):
        raise ConfigError("track.preload", node, "must be a config node (method, domain_length, ballast, ...)")
    filled = {"method": "exact", "domain_length": DEFAULT_DOMAIN_LENGTH, "ballast": "medium", "foundation": "varying",
              "pad_dynamic_ratio": PAD_DYNAMIC_RATIO, **{k: v for k, v in node.items() if v is not None}}
    method = p.choice(filled, "method", METHODS, "track.preload")
    length = p.positive(filled, "domain_length", "track.preload", low=1.0, high=100.0, unit="m")
    ballast = p.choice(filled, "ballast", tuple(BALLAST_STATIC_FACTORS), "track.preload")
    ratio = p.positive(filled, "pad_dynamic_ratio", "track.preload", low=1.0, high=20.0)
    foundation = p.choice(filled, "foundation", FOUNDATIONS, "track.preload")
    coefficients = {
        key: p.positive(filled, key, "track.preload", low=1e5, high=1e8, unit="N^(2/3)/m") if key in filled else None
        for key in ("ballast_static_coefficient", "ballast_dynamic_coefficient")
    }
    weights = {
        key: p.non_negative(filled, key, "track.preload", high=1e5, unit="N") if key in filled else default
        for key, default in (("clip_load", CLIP_LOAD), ("rail_weight", RAIL_WEIGHT), ("sleeper_weight", SLEEPER_WEIGHT))
    }
    bending = None
    if "bending_stiffness" in filled:
        low, high = BENDING_STIFFNESS_RANGE
        bending = p.positive(filled, "bending_stiffness", "track.preload", low=low, high=high, unit="N m^2")
    return PreloadSettings(
        method, length, ballast, _pad(node, ratio), foundation,
        coefficients["ballast_static_coefficient"], coefficients["ballast_dynamic_coefficient"],
        weights["clip_load"], weights["rail_weight"], weights["sleeper_weight"], bending,
    )


def static_bending_stiffness(rail: RailModel, settings: PreloadSettings) -> float:
    """E I (N m^2) of the static beam under the wheel loads (thesis eq. 4.5, 7.1).

    ``track.preload.bending_stiffness`` if set; else the rail model's ``vertical_bending_stiffness()``
    (Timoshenko: E I; double Timoshenko: E (I_head + I_foot)). A rail model that states none -- a
    lateral model (``multi_beam``: None) or a third-party rail without the method -- gets the UIC 60
    value of the thesis, :data:`RAIL_BENDING_STIFFNESS` = 6.4e6 N m^2 (ch. 4.3.2), with a WARNING
    naming the key that sets it. A value that is not a finite positive number is refused.
    """
    if settings.bending_stiffness is not None:
        return settings.bending_stiffness
    method = getattr(rail, "vertical_bending_stiffness", None)
    value = method() if callable(method) else None
    name = getattr(rail, "name", type(rail).__name__)
    if value is None:
        lateral = getattr(rail, "direction", "vertical") == "lateral"
        why = "is a lateral model" if lateral else "states no vertical_bending_stiffness()"
        log.warning("rail.model=%s %s: the static beam under the wheel loads takes EI = %.4g N m^2 (UIC 60, thesis "
                    "ch. 4.3.2); set track.preload.bending_stiffness to change it", name, why, RAIL_BENDING_STIFFNESS)
        return RAIL_BENDING_STIFFNESS
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) or not np.isfinite(value) \
            or value <= 0:
        raise ConfigError("rail.model", name, f"its vertical_bending_stiffness() gave {value!r}, not a positive E I "
                          "in N m^2; set track.preload.bending_stiffness")
    return float(value)


def _uniform(
    values, state: SupportPreloads, law, index: int | None, relative: bool = False
) -> tuple[Any, SupportPreloads]:
    """Every support at the preloads of support ``index`` of ``state`` (None: unloaded)."""
    f = law.foundation
    if index is None:
        load = 0.0
    else:
        load = float(state.foundation_load[index])
    ones = np.ones(values.count)
    pad, ballast = initial_preloads(load * ones, f.clip_load, f.rail_weight, f.sleeper_weight)
    n = state.pad_preload.size
    uniform = replace(state, foundation_load=np.full(n, load), pad_preload=np.full(n, pad[0]),
                      ballast_preload=np.full(n, ballast[0]))
    return law.preloaded_values(values, pad, ballast, relative), uniform


def _warn_replaced(values: SupportValues, law: PreloadedPadSleeperBallast) -> None:
    """WARNING when ``track.pad.stiffness`` / ``track.ballast.stiffness`` differ from the preload laws'
    unloaded values: on a loaded track the laws set every support's stiffness, the config values are unused."""
    unloaded = law.unloaded_stiffnesses()
    for key, given, law_value, how in (
        ("track.pad.stiffness", values.pad_stiffness, unloaded[0],
         "track.preload.pad_table / pad_table_file / pad_dynamic_ratio"),
        ("track.ballast.stiffness", values.ballast_stiffness, unloaded[1],
         "track.preload.ballast_dynamic_coefficient"),
    ):
        value = float(np.mean(given))
        if abs(value - law_value) > 0.01 * law_value:
            log.warning("loaded track: %s=%.4g N/m is not used; each support's stiffness follows the preload law "
                        "(unloaded %.4g N/m); change it with %s", key, value, law_value, how)


def loaded_problem(problem: TrackProblem, wheels: Wheels, settings: PreloadSettings,
                   configured: SupportValues | None = None) -> tuple[TrackProblem, SupportPreloads]:
    """``problem`` with every support's pad and ballast stiffness at its static preload.

    Discrete supports: each at its own preload (``settings.method``). The periodic far field
    continues the outermost supports, so they should be unloaded: a WARNING says when they carry
    more than 1 % of the largest wheel load. A continuous foundation becomes uniform at the preload
    under the wheel nearest the excitation point, from the equivalent linear foundation (eq. 4.8
    for one wheel, 7.4-7.6 for several; ``settings.method`` does not apply).
    ``settings.foundation`` ``uniform_soft`` / ``uniform_stiff``: every support unloaded / as the
    support nearest the wheel nearest the excitation point (the state records those preloads).
    ``configured``: the support values the configuration gave, where ``problem``'s differ (a random
    track's drawn factors), for the WARNING on stiffnesses the preload laws replace.
    """
    law = settings.law()
    relative = getattr(problem.rail, "direction", "vertical") == "lateral"
    if not relative:
        _warn_replaced(problem.values if configured is None else configured, law)
    bending = static_bending_stiffness(problem.rail, settings)
    if problem.support != "discrete":
        values, state = law.uniform_loaded_values(
            problem.values, wheels.positions, wheels.loads, problem.spacing, 0.0, settings.domain_length,
            bending_stiffness=bending, relative=relative,
        )
        if settings.foundation == "uniform_soft":
            values, state = _uniform(problem.values, state, law, None, relative)
        return replace(problem, values=values), state
    check_on_track(wheels, problem.positions, problem.spacing)
    values, state = law.loaded_values(
        problem.values, problem.positions, wheels.positions, wheels.loads, problem.spacing,
        settings.method, settings.domain_length, bending_stiffness=bending, relative=relative,
    )
    if settings.foundation == "uniform_stiff":
        wheel = wheels.positions[int(np.argmin(np.abs(wheels.positions)))]
        nearest = int(np.argmin(np.abs(problem.positions - wheel)))
        values, state = _uniform(problem.values, state, law, nearest, relative)
    elif settings.foundation == "uniform_soft":
        values, state = _uniform(problem.values, state, law, None, relative)
    outer = np.abs(state.foundation_load[[0, -1]]).max()
    if settings.foundation == "varying" and outer > 0.01 * wheels.loads.max():
        log.warning("loaded track: the outer supports carry %.3g N; the periodic far field continues them "
                    "(raise track.num_supports for an unloaded far track)", outer)
    return replace(problem, values=values), state
