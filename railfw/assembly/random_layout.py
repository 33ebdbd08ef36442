"""Random tracks from ``track.random.*``: the distributions and sample k's track.

A variable is ``null`` (not random), ``[lo, hi]`` (the thesis's 2 sin^2 distribution on the
interval, eq. 5.1) or a mapping ``{distribution: <name>, ...}`` with ``sin2`` and ``interval``, or
any continuous ``scipy.stats`` distribution and its parameters (e.g. ``{distribution: truncnorm,
a: -2, b: 2, loc: 0.6, scale: 0.05}``). ``spacing`` is in m; ``ballast_factor``, ``pad_factor``,
``mass_factor`` multiply ``track.ballast.stiffness``, ``track.pad.stiffness``, ``track.sleeper.mass``.
Draws use each sample's own streams (:func:`railfw.kernels.random_track.sample_stream`).
The solve of a sample is the random_track study's (:mod:`railfw.studies.random_track_samples`).

Kept free of xarray and the study so a worker process imports little (like
:mod:`railfw.solvers.chunks`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import plausibility
from railfw.assembly.layout import is_regular, layout_kind, with_mean_far_field
from railfw.errors import ConfigError
from railfw.interfaces import SupportLaw, SupportValues
from railfw.kernels import random_track as rt
from railfw.solvers.base import Attachments, TrackProblem

__all__ = ["Variable", "RandomSpec", "random_spec", "sampling_settings", "RandomTrack", "METHODS", "realisation_sample",
           "random_realisation", "load_realisation"]

METHODS = ("inverse_cdf", "table")
#: random factor -> the SupportValues field it multiplies
_FACTOR_FIELDS = {"ballast_factor": "ballast_stiffness", "pad_factor": "pad_stiffness", "mass_factor": "sleeper_mass"}


@dataclass(frozen=True)
class Variable:
    """One random variable: its distribution (``ppf``, ``mean()``, ``std()``, ``support()``) and a label."""

    name: str
    distribution: Any
    label: str


@dataclass(frozen=True)
class RandomSpec:
    """The random variables of a track, the sampling method and the seed."""

    variables: tuple[Variable, ...]
    method: str
    table_size: int
    seed: int

    def get(self, name: str) -> Variable | None:
        """The variable ``name`` or None (not random)."""
        return next((v for v in self.variables if v.name == name), None)

    def mean(self, name: str, default: float) -> float:
        """Mean of ``name`` (``default`` if not random)."""
        variable = self.get(name)
        return default if variable is None else float(variable.distribution.mean())

    def draw(self, name: str, sample: int, count: int) -> NDArray | None:
        """``count`` draws of ``name`` for sample ``sample`` (None if not random)."""
        variable = self.get(name)
        if variable is None:
            return None
        rng = rt.sample_stream(self.seed, sample, name)
        return rt.draw(variable.distribution.ppf, rng, count, self.method, self.table_size)


def _interval(key: str, raw: Any) -> rt.Sin2:
    if isinstance(raw, str | bytes) or not isinstance(raw, list | tuple) or len(raw) != 2 or any(
        isinstance(v, bool) or not isinstance(v, int | float) for v in raw
    ):
        raise ConfigError(key, raw, "must be an interval [lo, hi] of two numbers")
    lo, hi = float(raw[0]), float(raw[1])
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ConfigError(key, list(raw), "interval bounds must be finite")
    if lo > hi:
        raise ConfigError(key, list(raw), f"interval [lo, hi] with lo = {lo:g} > hi = {hi:g}")
    return rt.Sin2(lo, hi)


def _scipy(key: str, name: str, params: Mapping[str, Any]) -> Any:
    import scipy.stats

    family = getattr(scipy.stats, name, None)
    if not isinstance(family, scipy.stats.rv_continuous):
        raise ConfigError(f"{key}.distribution", name, "must be sin2 or the name of a continuous scipy.stats "
                          "distribution (e.g. uniform, truncnorm, beta)")
    if any(isinstance(v, bool) or not isinstance(v, int | float) for v in params.values()):
        raise ConfigError(key, dict(params), f"parameters of {name} must be numbers")
    try:
        frozen = family(**{k: float(v) for k, v in params.items()})
        mean = float(frozen.mean())
    except (TypeError, ValueError) as error:
        raise ConfigError(key, dict(params), f"not parameters of scipy.stats.{name}: {error}") from None
    if not math.isfinite(mean):
        raise ConfigError(key, dict(params), f"scipy.stats.{name} with these parameters has no finite mean")
    return frozen


def _variable(name: str, raw: Any) -> Variable | None:
    key = f"track.random.{name}"
    if raw is None:
        return None
    if isinstance(raw, Mapping):
        params = dict(raw)
        kind = params.pop("distribution", None)
        if not isinstance(kind, str):
            raise ConfigError(f"{key}.distribution", kind, "missing: sin2 or a scipy.stats name")
        if kind == "sin2":
            extra = set(params) - {"interval"}
            if extra:
                raise ConfigError(f"{key}.{sorted(extra)[0]}", params[sorted(extra)[0]], "sin2 takes only interval")
            dist, label = _interval(f"{key}.interval", params.get("interval")), None
        else:
            dist = _scipy(key, kind, params)
            label = f"scipy.stats.{kind}({', '.join(f'{k}={v:g}' for k, v in params.items())})"
    else:
        dist, label = _interval(key, raw), None
    if label is None:
        label = f"2 sin^2 on [{dist.lo:g}, {dist.hi:g}]"
    lo, hi = (float(b) for b in dist.support())
    if name == "spacing":
        if not lo > 0:
            raise ConfigError(key, raw, f"a spacing distribution reaching {lo:g} m can make two supports coincide "
                              "or cross: its lower bound must be > 0 (use a bounded distribution)")
        reject = plausibility.LIMITS["track.spacing"].reject
        for bound in (lo, hi):
            if math.isfinite(bound) and not reject[0] <= bound <= reject[1]:
                raise ConfigError(key, raw, f"bound {bound:g} m outside the plausible spacing range (between "
                                  f"{reject[0]:g} and {reject[1]:g} m); values are SI units")
    else:
        if lo < 0 or (name == "pad_factor" and not lo > 0):
            sign = "positive" if name == "pad_factor" else "non-negative"
            raise ConfigError(key, raw, f"a {name.replace('_', ' ')} must be {sign} (its distribution reaches {lo:g})")
        for bound in (lo, hi):
            if math.isfinite(bound):
                plausibility.check(key, bound)
    return Variable(name, dist, label)


def random_spec(track: Mapping[str, Any], seed: int) -> RandomSpec:
    """``track.random.*`` validated (naming the key); at least one variable must be random."""
    node = track.get("random")
    if node is None:
        node = {}
    if not isinstance(node, Mapping):
        raise ConfigError("track.random", node, "must be a mapping (spacing, ballast_factor, ...)")
    variables = tuple(v for v in (_variable(name, node.get(name)) for name in rt.VARIABLES) if v is not None)
    if not variables:
        raise ConfigError("track.random.spacing", None, "no random variable set: give track.random.spacing=[lo,hi] "
                          "and/or track.random.ballast_factor (pad_factor, mass_factor)")
    method, size = sampling_settings(node)
    return RandomSpec(variables, method, size, int(seed))


def sampling_settings(node: Mapping[str, Any]) -> tuple[str, int]:
    """``track.random.method`` (default inverse_cdf) and ``track.random.table_size`` (default 100), checked."""
    method = node.get("method") or "inverse_cdf"
    if method not in METHODS:
        raise ConfigError("track.random.method", method, f"must be one of {', '.join(METHODS)}")
    size = node.get("table_size")
    size = 100 if size is None else size
    if isinstance(size, bool) or not isinstance(size, int) or not 2 <= size <= 10**7:
        raise ConfigError("track.random.table_size", size, "must be an integer from 2 to 10^7")
    return str(method), int(size)


# -----------------------------------------------------------------------------------------------
# sample k's track
# -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RandomTrack:
    """The random track of every sample (picklable): sample k's layout and support values, its problem.

    ``base``: per-support values (count N, uniform) the factors multiply; ``uniform_positions``:
    the layout of the non-random spacing (m); ``attachments``: passive wheels standing on the rail
    of every sample (and of the uniform track) at fixed positions from the excitation point, or None.
    """

    spec: RandomSpec
    rail: Any
    law: SupportLaw
    base: SupportValues
    spacing: float
    uniform_positions: NDArray
    excitation: str
    far_field: str
    attachments: Attachments | None = None
    #: rail dampers in every span (:class:`railfw.interfaces.DamperModel`), or None
    damper: Any = None

    def mean_values(self) -> SupportValues:
        """The mean track's support values (count 1)."""
        mean = self.base.mean()
        return mean.replace(**{field: getattr(mean, field) * self.spec.mean(factor, 1.0)
                               for factor, field in _FACTOR_FIELDS.items()})

    def mean_spacing(self) -> float:
        """Mean spacing (m)."""
        return self.spec.mean("spacing", self.spacing)

    def layout(self, sample: int) -> tuple[NDArray, SupportValues]:
        """Sample ``sample``'s support positions (ascending, m) and values (the random region only)."""
        count = self.uniform_positions.size
        spacings = self.spec.draw("spacing", sample, count - 1)
        positions = self.uniform_positions if spacings is None else rt.random_positions(spacings, self.excitation)
        drawn = {field: self.spec.draw(factor, sample, count) for factor, field in _FACTOR_FIELDS.items()}
        return positions, self.base.replace(**{field: np.broadcast_to(getattr(self.base, field), (count,)) * factors
                                               for field, factors in drawn.items() if factors is not None})

    def uniform_layout(self) -> tuple[NDArray, SupportValues]:
        """The uniform track of mean spacing and mean values: positions (m) and per-support values."""
        count = self.uniform_positions.size
        values = SupportValues(*(np.broadcast_to(np.asarray(v).reshape(-1)[:1], (count,)).copy()
                                 for v in self.mean_values().fields().values()))
        return self.uniform_positions, values

    def problem(self, positions: NDArray, values: SupportValues) -> TrackProblem:
        """The track problem of a layout, with the passive wheels; an irregular one gets the mean track as far field."""
        if self.far_field == "periodic" and not is_regular(positions, values):
            positions, values = with_mean_far_field(positions, values, self.mean_spacing(), self.mean_values())
        return TrackProblem(self.rail, self.law, values, positions, "discrete", self.mean_spacing(), self.attachments,
                            self.damper)


