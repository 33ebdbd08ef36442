"""A roughness spectrum given as a table: config lists or a CSV file (docs/theory/noise.md#1-roughness)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ConfigError
from railfw.interfaces import RoughnessModel
from railfw.kernels.roughness import interpolate_levels
from railfw.parameter_tables import check_keys, number_list, read_csv, strictly_increasing

__all__ = ["TabulatedRoughness", "WAVELENGTH_LIMITS", "LEVEL_LIMITS", "check_table"]

#: plausible roughness wavelengths (m): outside, a unit slip (cm or mm given as m) is assumed
WAVELENGTH_LIMITS = (1e-4, 5.0)
#: plausible band levels (dB re 1 um): -60 dB is 1 nm, 60 dB is 1 mm
LEVEL_LIMITS = (-60.0, 60.0)
#: accepted headers of the wavelength column of a CSV file and their factor to metres
CSV_WAVELENGTH = {"wavelength_m": 1.0, "wavelength_cm": 0.01, "wavelength_mm": 0.001}


def check_table(wavelength: NDArray, level: NDArray, key_wavelength: str, key_level: str,
                raw_wavelength: Any, raw_level: Any) -> None:
    """Validate a roughness table: wavelengths (m) > 0, strictly increasing, plausible; levels plausible."""
    if wavelength.shape != level.shape:
        raise ConfigError(key_level, raw_level, f"{wavelength.size} levels, one per wavelength")
    strictly_increasing(wavelength, key_wavelength, raw_wavelength, "wavelengths (m, shortest first)")
    low, high = WAVELENGTH_LIMITS
    if wavelength[0] < low or wavelength[-1] > high:
        raise ConfigError(key_wavelength, raw_wavelength,
                          f"wavelengths outside the plausible range ({low:g} to {high:g} m); values are in m")
    if np.any(level < LEVEL_LIMITS[0]) or np.any(level > LEVEL_LIMITS[1]):
        raise ConfigError(key_level, raw_level,
                          f"levels outside the plausible range ({LEVEL_LIMITS[0]:g} to {LEVEL_LIMITS[1]:g} dB re 1 um)")


class TabulatedRoughness(RoughnessModel):
    """One-third-octave band roughness levels from a table, interpolated in lg(wavelength).

    Parameters: ``wavelengths`` (m, strictly increasing) and ``levels`` (dB re 1 um), or ``file``:
    a CSV file with the header ``wavelength_m,level_db`` (or ``wavelength_cm`` / ``wavelength_mm``,
    the header names the unit). Beyond the table the end levels are held.
    """

    name: ClassVar[str] = "tabulated"
    description: ClassVar[str] = "roughness levels (dB re 1 um) per wavelength band from config lists or a CSV file"
    reference: ClassVar[str] = "user data"
    parameter_names: ClassVar[tuple[str, ...]] = ("wavelengths", "levels", "file")

    def __init__(self, params: Mapping[str, Any], prefix: str = "roughness") -> None:
        super().__init__(params, prefix)
        check_keys(params, self.parameter_names, prefix)
        lists = params.get("wavelengths") is not None or params.get("levels") is not None
        if params.get("file") is not None:
            if lists:
                raise ConfigError(f"{prefix}.file", params["file"], "either file or wavelengths/levels, not both")
            key = f"{prefix}.file"
            self.wavelength, self.level, _ = read_csv(params["file"], key, CSV_WAVELENGTH, ("level_db",))
            check_table(self.wavelength, self.level, key, key, params["file"], params["file"])
            return
        if not lists:
            raise ConfigError(f"{prefix}.wavelengths", None, "missing; give wavelengths (m) and levels (dB re 1 um), "
                              "or a CSV file")
        self.wavelength = number_list(params, "wavelengths", prefix)
        self.level = number_list(params, "levels", prefix)
        check_table(self.wavelength, self.level, f"{prefix}.wavelengths", f"{prefix}.levels",
                    params.get("wavelengths"), params.get("levels"))

    def spectrum(self, wavelength_bands: NDArray) -> NDArray:
        return interpolate_levels(self.wavelength, self.level, wavelength_bands)
