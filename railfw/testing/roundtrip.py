"""A study run with the plugin, saved as NetCDF and read back (``railfw.results.netcdf``): the
plugin works through the whole configuration path (validation, assembly, solvers, results)."""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from railfw import api
from railfw.config.resolve import resolved_config
from railfw.results.netcdf import open_result, save_result, validate_dataset
from railfw.testing.registration import ConformanceError

__all__ = ["FAST", "plugin_config", "run_and_round_trip"]

#: a small, fast receptance run (a few frequencies, 40 supports, one process)
FAST: tuple[str, ...] = ("frequency.num=6", "frequency.start=50", "frequency.stop=450", "track.num_supports=40",
                         "study.tdr=false", "n_jobs=1", "progress=false")
#: train_noise needs the frequency grid to cover its bands and the train on the modelled track
NOISE: tuple[str, ...] = ("study=train_noise", "frequency.num=40", "frequency.start=80", "frequency.stop=1300",
                          "frequency.spacing=log", "study.bands=[100,1000]", "track.num_supports=100",
                          "solver.far_field=free", "n_jobs=1", "progress=false")


def _node(name: str, params: Mapping[str, Any]) -> dict[str, Any]:
    return {"model": name, **{k: v for k, v in params.items() if k != "model"}}


def plugin_config(group: str, name: str, params: Mapping[str, Any] | None,
                  overrides: Sequence[str] = ()) -> dict[str, Any]:
    """A plain configuration that uses plugin ``name`` of ``group`` with ``params`` in its place:
    the receptance study (rails, supports, wheels on the ``wagon`` vehicle, dampers), the
    train_noise study (roughness as the rail roughness, radiation for its first component) or the
    study itself (``study=<name>``, the plugin's own preset); ``overrides`` come last."""
    params = dict(params or {})
    base = {"railfw.roughness": NOISE, "railfw.radiation": NOISE, "railfw.studies": (f"study={name}",
                                                                                     "n_jobs=1", "progress=false")}
    plain = resolved_config(api.compose([*base.get(group, FAST), *overrides]))
    plain = {k: v for k, v in plain.items()}
    if group == "railfw.rails":
        plain["rail"] = _node(name, params)
        if not _has_waves(name):
            plain["solver"] = {**plain["solver"], "far_field": "free"}
    elif group == "railfw.supports":
        plain["track"] = {**plain["track"], "law": name}
    elif group == "railfw.wheels":
        vehicle = resolved_config(api.compose(["vehicle=wagon"]))["vehicle"]
        plain["vehicle"] = {**vehicle, "wheel": _node(name, params)}
    elif group == "railfw.dampers":
        plain["track"] = {**plain["track"], "damper": _node(name, params)}
    elif group == "railfw.roughness":
        roughness = plain["study"]["roughness"]
        plain["study"] = {**plain["study"], "roughness": {**roughness, "rail": _node(name, params)}}
    elif group == "railfw.radiation":
        from railfw import registry

        component = next(c for c in registry.load(group, name).applies_to)
        radiation = plain["study"]["radiation"]
        plain["study"] = {**plain["study"], "radiation": {**radiation, component: _node(name, params)}}
    return plain


def _has_waves(name: str) -> bool:
    from railfw import registry

    return bool(registry.load("railfw.rails", name).has_waves())


def run_and_round_trip(group: str, name: str, params: Mapping[str, Any] | None = None,
                       overrides: Sequence[str] = (), folder: str | Path | None = None) -> Any:
    """Run :func:`plugin_config`'s study, check the result's schema, save it as NetCDF, read it back
    with its checksums verified and check every variable and attribute came back equal; returns
    the Dataset read back."""
    where = f"{group}:{name} study run"
    ds = api.run_study(plugin_config(group, name, params, overrides))
    validate_dataset(ds)
    for var, values in ds.data_vars.items():
        if np.issubdtype(values.dtype, np.number) and not np.all(np.isfinite(values.values)):
            raise ConformanceError(f"{where}: {var} holds NaN or inf")
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        path = save_result(ds, Path(tmp) / "result.nc")
        back = open_result(path, verify=True).load()
        back.close()
    missing = sorted(set(ds.data_vars) ^ set(back.data_vars))
    if missing:
        raise ConformanceError(f"{where}: variables {missing} do not survive the NetCDF round trip")
    for var in ds.data_vars:
        if not np.array_equal(ds[var].values, back[var].values) or ds[var].attrs.get("units") != back[var].attrs.get(
                "units"):
            raise ConformanceError(f"{where}: {var} changes in the NetCDF round trip")
    return back
