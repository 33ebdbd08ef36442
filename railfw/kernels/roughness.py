"""Roughness spectra: wavelength-to-frequency mapping, interpolation, energy sum, contact filters.

Pure functions of arrays (docs/theory/noise.md#roughness). Levels are one-third-octave band
levels L = 10 lg(r_b^2 / r_0^2), r_0 = 1 um, of the roughness r (m) in wavelength bands. A train
at speed v (m/s) turns the wavelength lambda (m) into the frequency f = v / lambda; a one-third
octave wavelength band maps onto a one-third-octave frequency band and keeps its mean square.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "REFERENCE_ROUGHNESS", "wavelength_of", "frequency_of", "interpolate_levels", "combine_levels",
    "filter_correlated", "filter_isotropic", "hertz_contact_radius",
]

#: reference roughness r_0 of the levels, m (1 um)
REFERENCE_ROUGHNESS = 1e-6

_PSI_T, _PSI_W = np.polynomial.legendre.leggauss(400)


def wavelength_of(frequency: ArrayLike, speed: float) -> NDArray[np.float64]:
    """Roughness wavelength lambda = v / f (m) exciting frequency ``frequency`` (Hz) at speed v (m/s)."""
    return float(speed) / np.asarray(frequency, dtype=float)


def frequency_of(wavelength: ArrayLike, speed: float) -> NDArray[np.float64]:
    """Excitation frequency f = v / lambda (Hz) of roughness wavelength ``wavelength`` (m) at speed v (m/s)."""
    return float(speed) / np.asarray(wavelength, dtype=float)


def interpolate_levels(table_wavelength: ArrayLike, table_level: ArrayLike, wavelength: ArrayLike) -> NDArray:
    """Band levels (dB) at wavelengths ``wavelength`` (m) from a table (wavelengths strictly increasing).

    Linear in dB over lg(lambda) between table points; beyond either end the end level is held
    (as the standard tables extend their longest and shortest bands).
    """
    lam = np.log10(np.asarray(table_wavelength, dtype=float))
    return np.interp(np.log10(np.asarray(wavelength, dtype=float)), lam, np.asarray(table_level, dtype=float))


def combine_levels(*levels: ArrayLike) -> NDArray[np.float64]:
    """Energy sum of uncorrelated roughness levels (dB): 10 lg sum 10^(L_i/10), e.g. wheel + rail."""
    stacked = np.stack(np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in levels]))
    return 10.0 * np.log10(np.sum(10.0 ** (stacked / 10.0), axis=0))


def _disk(x: NDArray) -> NDArray:
    """[2 J1(x) / x]^2, the squared Fourier transform of a uniform disk (1 at x = 0)."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < 1e-6
    safe = np.where(small, 1.0, x)
    from scipy.special import j1  # lazy: scipy.special costs 0.25 s of import

    return np.where(small, 1.0 - x**2 / 4.0, (2.0 * j1(safe) / safe) ** 2)


def filter_correlated(ka: ArrayLike) -> NDArray[np.float64]:
    """Contact filter |H|^2 of a circular patch (radius a) for roughness uniform across its width.

    The roughness averaged over the patch, r(x) weighted uniformly over the disk, passes the
    wavenumber k with |H(ka)|^2 = [2 J1(ka) / (ka)]^2 (1 at low ka, about 4/(pi (ka)^3) at high ka).
    """
    return _disk(np.asarray(ka, dtype=float))


def filter_isotropic(ka: ArrayLike, exponent: float = 3.0) -> NDArray[np.float64]:
    """Contact filter |H|^2 of a circular patch for isotropic 2-D roughness (Remington's assumption).

    With the 1-D roughness spectrum S(k) ~ k^-n along the rail (``exponent`` n > 0), the isotropic
    2-D spectrum falls as K^-(n+1); integrating the disk response over the transverse wavenumber
    k tan(psi) gives |H|^2 = int_0^{pi/2} cos^(n-1)(psi) D(ka sec psi) dpsi / int_0^{pi/2} cos^(n-1)(psi) dpsi,
    D(x) = [2 J1(x)/x]^2 (docs/theory/noise.md#contact-filter). 400-point Gauss-Legendre in psi.
    """
    if not exponent > 0:
        raise ValueError("the spectral exponent n of the isotropic filter must be > 0")
    x = np.asarray(ka, dtype=float)
    psi = 0.25 * np.pi * (_PSI_T + 1.0)
    weight = 0.25 * np.pi * _PSI_W * np.cos(psi) ** (exponent - 1.0)
    values = _disk(x[..., None] / np.cos(psi)) @ weight
    return values / np.sum(weight)


def hertz_contact_radius(
    load: ArrayLike, wheel_radius: float = 0.46, rail_head_radius: float = 0.3,
    youngs_modulus: float = 2.1e11, poisson_ratio: float = 0.3,
) -> NDArray[np.float64]:
    """Radius (m) of the circle equivalent to the Hertz contact of a wheel on a rail head at ``load`` (N).

    Wheel rolling radius R_w along the rail, rail crown radius R_r across it (both surfaces steel).
    Curvature sums A, B give the equivalent sphere radius R_e = 1 / (2 sqrt(A B)); the contact circle
    of that sphere, a = (3 P R_e / (4 E*))^(1/3) with E* = E / (2 (1 - nu^2)), approximates sqrt(a_x a_y).
    """
    curv_a, curv_b = 0.5 / wheel_radius, 0.5 / rail_head_radius
    radius_e = 1.0 / (2.0 * np.sqrt(curv_a * curv_b))
    e_star = youngs_modulus / (2.0 * (1.0 - poisson_ratio**2))
    return (3.0 * np.asarray(load, dtype=float) * radius_e / (4.0 * e_star)) ** (1.0 / 3.0)
