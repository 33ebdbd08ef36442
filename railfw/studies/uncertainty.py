"""Uncertainty of a study's levels: Monte Carlo over uncertain configuration values (``study.uncertainty``).

A study that declares :attr:`~railfw.interfaces.Study.uncertainty_outputs` takes

    study.uncertainty: {samples: 200, quantiles: [0.05, 0.5, 0.95],
                        parameters: {track.pad.stiffness: {distribution: lognorm, s: 0.2},
                                     track.ballast.stiffness: {distribution: uniform, loc: 0.7, scale: 0.6,
                                                               relative: true}}}

Each parameter is any numeric value of the configuration, drawn from a ``scipy.stats`` distribution
(its shape parameters, ``loc`` and ``scale`` as scipy names them). ``relative: true``: the draw is a
factor on the configured (nominal) value; otherwise the draw is the value, with ``loc`` defaulting to
the nominal value, and for ``lognorm`` ``scale`` (its median) defaulting to it. Sample k's values come
from ``SeedSequence(seed, spawn_key=(k, 16 + j))`` for parameter j (the random track's scheme,
docs/theory/random_track.md), so a sample is the same whoever computes it and however many there are;
the samples are mapped over the processes by the one map policy, each preparing its study plan from
the replaced configuration (no composition) and keeping only the declared outputs. The study's
Dataset gets, per output V, ``V_samples`` (sample, ...), ``V_quantiles`` (quantile, ...), ``V_mean``
and ``V_std``, and the drawn values ``uncertainty_value`` (sample, uncertain_parameter). A
``track.random.*`` law among the parameters makes sample k compute realisation k of that random
track (``track.random.sample``; its column of ``uncertainty_value`` is k). docs/uncertainty.md.
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.parallel import policy
from railfw.studies.dataset import data_array

__all__ = ["UncertaintySpec", "UNCERTAINTY_KEYS", "PARAMETER_KEYS", "uncertainty_spec", "draw", "sample_outputs",
           "with_uncertainty", "SEED_OFFSET", "RANDOM_TRACK_KEYS", "RANDOM_SAMPLE_KEY", "requested",
           "refuse_replaced_under_load", "REPLACED_UNDER_LOAD", "uncertainty_metrics"]

log = logging.getLogger(__name__)

#: keys of ``study.uncertainty``
UNCERTAINTY_KEYS = ("samples", "parameters", "quantiles", "measure", "calibration")
#: keys of one uncertain parameter besides the distribution's own parameters
PARAMETER_KEYS = ("distribution", "relative")
#: spawn-key offset of the uncertain parameters (0-3 are the random track's variables)
SEED_OFFSET = 16
#: the random track's laws that may be uncertain inputs (``track.random.<name>``, a law as that key takes)
RANDOM_TRACK_KEYS = tuple(f"track.random.{name}" for name in ("spacing", "ballast_factor", "pad_factor", "mass_factor"))
#: the key that selects a realisation of the random track; in ``uncertainty_value`` its column is k
RANDOM_SAMPLE_KEY = "track.random.sample"


@dataclass(frozen=True)
class UncertaintySpec:
    """Validated ``study.uncertainty``: the samples, the uncertain keys and their distributions."""

    samples: int
    keys: tuple[str, ...]
    distributions: tuple[tuple[str, dict[str, float], bool], ...]
    nominal: tuple[float, ...]
    quantiles: tuple[float, ...]
    seed: int
    #: the configuration without ``study.uncertainty`` (what each sample replaces values in)
    base: dict[str, Any]
    #: a measure's values (config key -> value), applied on top of every sample for a paired
    #: comparison (the same samples with and without it); None: none
    measure: dict[str, Any] | None = None
    #: a calibration's fitted values as one joint normal in its fitted variables: (keys, mean, the
    #: covariance's Cholesky factor, log flags), or None
    joint: tuple[tuple[str, ...], NDArray, NDArray, NDArray] | None = None
    #: the random track as an uncertain input: ``track.random.*`` laws (full key -> law), sample k
    #: computing realisation k of that random track (``track.random.sample``); empty: none
    random_track: tuple[tuple[str, Any], ...] = ()

    @property
    def all_keys(self) -> tuple[str, ...]:
        """Every uncertain key: the independent parameters, the calibration's, then the random track's
        realisation index (``track.random.sample``)."""
        return (self.keys + (self.joint[0] if self.joint is not None else ())
                + ((RANDOM_SAMPLE_KEY,) if self.random_track else ()))

    def sample_config(self, sample: int) -> dict[str, Any]:
        """The configuration of sample ``sample``: its drawn values and, with a random track, its realisation."""
        values: dict[str, Any] = dict(draw(self, sample))
        if self.random_track:
            values.update({key: law for key, law in self.random_track})
            values[RANDOM_SAMPLE_KEY] = int(sample)
        return p.replaced(self.base, values)


def _calibration_joint(path: Any, base: Mapping[str, Any], keys: tuple[str, ...]) -> tuple[
        tuple[str, ...], NDArray, NDArray, NDArray]:
    """The fitted values of a calibration run's ``result.nc`` as a joint normal in its fitted variables
    (ln x where it fitted ln x): mean, Cholesky factor of the covariance from the standard errors and
    the correlation, log flags (docs/uncertainty.md, "From a calibration")."""
    key = "study.uncertainty.calibration"
    if not isinstance(path, str) or not path:
        raise ConfigError(key, path, "the path of a calibration run's result.nc")
    import os

    if not os.path.isfile(os.path.expanduser(path)):
        raise ConfigError(key, path, "no such file: give a calibration run's result.nc")
    try:
        with xr.open_dataset(os.path.expanduser(path), engine="h5netcdf") as ds:
            if ds.attrs.get("study") != "calibration":
                raise ConfigError(key, path, f"is a {ds.attrs.get('study')!r} result, not a calibration's")
            names = tuple(str(k) for k in ds["parameter"].values)
            fitted = np.asarray(ds["fitted_value"].values, dtype=float)
            error = np.asarray(ds["standard_error"].values, dtype=float)
            corr = np.asarray(ds["correlation"].values, dtype=float)
            log = np.array([s == "log" for s in str(ds.attrs.get("scaling", "")).split(", ")])
    except ConfigError:
        raise
    except Exception as exc:  # not NetCDF, damaged
        raise ConfigError(key, path, f"cannot be read as a railfw result ({type(exc).__name__})") from None
    if log.size != names.__len__():
        raise ConfigError(key, path, "holds no scaling of its parameters (a calibration result of this railfw)")
    twice = sorted(set(names) & set(keys))
    if twice:
        raise ConfigError(f"study.uncertainty.parameters.{twice[0]}", None,
                          "is a fitted value of the calibration already: give it one distribution")
    for name in names:
        try:
            p.value_at(base, name)
        except KeyError:
            raise ConfigError(key, path, f"fitted {name}, which this configuration does not have") from None
    mean = np.where(log, np.log(fitted), fitted)
    sigma = np.where(log, error / fitted, error)
    covariance = corr * np.outer(sigma, sigma)
    values, vectors = np.linalg.eigh(covariance)
    chol = vectors * np.sqrt(np.clip(values, 0.0, None))  # L L^T = covariance, semi-definite allowed
    return names, mean, chol, log


def requested(node: Any) -> bool:
    """True if ``study.uncertainty`` asks for a Monte Carlo: its ``parameters`` or ``calibration`` set
    (the node's other keys alone, e.g. the default ``samples``, leave the run deterministic)."""
    return isinstance(node, Mapping) and (node.get("parameters") is not None or node.get("calibration") is not None)


def uncertainty_spec(cfg: Mapping[str, Any], seed: int) -> UncertaintySpec | None:
    """The checked ``study.uncertainty`` of ``cfg`` (None when it is null)."""
    node = (cfg.get("study") or {}).get("uncertainty")
    if node is None:
        return None
    if not isinstance(node, Mapping):
        raise ConfigError("study.uncertainty", node, "a node {samples, parameters, quantiles}")
    unknown = sorted(set(node) - set(UNCERTAINTY_KEYS))
    if unknown:
        raise ConfigError(f"study.uncertainty.{unknown[0]}", node[unknown[0]], f"the keys are {', '.join(UNCERTAINTY_KEYS)}")
    samples = p.integer({"samples": 200, **node}, "samples", "study.uncertainty", low=2, high=100000)
    quantiles = node.get("quantiles") or [0.05, 0.5, 0.95]
    if (not isinstance(quantiles, list | tuple) or not quantiles
            or any(isinstance(q, bool) or not isinstance(q, int | float) or not 0 < q < 1 for q in quantiles)):
        raise ConfigError("study.uncertainty.quantiles", quantiles, "a list of probabilities strictly between 0 and 1")
    if not requested(node):  # checked above even while off
        if node.get("measure") is not None:
            raise ConfigError("study.uncertainty.measure", node.get("measure"), "a measure is compared over uncertain "
                              "samples: set study.uncertainty.parameters (or .calibration) too")
        return None
    raw = node.get("parameters") or ({} if node.get("calibration") is not None else None)
    if not isinstance(raw, Mapping) or (not raw and node.get("calibration") is None):
        raise ConfigError("study.uncertainty.parameters", raw,
                          "a node {config key: {distribution: <scipy.stats name>, ...}}")
    keys, distributions, nominal, random_track = [], [], [], []
    for key, spec in raw.items():
        key, full = str(key), f"study.uncertainty.parameters.{key}"
        if key.startswith("study.uncertainty"):
            raise ConfigError(full, spec, "the uncertainty cannot be uncertain")
        if key in RANDOM_TRACK_KEYS:  # the random track's law: sample k is its realisation k
            random_track.append((key, spec))
            continue
        if key.startswith("track.random."):
            raise ConfigError(full, spec, f"of the random track only its laws can be uncertain inputs "
                              f"({', '.join(RANDOM_TRACK_KEYS)})")
        try:
            value = p.value_at(cfg, key)
        except KeyError:
            raise ConfigError(full, spec, "no such key in this configuration (no model reads it)") from None
        if value is None and _located(spec):  # a law's default (null) drawn around the location given
            distributions.append(_distribution(spec, full, math.nan))
            keys.append(key)
            nominal.append(math.nan)
            continue
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            hint = (" (a null value takes a distribution with its own location: loc, or scale for lognorm, and "
                    "relative: false)" if value is None else "")
            raise ConfigError(full, spec, f"{key} is {value!r}: only finite numeric values can be uncertain{hint}")
        distributions.append(_distribution(spec, full, float(value)))
        keys.append(key)
        nominal.append(float(value))
    base = {**cfg, "study": {k: v for k, v in cfg["study"].items() if k != "uncertainty"}}
    measure = node.get("measure")
    if measure is not None:
        if not isinstance(measure, Mapping) or not measure:
            raise ConfigError("study.uncertainty.measure", measure, "a node {config key: value} of the measure")
        try:
            p.replaced(base, measure)
        except ConfigError as exc:
            raise ConfigError(f"study.uncertainty.measure.{exc.key}", exc.value, exc.expected) from None
        measure = {str(k): v for k, v in measure.items()}
    joint = None if node.get("calibration") is None else _calibration_joint(node["calibration"], base, tuple(keys))
    spec = UncertaintySpec(samples, tuple(keys), tuple(distributions), tuple(nominal),
                           tuple(float(q) for q in quantiles), int(seed), base, measure, joint, tuple(random_track))
    _check_draws(spec)  # every sample's values, before anything is computed
    if random_track:
        _check_random_track(spec)
    return spec


def _check_draws(spec: UncertaintySpec) -> None:
    """Refuse a distribution whose draws leave a value's range (naming the parameter and the sample):
    outside its plausible range (:data:`railfw.plausibility.LIMITS`), or of the other sign than a
    non-zero nominal value (a stiffness drawn negative)."""
    from railfw import plausibility

    keys = spec.keys + (spec.joint[0] if spec.joint is not None else ())
    nominal = {key: p.value_at(spec.base, key) for key in keys}
    for k in range(spec.samples):
        for key, value in draw(spec, k).items():
            full, limit = f"study.uncertainty.parameters.{key}", plausibility.LIMITS.get(key)
            if spec.joint is not None and key in spec.joint[0]:
                full = "study.uncertainty.calibration"
            if limit is not None and limit.reject is not None and not limit.reject[0] <= value <= limit.reject[1]:
                raise ConfigError(full, value, f"sample {k} draws {key}={value:.4g}, outside its plausible range "
                                  f"({limit.reject[0]:g} to {limit.reject[1]:g} {limit.unit}): narrow or bound the "
                                  "distribution (e.g. lognorm, truncnorm)")
            base = nominal[key]
            if isinstance(base, int | float) and not isinstance(base, bool) and base != 0 and value * base <= 0:
                raise ConfigError(full, value, f"sample {k} draws {key}={value:.4g}, of another sign than its value "
                                  f"{base:g}: use a distribution that stays {'positive' if base > 0 else 'negative'} "
                                  "(e.g. lognorm, or truncnorm)")


#: values the preload laws replace on a loaded track -> what to make uncertain instead
REPLACED_UNDER_LOAD = {
    "track.pad.stiffness": "track.preload.pad_dynamic_ratio (relative) or track.random.pad_factor",
    "track.ballast.stiffness": ("track.preload.ballast_dynamic_coefficient (null by default: give it a loc, or a "
                                "lognorm scale, of about 1.23e7 N^(2/3)/m) or track.random.ballast_factor"),
}


def refuse_replaced_under_load(spec: UncertaintySpec | None) -> None:
    """On a loaded track the preload laws set every pad's and ballast's stiffness: an uncertain (or a
    measure's) ``track.pad.stiffness`` / ``track.ballast.stiffness`` would change nothing; refused
    naming the key and what to make uncertain instead. Called by a study whose track is loaded."""
    if spec is None:
        return
    joint = spec.joint[0] if spec.joint is not None else ()
    for key, instead in REPLACED_UNDER_LOAD.items():
        where = ("study.uncertainty.parameters" if key in spec.keys else "study.uncertainty.calibration"
                 if key in joint else "study.uncertainty.measure" if key in (spec.measure or {}) else None)
        if where is not None:
            raise ConfigError(f"{where}.{key}" if where != "study.uncertainty.calibration" else where, key,
                              f"on this loaded track the preload laws set every support's stiffness, so {key} "
                              f"changes nothing: make {instead} uncertain instead")


def _check_random_track(spec: UncertaintySpec) -> None:
    """The random track's laws, checked as ``track.random.*`` is (naming the uncertain key)."""
    from railfw.assembly.random_layout import random_spec

    try:
        cfg = spec.sample_config(0)
    except ConfigError as exc:
        raise ConfigError(f"study.uncertainty.parameters.{exc.key}", exc.value, exc.expected) from None
    try:
        random_spec(cfg["track"], spec.seed)
    except ConfigError as exc:
        key = exc.key if exc.key.startswith("study.") else f"study.uncertainty.parameters.{exc.key}"
        raise ConfigError(key, exc.value, exc.expected) from None
    if p.value_at(spec.base, RANDOM_SAMPLE_KEY) is not None:
        raise ConfigError(RANDOM_SAMPLE_KEY, p.value_at(spec.base, RANDOM_SAMPLE_KEY),
                          "is chosen per sample (realisation k) when a track.random.* law is an uncertain input: "
                          "drop it")
    if p.value_at(spec.base, "track.layout") not in (None, "uniform"):
        raise ConfigError("study.uncertainty.parameters." + spec.random_track[0][0], spec.random_track[0][1],
                          "a random track draws its own layout: use track.layout=uniform")


def _located(spec: Any) -> bool:
    """True if an uncertain parameter's distribution is absolute and names its own location (``loc``,
    or ``scale`` for lognorm, its median): it can stand for a value that is null by default."""
    if not isinstance(spec, Mapping) or spec.get("relative") is True:
        return False
    return "loc" in spec or (spec.get("distribution") == "lognorm" and "scale" in spec)


def _distribution(spec: Any, key: str, nominal: float) -> tuple[str, dict[str, float], bool]:
    import scipy.stats

    if not isinstance(spec, Mapping) or not isinstance(spec.get("distribution"), str):
        raise ConfigError(key, spec, "a node {distribution: <scipy.stats name>, its parameters, relative: true|false}")
    name = spec["distribution"]
    family = getattr(scipy.stats, name, None)
    if not isinstance(family, scipy.stats.rv_continuous):
        raise ConfigError(f"{key}.distribution", name, "a continuous scipy.stats distribution (norm, lognorm, "
                          "uniform, truncnorm, ...)")
    relative = p.boolean(spec, "relative", key, default=False)
    shapes = {k: v for k, v in spec.items() if k not in PARAMETER_KEYS}
    allowed = {*(family.shapes.split(", ") if family.shapes else ()), "loc", "scale"}
    for k, v in shapes.items():
        if k not in allowed:
            raise ConfigError(f"{key}.{k}", v, f"{name} takes {', '.join(sorted(allowed))}")
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise ConfigError(f"{key}.{k}", v, "a finite number")
    missing = [k for k in (family.shapes.split(", ") if family.shapes else ()) if k not in shapes]
    if missing:
        raise ConfigError(f"{key}.{missing[0]}", None, f"{name} needs its shape parameter{'s' if len(missing) > 1 else ''} "
                          f"{', '.join(missing)} (scipy.stats.{name})")
    kwargs = {k: float(v) for k, v in shapes.items()}
    centre = 1.0 if relative else nominal  # a relative draw is a factor on the nominal value
    if name == "lognorm":
        kwargs.setdefault("scale", centre)  # the median: the nominal value (factor 1)
    else:
        kwargs.setdefault("loc", centre)
    if kwargs.get("scale", 1.0) < 0:
        raise ConfigError(f"{key}.scale", kwargs["scale"], "a scale >= 0")
    return name, kwargs, relative


def draw(spec: UncertaintySpec, sample: int) -> dict[str, float]:
    """The uncertain values of sample ``sample`` (inverse CDF of one uniform per parameter)."""
    import scipy.stats

    values = {}
    for j, (key, (name, kwargs, relative), nominal) in enumerate(zip(spec.keys, spec.distributions, spec.nominal,
                                                                      strict=True)):
        rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(spec.seed,
                                                                         spawn_key=(int(sample), SEED_OFFSET + j))))
        u = rng.random()
        family = getattr(scipy.stats, name)
        if kwargs.get("scale", 1.0) == 0:  # a zero-width distribution: its location exactly
            x = kwargs.get("loc", 0.0)
        else:
            x = float(family.ppf(u, **kwargs))
        value = nominal * x if relative else x
        if not math.isfinite(value):
            raise ConfigError(f"study.uncertainty.parameters.{key}", value, f"a draw of {name} is not finite")
        values[key] = value
    if spec.joint is not None:  # the calibration's joint normal: one standard normal per fitted value
        names, mean, chol, log = spec.joint
        offset = SEED_OFFSET + len(spec.keys)
        z = np.array([scipy.stats.norm.ppf(np.random.Generator(np.random.PCG64(np.random.SeedSequence(
            spec.seed, spawn_key=(int(sample), offset + i)))).random()) for i in range(len(names))])
        t = mean + chol @ z
        values.update({name: float(np.exp(v) if lg else v) for name, v, lg in zip(names, t, log, strict=True)})
    return values


