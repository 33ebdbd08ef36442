"""Excitation comparison: the receptance study at mid-span and above a sleeper, side by side.

Thesis Fig. 2.12-2.13 (double beam) and 3.12-3.15 (multiple beam): the same discretely supported
track excited at mid-span and above a sleeper. Each excitation is one plan of
:class:`~railfw.studies.receptance.ReceptanceStudy` (its checks, solvers and variables unchanged;
every plan is prepared before any is computed, and plans on one frequency axis are solved in one
frequency map); the Datasets are concatenated along a new ``excitation`` dimension.

Config: everything the receptance study reads (``study.positions``, ``study.decay_spans``,
``study.tdr``, ``track.*``, ...) plus

- ``study.excitations``: list of ``midspan`` | ``sleeper`` (default ``[midspan, sleeper]``);
  ``study.excitation`` must be left unset (null).

Support layouts follow :func:`railfw.assembly.track.support_positions`: with ``track.num_supports`` = 80
mid-span excitation has 80 supports and excitation above a sleeper 81, as in the thesis (2N and
2N + 1); the Dataset records both in the ``num_supports`` coordinate.

Per-support variables of a loaded track (``support_position``, ``pad_preload``, ``pad_stiffness``,
...) are stored as a contiguous ragged array (CF conventions, sec. 9.3.3): every excitation's
supports one after the other along ``excitation_support``, counted by ``num_supports`` and labelled
by the coordinates ``support_excitation`` (the excitation) and ``support`` (the index from the left
in that layout), so that layouts of different lengths need no NaN padding.
:func:`supports_of` gives one excitation's supports on a ``support`` axis.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import xarray as xr

from railfw.assembly.track import EXCITATIONS
from railfw.errors import ConfigError
from railfw.interfaces import Study
from railfw.studies.dataset import data_array
from railfw.studies.receptance import ReceptancePlan, ReceptanceStudy
from railfw.studies.uncertainty import requested as uncertainty_requested

__all__ = ["ExcitationComparisonStudy", "ComparisonPlan", "DEFAULT_EXCITATIONS", "supports_of"]

DEFAULT_EXCITATIONS = ("midspan", "sleeper")


def _excitations(study: Mapping[str, Any]) -> list[str]:
    raw = study.get("excitations")
    if raw is None:
        return list(DEFAULT_EXCITATIONS)
    if isinstance(raw, str) or not isinstance(raw, list | tuple):
        raise ConfigError("study.excitations", raw, f"must be a list of {', '.join(EXCITATIONS)}")
    values = [str(v) for v in raw]
    if not values or len(set(values)) != len(values) or any(v not in EXCITATIONS for v in values):
        raise ConfigError(
            "study.excitations", list(raw), f"must be a non-empty list of distinct {', '.join(EXCITATIONS)}"
        )
    return values


def _merge_attrs(parts: list[xr.Dataset], excitations: list[str], name: str) -> dict[str, Any]:
    """Attributes of variable ``name``: common values kept, differing ones joined per excitation."""
    attrs = dict(parts[0].variables[name].attrs)
    for key in attrs:
        values = [part.variables[name].attrs.get(key) for part in parts]
        if any(v != values[0] for v in values[1:]):
            attrs[key] = "; ".join(f"{e}: {v}" for e, v in zip(excitations, values, strict=True))
    return attrs


def _stacked(parts: list[xr.Dataset]) -> xr.Dataset | None:
    """The parts' variables stacked on a new leading ``excitation`` axis, the coordinates of the
    first: what ``xr.concat(parts, "excitation", data_vars="all", coords="minimal",
    compat="override", join="exact")`` gives, in one Dataset call (less of a study's serial
    remainder; see docs/performance.md, "Two cores of a shared VM (2026-12-23)"). None unless
    every part has the same variables, dimensions and indexes."""
    first = parts[0]
    names = list(first.data_vars)
    one = first.variables  # Variables, not DataArrays: each ds[name] builds a DataArray
    for part in parts[1:]:
        other = part.variables
        if list(part.data_vars) != names or any(other[n].dims != one[n].dims or other[n].shape != one[n].shape
                                                for n in names):
            return None
        if set(part.indexes) != set(first.indexes) or any(
                not np.array_equal(part.indexes[k], first.indexes[k]) for k in first.indexes):
            return None
    variables = {n: (("excitation", *one[n].dims), np.stack([part.variables[n].values for part in parts]),
                     dict(one[n].attrs))
                 for n in names}
    return xr.Dataset(variables, coords=first.coords, attrs=dict(first.attrs))


def _ragged_supports(parts: list[xr.Dataset], excitations: list[str]) -> xr.Dataset:
    """The parts' per-support variables one layout after the other along ``excitation_support``
    (a contiguous ragged array), with the coordinates ``support_excitation`` and ``support``."""
    names = [str(n) for n, v in parts[0].variables.items() if "support" in v.dims and n != "support"]
    variables: dict[str, Any] = {}
    for name in names:
        one = parts[0].variables[name]
        values = np.concatenate([part.variables[name].transpose("support", ...).values for part in parts])
        dims = ("excitation_support", *(d for d in one.dims if d != "support"))
        variables[name] = (dims, values, dict(one.attrs))
    labels = [e for e, part in zip(excitations, parts, strict=True) for _ in range(part.sizes["support"])]
    index = np.concatenate([np.arange(part.sizes["support"]) for part in parts])
    ragged = xr.Dataset(variables)
    coords = [n for n in names if n in parts[0].coords]
    return ragged.set_coords(coords).assign_coords(
        support_excitation=data_array(labels, ("excitation_support",), "1",
                                      "excitation of the support's layout (a ragged array counted by num_supports)"),
        support=data_array(index, ("excitation_support",), "1", "support index (from the left) in its layout"),
    )


def supports_of(dataset: xr.Dataset, excitation: str) -> xr.Dataset:
    """The per-support variables of one excitation's layout on a ``support`` axis (index from the
    left), from an ``excitation_comparison`` Dataset's ragged ``excitation_support`` axis."""
    if "excitation_support" not in dataset.dims:
        raise KeyError("the Dataset has no per-support variables (an unloaded or continuous track)")
    labels = dataset["support_excitation"].values.astype(str)
    if excitation not in labels:
        raise KeyError(f"no excitation {excitation!r}; the Dataset has {', '.join(dict.fromkeys(labels))}")
    names = [n for n, v in dataset.variables.items() if "excitation_support" in v.dims and n != "support_excitation"]
    part = dataset[names].isel(excitation_support=np.flatnonzero(labels == excitation))
    return part.swap_dims(excitation_support="support").drop_vars("support_excitation", errors="ignore")


