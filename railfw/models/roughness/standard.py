"""Standard roughness spectra: the ISO 3095 rail limit and the CNOSSOS-EU wheel and rail tables.

Levels in dB re 1 um per one-third-octave wavelength band, listed from the longest band down as
the sources print them; docs/theory/noise.md#standard-spectra gives the sources and the numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.interfaces import RoughnessModel
from railfw.kernels.roughness import interpolate_levels
from railfw.parameter_tables import check_keys, finite_number

__all__ = [
    "ISO3095_WAVELENGTHS", "ISO3095_LIMIT", "CNOSSOS_WAVELENGTHS", "CNOSSOS_WHEEL", "CNOSSOS_RAIL",
    "Iso3095Limit", "CnossosWheel", "CnossosRail",
]

#: one-third-octave wavelength bands (nominal, m) of the ISO 3095:2013 limit, longest first
ISO3095_WAVELENGTHS = np.array([
    0.4, 0.315, 0.25, 0.2, 0.16, 0.125, 0.1, 0.08, 0.063, 0.05, 0.04, 0.0315, 0.025, 0.02, 0.016, 0.0125, 0.01,
    0.008, 0.0063, 0.005, 0.004, 0.00315,
])
#: ISO 3095:2013 (6.2.5, Fig. 2) limit of the rail roughness of a test track, dB re 1 um
ISO3095_LIMIT = np.array([
    17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8,
    -10.4, -11.0,
])
#: wavelength bands (nominal, m) of CNOSSOS-EU Table G-1, 2 m down to 0.8 mm, longest first
CNOSSOS_WAVELENGTHS = np.array([
    2.0, 1.6, 1.25, 1.0, 0.8, 0.63, 0.5, 0.4, 0.315, 0.25, 0.2, 0.16, 0.125, 0.1, 0.08, 0.063, 0.05, 0.04, 0.0315,
    0.025, 0.02, 0.016, 0.0125, 0.01, 0.008, 0.0063, 0.005, 0.004, 0.00315, 0.0025, 0.002, 0.0016, 0.00125, 0.001,
    0.0008,
])
#: CNOSSOS-EU Table G-1 wheel roughness L_r,VEH by tread brake, 1 m down to 0.8 mm (dB re 1 um)
CNOSSOS_WHEEL: dict[str, NDArray] = {
    "cast_iron": np.array([
        2.2, 2.2, 2.2, 2.2, 2.2, 2.2, 2.2, 2.2, 2.4, 0.6, 2.6, 5.8, 8.8, 11.1, 11.0, 9.8, 7.5, 5.1, 3.0, 1.3, 0.2,
        -0.7, -1.2, -1.0, 0.3, 0.2, 1.3, 3.1, 3.1, 3.1, 3.1, 3.1,
    ]),
    "composite": np.array([
        -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.0, -4.3, -4.6, -4.9, -5.2, -6.3, -6.8, -7.2,
        -7.3, -7.3, -7.1, -6.9, -6.7, -6.0, -3.7, -2.4, -2.6, -2.5, -2.5, -2.5, -2.5, -2.5,
    ]),
    "disc": np.array([
        -5.9, -5.9, -5.9, -5.9, -5.9, -5.9, 2.3, 2.8, 2.6, 1.2, 2.1, 0.9, -0.3, -1.6, -2.9, -4.9, -7.0, -8.6, -9.3,
        -9.5, -10.1, -10.3, -10.3, -10.8, -10.9, -9.5, -9.5, -9.5, -9.5, -9.5, -9.5, -9.5,
    ]),
}
#: CNOSSOS-EU Table G-1 rail roughness L_r,TR: E (ISO 3095 limit, very smooth), M (average network)
CNOSSOS_RAIL: dict[str, NDArray] = {
    "E": np.array([
        17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, -5.0,
        -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0, -11.6, -12.2, -12.8, -13.4, -14.0, -14.0,
    ]),
    "M": np.array([
        35.0, 31.0, 28.0, 25.0, 23.0, 20.0, 17.0, 13.5, 10.5, 9.0, 6.5, 5.5, 5.0, 3.5, 2.0, 0.1, -0.2, -0.3, -0.8,
        -3.0, -5.0, -7.0, -8.0, -9.0, -10.0, -12.0, -13.0, -14.0, -15.0, -16.0, -17.0, -18.0, -19.0, -19.0, -19.0,
    ]),
}


class _Standard(RoughnessModel):
    """A fixed table (longest band first) plus an ``offset`` (dB, default 0)."""

    parameter_names: ClassVar[tuple[str, ...]] = ("offset",)

    def __init__(self, params: Mapping[str, Any], prefix: str = "roughness") -> None:
        super().__init__(params, prefix)
        check_keys(params, self.parameter_names, prefix)
        self.offset = finite_number(params, "offset", prefix, 0.0)
        if abs(self.offset) > 60.0:
            raise ConfigError(f"{prefix}.offset", self.offset, "an offset within +-60 dB")
        wavelength, level = self._table()
        self.wavelength, self.level = wavelength[::-1].copy(), level[::-1].copy()

    def _table(self) -> tuple[NDArray, NDArray]:
        raise NotImplementedError

    def spectrum(self, wavelength_bands: NDArray) -> NDArray:
        return interpolate_levels(self.wavelength, self.level, wavelength_bands) + self.offset


class Iso3095Limit(_Standard):
    """Rail roughness limit of ISO 3095:2013 (test track), 0.4 m to 3.15 mm; end levels held beyond."""

    name: ClassVar[str] = "iso3095_limit"
    description: ClassVar[str] = "ISO 3095:2013 rail roughness limit (smooth test track), 0.4 m - 3.15 mm"
    reference: ClassVar[str] = "ISO 3095:2013, 6.2.5, Fig. 2"

    def _table(self) -> tuple[NDArray, NDArray]:
        return ISO3095_WAVELENGTHS, ISO3095_LIMIT


class CnossosWheel(_Standard):
    """Wheel roughness of CNOSSOS-EU by tread brake (``brake``: cast_iron, composite, disc), 1 m to 0.8 mm."""

    name: ClassVar[str] = "cnossos_wheel"
    description: ClassVar[str] = "CNOSSOS-EU wheel roughness by brake type (default cast-iron block tread brakes)"
    reference: ClassVar[str] = "Commission Directive (EU) 2015/996, Appendix G, Table G-1"
    parameter_names: ClassVar[tuple[str, ...]] = ("offset", "brake")

    def __init__(self, params: Mapping[str, Any], prefix: str = "roughness") -> None:
        self.brake = p.choice({"brake": params.get("brake", "cast_iron")}, "brake", tuple(CNOSSOS_WHEEL), prefix)
        super().__init__(params, prefix)

    def _table(self) -> tuple[NDArray, NDArray]:
        return CNOSSOS_WAVELENGTHS[3:], CNOSSOS_WHEEL[self.brake]


class CnossosRail(_Standard):
    """Rail roughness of CNOSSOS-EU, 2 m to 0.8 mm (``condition``: E = the ISO 3095 limit, M average network)."""

    name: ClassVar[str] = "cnossos_rail"
    description: ClassVar[str] = "CNOSSOS-EU rail roughness: E (ISO 3095 limit, extended) or M (average network)"
    reference: ClassVar[str] = "Commission Directive (EU) 2015/996, Appendix G, Table G-1"
    parameter_names: ClassVar[tuple[str, ...]] = ("offset", "condition")

    def __init__(self, params: Mapping[str, Any], prefix: str = "roughness") -> None:
        condition = {"condition": params.get("condition", "M")}
        self.condition = p.choice(condition, "condition", tuple(CNOSSOS_RAIL), prefix)
        super().__init__(params, prefix)

    def _table(self) -> tuple[NDArray, NDArray]:
        return CNOSSOS_WAVELENGTHS, CNOSSOS_RAIL[self.condition]