def sample_outputs(study_cls: type, spec: UncertaintySpec, outputs: tuple[str, ...],
                   samples: NDArray) -> list[dict[str, NDArray]]:
    """The declared outputs of the study for each of ``samples`` (one map item: a chunk of samples)."""
    study = study_cls()
    results = []
    logger = logging.getLogger("railfw")
    level = logger.level
    logger.setLevel(logging.ERROR)  # the models' notes, once per sample, are held back
    try:
        for k in np.atleast_1d(samples):
            cfg = spec.sample_config(int(k))
            ds = study.compute(study.prepare(cfg))
            result = {name: np.asarray(ds[name].values) for name in outputs if name in ds}
            if spec.measure is not None:  # the same sample with the measure: a paired comparison
                measured = study.compute(study.prepare(p.replaced(cfg, spec.measure)))
                result.update({f"{name}_measure": np.asarray(measured[name].values) for name in outputs
                               if name in measured})
            results.append(result)
    finally:
        logger.setLevel(level)
    return results


def with_uncertainty(ds: xr.Dataset, study_cls: type, spec: UncertaintySpec, outputs: tuple[str, ...], n_jobs: int,
                     seconds_per_sample: float, progress: bool = False) -> xr.Dataset:
    """``ds`` (the nominal run) with the samples, quantiles, mean and standard deviation of ``outputs``."""
    present = tuple(name for name in outputs if name in ds)
    chunks = policy.map_planned(functools.partial(sample_outputs, study_cls, spec, present), np.arange(spec.samples),
                                policy.per_item_seconds(seconds_per_sample), 0.0, n_jobs, progress,
                                description=f"uncertainty: {spec.samples} samples", unit="samples")
    results = [r for chunk in chunks for r in chunk]
    ds = ds.assign_coords(
        sample=data_array(np.arange(spec.samples), ("sample",), "1", "Monte Carlo sample"),
        quantile=data_array(list(spec.quantiles), ("quantile",), "1", "probability of the quantile"),
        uncertain_parameter=data_array(list(spec.all_keys), ("uncertain_parameter",), "1", "uncertain config key"),
    )
    drawn = np.array([[{**draw(spec, k), RANDOM_SAMPLE_KEY: float(k)}[key] for key in spec.all_keys]
                      for k in range(spec.samples)])
    ds["uncertainty_value"] = data_array(drawn, ("sample", "uncertain_parameter"), "SI", "drawn value of each sample")
    for name in present:
        units, long_name = ds[name].attrs.get("units", "1"), ds[name].attrs.get("long_name", name)
        values = np.stack([r[name] for r in results])
        _statistics(ds, name, values, ds[name].dims, units, long_name, spec.quantiles)
        if spec.measure is not None:
            measured = np.stack([r[f"{name}_measure"] for r in results])
            _statistics(ds, f"{name}_measure", measured, ds[name].dims, units, f"{long_name} with the measure",
                        spec.quantiles)
            _statistics(ds, f"{name}_difference", measured - values, ds[name].dims, units,
                        f"{long_name}: with the measure minus without, sample by sample (paired)", spec.quantiles)
    description = "; ".join(f"{k}: {n}({', '.join(f'{a}={b:g}' for a, b in kw.items())}{', relative' if r else ''})"
                            for k, (n, kw, r) in zip(spec.keys, spec.distributions, strict=True))
    if spec.joint is not None:
        description = "; ".join(filter(None, [description, f"{', '.join(spec.joint[0])}: joint normal of a calibration"]))
    if spec.random_track:
        laws = ", ".join(f"{key}={law}" for key, law in spec.random_track)
        description = "; ".join(filter(None, [description, f"random track {laws}: sample k its realisation k"]))
    ds.attrs.update(uncertainty_samples=spec.samples, uncertainty_parameters=description)
    if spec.measure is not None:
        ds.attrs["uncertainty_measure"] = ", ".join(f"{k}={v}" for k, v in spec.measure.items())
    return ds


