"""Result datasets: the declared schema (SPEC section 10), validation, NetCDF I/O.

Every data variable carries ``units`` and ``long_name``. Complex variables are written to NetCDF
as two real variables ``<name>__real`` and ``<name>__imag`` (readable by every NetCDF tool) and
joined again by :func:`open_result`.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["data_array", "validate_dataset", "save_result", "open_result", "config_hash", "VARIABLES"]

#: the fixed result names of SPEC section 10: name -> (dims, units)
VARIABLES: dict[str, tuple[tuple[str, ...], str]] = {
    "receptance": (("frequency",), "m/N"),
    "transfer_receptance": (("position", "frequency"), "m/N"),
    "decay_rate": (("frequency",), "dB/m"),
    "tdr": (("band",), "dB/m"),
}

_REAL, _IMAG = "__real", "__imag"


def data_array(values: Any, dims: tuple[str, ...], units: str, long_name: str, **attrs: Any) -> xr.DataArray:
    """A DataArray with the mandatory ``units`` and ``long_name`` attributes."""
    return xr.DataArray(np.asarray(values), dims=dims, attrs={"units": units, "long_name": long_name, **attrs})


def validate_dataset(ds: xr.Dataset) -> None:
    """Raise ValueError if the dataset breaks the result schema (units, long names, fixed dims).

    The fixed dims are the trailing ones: a study may add leading dims (e.g. ``excitation``).
    """
    problems = []
    for name, var in {**ds.data_vars, **ds.coords}.items():
        for attr in ("units", "long_name"):
            if attr not in var.attrs:
                problems.append(f"{name}: missing attribute {attr!r}")
    for name, (dims, units) in VARIABLES.items():
        if name in ds and (ds[name].dims[-len(dims) :] != dims or ds[name].attrs.get("units") != units):
            problems.append(
                f"{name}: expected dims {dims} and units {units!r}, got {ds[name].dims} {ds[name].attrs.get('units')!r}"
            )
    if "frequency" in ds.coords and ds.coords["frequency"].attrs.get("units") != "Hz":
        problems.append("frequency: units must be 'Hz'")
    if problems:
        raise ValueError("result dataset does not follow the schema: " + "; ".join(problems))


def config_hash(config: Mapping[str, Any]) -> str:
    """Short stable hash of what determines a result's numbers (sorted JSON).

    Hashed: ``rail``, ``track``, ``study``, ``frequency``, ``solver``, ``seed``. Not hashed:
    ``paths``, ``tracking``, ``n_jobs``, ``progress``, ``hydra`` -- runs differing only there share
    a hash. The code revision is recorded beside it (``source_revision`` attribute), not mixed in.
    """
    hashed = ("rail", "track", "study", "frequency", "solver", "seed")
    relevant = {key: config[key] for key in hashed if key in config}
    text = json.dumps(relevant, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def save_result(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to NetCDF-4 at ``path``, complex variables split into real and imaginary parts."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = ds.copy()
    for name in list(out.data_vars):
        var = out[name]
        if np.iscomplexobj(var.values):
            attrs = dict(var.attrs)
            out[name + _REAL] = var.real.assign_attrs(attrs, complex_part="real")
            out[name + _IMAG] = var.imag.assign_attrs(attrs, complex_part="imag")
            out = out.drop_vars(name)
    tmp = path.with_suffix(path.suffix + ".part")
    out.to_netcdf(tmp, engine="h5netcdf")
    tmp.replace(path)  # a half-written file never carries the final name
    return path


def open_result(path: str | Path) -> xr.Dataset:
    """Read a result written by :func:`save_result`, re-joining complex variables."""
    ds = xr.load_dataset(path, engine="h5netcdf")
    for name in [n for n in ds.data_vars if str(n).endswith(_REAL)]:
        base = str(name)[: -len(_REAL)]
        if base + _IMAG in ds:
            attrs = {k: v for k, v in ds[name].attrs.items() if k != "complex_part"}
            ds[base] = (ds[name] + 1j * ds[base + _IMAG]).assign_attrs(attrs)
            ds = ds.drop_vars([name, base + _IMAG])
    return ds
