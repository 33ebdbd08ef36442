"""Building a study's result Dataset: every variable carries ``units`` and ``long_name``."""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

__all__ = ["data_array"]


def data_array(values: Any, dims: tuple[str, ...], units: str, long_name: str, **attrs: Any) -> xr.DataArray:
    """A DataArray with the mandatory ``units`` and ``long_name`` attributes."""
    return xr.DataArray(np.asarray(values), dims=dims, attrs={"units": units, "long_name": long_name, **attrs})