def _statistics(ds: xr.Dataset, name: str, values: NDArray, dims: tuple[str, ...], units: str, long_name: str,
                quantiles: tuple[float, ...]) -> None:
    """``name``_samples, _quantiles, _mean, _std of ``values`` (sample, *dims)."""
    ds[f"{name}_samples"] = data_array(values, ("sample", *dims), units, f"{long_name}, each Monte Carlo sample")
    ds[f"{name}_quantiles"] = data_array(np.quantile(values, list(quantiles), axis=0), ("quantile", *dims), units,
                                         f"{long_name}: quantiles")
    ds[f"{name}_mean"] = data_array(values.mean(axis=0), dims, units, f"{long_name}: mean of the samples")
    ds[f"{name}_std"] = data_array(values.std(axis=0, ddof=1), dims, units,
                                   f"{long_name}: standard deviation of the samples")


def uncertainty_metrics(ds: xr.Dataset, outputs: tuple[str, ...]) -> dict[str, float]:
    """Tracking metrics of a Monte Carlo run: per scalar output (one value, or one per ``component``;
    a ``band`` output at 1 kHz) its quantiles (``<name>_q05_<component>``), standard deviation and,
    with a measure, the mean and standard deviation of the paired difference. Empty without samples."""
    metrics: dict[str, float] = {}
    if "quantile" not in ds.coords:
        return metrics
    percent = [f"q{round(100 * float(q)):02d}" for q in ds["quantile"].values]
    for name in outputs:
        if f"{name}_quantiles" not in ds:
            continue
        for suffix, label in (("", ""), ("_difference", "_difference")):
            if f"{name}{suffix}_quantiles" not in ds:
                continue
            for where, select in _scalar_cells(ds[f"{name}{suffix}_std"]):
                tail = f"_{where}" if where else ""
                if not suffix:
                    quantiles = ds[f"{name}_quantiles"].sel(select)
                    metrics.update({f"{name}_{q}{tail}": float(v) for q, v in zip(percent, quantiles.values,
                                                                                  strict=True)})
                else:
                    metrics[f"{name}{label}_mean{tail}"] = float(ds[f"{name}{suffix}_mean"].sel(select))
                metrics[f"{name}{label}_std{tail}"] = float(ds[f"{name}{suffix}_std"].sel(select))
    return {k: v for k, v in metrics.items() if math.isfinite(v)}


def _scalar_cells(var: xr.DataArray) -> list[tuple[str, dict[str, Any]]]:
    """The cells of ``var`` reported as metrics: itself (no dims), each component, or the 1 kHz band."""
    if not var.dims:
        return [("", {})]
    if var.dims == ("component",):
        return [(str(c), {"component": c}) for c in var["component"].values]
    if var.dims == ("band",) and "band" in var.coords and np.any(np.isclose(var["band"].values, 1000.0)):
        return [("1000Hz", {"band": float(var["band"].values[np.isclose(var["band"].values, 1000.0)][0])})]
    return []