# -----------------------------------------------------------------------------------------------
# one realisation of the random track in any study (track.random.sample)
# -----------------------------------------------------------------------------------------------


def realisation_sample(track_node: Mapping[str, Any]) -> int | None:
    """``track.random.sample``: which realisation of the random track a study computes (None: none).

    Sample k of a study is the random_track study's sample k (the same draws of the same seed),
    so a train on one irregular track can be matched with the statistics over many.
    """
    node = track_node.get("random")
    if not isinstance(node, Mapping) or node.get("sample") is None:
        return None
    value = node["sample"]
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 10**9:
        raise ConfigError("track.random.sample", value, "the index of a realisation of the random track: an "
                          "integer >= 0")
    return int(value)


def random_realisation(problem: TrackProblem, track_node: Mapping[str, Any], seed: int, sample: int,
                       excitation: str, far_field: str) -> TrackProblem:
    """Realisation ``sample`` of ``track.random.*`` on the uniform track ``problem`` (discrete, uniform
    layout): its support positions and values as the random_track study's sample ``sample``; with
    the periodic far field continued by the mean track (:meth:`RandomTrack.problem`)."""
    if problem.support != "discrete":
        raise ConfigError("track.support", problem.support, "a random track has discrete supports")
    spec = random_spec(track_node, seed)
    mean_spacing = spec.mean("spacing", problem.spacing)
    if layout_kind(track_node) != "uniform":
        raise ConfigError("track.layout", layout_kind(track_node), "a random track draws its own layout: use "
                          "track.layout=uniform")
    uniform = _uniform_positions(problem.positions.size, mean_spacing, excitation)
    track = RandomTrack(spec, problem.rail, problem.support_law, problem.values, problem.spacing, uniform, excitation,
                        far_field, problem.attachments, problem.damper)
    return track.problem(*track.layout(sample))