@dataclass(frozen=True)
class ComparisonPlan:
    """One prepared receptance plan per excitation, in the order of ``excitations``."""

    excitations: tuple[str, ...]
    plans: tuple[ReceptancePlan, ...]


class ExcitationComparisonStudy(Study):
    """Receptance study for several excitation positions, concatenated along ``excitation``."""

    name: ClassVar[str] = "excitation_comparison"
    description: ClassVar[str] = "receptance study at mid-span and above a sleeper in one Dataset (2.5.3, 3.5.3)"
    config_keys: ClassVar[tuple[str, ...]] = (*ReceptanceStudy.config_keys, "excitations")

    def prepare(self, cfg: Mapping[str, Any]) -> ComparisonPlan:
        """The receptance study's plan for every excitation (each one checked); computes nothing."""
        study = cfg["study"]
        excitations = _excitations(study)
        if study.get("excitation") is not None:
            raise ConfigError("study.excitation", study.get("excitation"),
                              "is not used by the excitation_comparison study; set study.excitations instead")
        if uncertainty_requested(study.get("uncertainty")):
            raise ConfigError("study.uncertainty", study.get("uncertainty"),
                              "is taken by the receptance study (one excitation at a time: study=receptance "
                              "study.excitation=...), not by excitation_comparison")
        single = ReceptanceStudy()
        return ComparisonPlan(tuple(excitations), tuple(single.prepare(self._config(cfg, e)) for e in excitations))

    def compute(self, plan: ComparisonPlan, progress: bool = False) -> xr.Dataset:
        """Every excitation's receptance Dataset, stacked along ``excitation``."""
        single, plans = ReceptanceStudy(), list(plan.plans)
        same_grid = all(np.array_equal(p.frequency, plans[0].frequency) and p.n_jobs == plans[0].n_jobs for p in plans)
        if same_grid:  # one frequency map: each chunk solves every excitation (shared free waves)
            parts = single.compute_many(plans, progress=progress)
        else:
            parts = [single.compute(p, progress=progress) for p in plans]
        return self._combine(parts, list(plan.excitations))

    @staticmethod
    def _config(cfg: Mapping[str, Any], excitation: str) -> dict[str, Any]:
        study = {k: v for k, v in cfg["study"].items() if k != "excitations"}
        return {**cfg, "study": {**study, "name": ReceptanceStudy.name, "excitation": excitation}}

    def _combine(self, parts: list[xr.Dataset], excitations: list[str]) -> xr.Dataset:
        per_support = None
        if all("support" in part.dims for part in parts):  # loaded track: layouts differ in support count
            per_support = _ragged_supports(parts, excitations)
            parts = [part.drop_vars([n for n, v in part.variables.items() if "support" in v.dims]) for part in parts]
        names = [str(n) for n in parts[0].variables]
        attrs = {n: _merge_attrs(parts, excitations, n) for n in names if all(n in part.variables for part in parts)}
        ds = _stacked(parts)
        if ds is None:  # parts that differ in variables or axes: xarray's concatenation (and its errors)
            ds = xr.concat(parts, dim="excitation", data_vars="all", coords="minimal", compat="override",
                           combine_attrs="override", join="exact")
        for n, a in attrs.items():
            if n in ds.variables:
                ds.variables[n].attrs = a
        ds = ds.assign_coords(
            excitation=data_array(
                excitations, ("excitation",), "1", "excitation position (mid-span or above a sleeper)"
            ),
            num_supports=data_array([int(part.attrs["num_supports"]) for part in parts], ("excitation",), "1",
                                    "number of discrete supports (0: continuous foundation)"),
        )
        ds.attrs = {k: v for k, v in parts[0].attrs.items() if k not in ("excitation", "num_supports")}
        if per_support is not None:
            ds = ds.merge(per_support, combine_attrs="override")
        ds.attrs.update(study=self.name, excitation=", ".join(excitations))
        return ds

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """The receptance study's metrics per excitation, prefixed ``<excitation>_``."""
        single = ReceptanceStudy()
        metrics: dict[str, float] = {}
        for excitation in dataset["excitation"].values:
            part = dataset.sel(excitation=excitation)
            metrics.update({f"{excitation}_{k}": v for k, v in single.summary(part).items()})
        return metrics