def _uniform_positions(count: int, spacing: float, excitation: str) -> NDArray:
    """The uniform layout of ``count`` supports, m (:func:`railfw.assembly.track.support_positions`'s)."""
    if excitation == "midspan":
        return (np.arange(count) - (count - 1) / 2) * spacing
    return (np.arange(count) - (count - 1) // 2) * spacing


def load_realisation(problem: TrackProblem, wheels: Any, settings: Any,
                     track_node: Mapping[str, Any]) -> tuple[TrackProblem, Any]:
    """``problem`` under the static wheel loads (:func:`railfw.assembly.preload.loaded_problem`) and, for
    a realisation of ``track.random.*`` (``track.random.sample``), its random pad and ballast factors
    acting on the preloaded stiffnesses, as in the random_track study (docs/theory/random_track.md,
    "Under load"). Returns the loaded problem and the static state."""
    from railfw.assembly.preload import loaded_problem
    from railfw.assembly.track import build_support_values

    if realisation_sample(track_node) is None or problem.support != "discrete":
        return loaded_problem(problem, wheels, settings)
    nominal = build_support_values(track_node, 1)
    loaded, state = loaded_problem(problem, wheels, settings, configured=nominal)
    count = problem.positions.size
    drawn = problem.values.broadcast(count)
    pad = np.asarray(drawn.pad_stiffness) / float(np.asarray(nominal.pad_stiffness).ravel()[0])
    ballast = np.asarray(drawn.ballast_stiffness) / float(np.asarray(nominal.ballast_stiffness).ravel()[0])
    values = loaded.values.broadcast(count)
    return dataclasses.replace(loaded, values=values.replace(
        pad_stiffness=np.asarray(values.pad_stiffness) * pad,
        ballast_stiffness=np.asarray(values.ballast_stiffness) * ballast)), state
