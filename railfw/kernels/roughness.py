"""Roughness spectra: wavelength-to-frequency mapping, interpolation, energy sum, contact filters.

Pure functions of arrays (docs/theory/noise.md#1-roughness). Levels are one-third-octave band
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
    """Roughness wavelength lambda = v / f exciting the frequency f at train speed v.

    Parameters
    ----------
    frequency : array_like
        f (Hz, > 0).
    speed : float
        v (m/s).

    Returns
    -------
    ndarray, shape of ``frequency``
        lambda (m).
    """
    return float(speed) / np.asarray(frequency, dtype=float)


def frequency_of(wavelength: ArrayLike, speed: float) -> NDArray[np.float64]:
    """Excitation frequency f = v / lambda (Hz, shape of ``wavelength``) of roughness wavelength ``wavelength``
    lambda (m, > 0, array_like) at train speed ``speed`` v (m/s, float); the inverse of :func:`wavelength_of`."""
    return float(speed) / np.asarray(wavelength, dtype=float)


def interpolate_levels(table_wavelength: ArrayLike, table_level: ArrayLike, wavelength: ArrayLike) -> NDArray:
    """Band levels at wavelengths ``wavelength`` from a table, linear in dB over lg(lambda).

    Beyond either end the end level is held (as the standard tables extend their longest and
    shortest bands).

    Parameters
    ----------
    table_wavelength : array_like, shape (T,)
        Table wavelengths (m), strictly increasing.
    table_level : array_like, shape (T,)
        Band levels L = 10 lg(r_b^2 / r_0^2) (dB re 1 um).
    wavelength : array_like
        Wavelengths to evaluate (m).

    Returns
    -------
    ndarray, shape of ``wavelength``
        Levels (dB re 1 um).
    """
    lam = np.log10(np.asarray(table_wavelength, dtype=float))
    return np.interp(np.log10(np.asarray(wavelength, dtype=float)), lam, np.asarray(table_level, dtype=float))


def combine_levels(*levels: ArrayLike) -> NDArray[np.float64]:
    """Energy sum of uncorrelated roughness levels, 10 lg sum 10^(L_i/10), e.g. wheel + rail.

    Parameters
    ----------
    *levels : array_like, broadcastable
        Levels (dB re 1 um).

    Returns
    -------
    ndarray, broadcast shape
        Combined level (dB re 1 um).
    """
    stacked = np.stack(np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in levels]))
    return 10.0 * np.log10(np.sum(10.0 ** (stacked / 10.0), axis=0))


def _disk(x: NDArray) -> NDArray:
    """[2 J1(x) / x]^2, the squared Fourier transform of a uniform disk (1 at x = 0)."""
    x = np.asarray(x, dtype=float)
    small = np.abs(x) < 1e-6
    safe = np.where(small, 1.0, x)
    from scipy.special import j1  # lazy: docs/performance.md, "Lazy scipy imports"

    return np.where(small, 1.0 - x**2 / 4.0, (2.0 * j1(safe) / safe) ** 2)


def filter_correlated(ka: ArrayLike) -> NDArray[np.float64]:
    """Contact filter |H|^2 of a circular patch (radius a) for roughness uniform across its width.

    The roughness averaged over the patch, r(x) weighted uniformly over the disk, passes the
    wavenumber k with |H(ka)|^2 = [2 J1(ka) / (ka)]^2 (1 at low ka, about 4/(pi (ka)^3) at high ka).
    docs/theory/noise.md#2-contact-filter.

    Parameters
    ----------
    ka : array_like
        Roughness wavenumber k = 2 pi / lambda (1/m) times the contact radius a (m): (-).

    Returns
    -------
    ndarray, shape of ``ka``
        |H|^2 (-).
    """
    return _disk(np.asarray(ka, dtype=float))


def filter_isotropic(ka: ArrayLike, exponent: float = 3.0) -> NDArray[np.float64]:
    """Contact filter |H|^2 of a circular patch for isotropic 2-D roughness (Remington's assumption).

    With the 1-D roughness spectrum S(k) ~ k^-n along the rail (``exponent`` n > 0), the isotropic
    2-D spectrum falls as K^-(n+1); integrating the disk response over the transverse wavenumber
    k tan(psi) gives |H|^2 = int_0^{pi/2} cos^(n-1)(psi) D(ka sec psi) dpsi / int_0^{pi/2} cos^(n-1)(psi) dpsi,
    D(x) = [2 J1(x)/x]^2 (docs/theory/noise.md#2-contact-filter). 400-point Gauss-Legendre in psi.

    Parameters
    ----------
    ka : array_like
        k a (-), as for :func:`filter_correlated`.
    exponent : float, optional
        n (-, > 0).

    Returns
    -------
    ndarray, shape of ``ka``
        |H|^2 (-).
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
    """Radius of the circle equivalent to the Hertz contact of a wheel on a rail head.

    Wheel rolling radius R_w along the rail, rail crown radius R_r across it (both surfaces steel).
    Curvature sums A, B give the equivalent sphere radius R_e = 1 / (2 sqrt(A B)); the contact circle
    of that sphere, a = (3 P R_e / (4 E*))^(1/3) with E* = E / (2 (1 - nu^2)), approximates sqrt(a_x a_y).

    Parameters
    ----------
    load : array_like
        Static wheel load P (N).
    wheel_radius, rail_head_radius : float, optional
        R_w, R_r (m).
    youngs_modulus : float, optional
        E (Pa).
    poisson_ratio : float, optional
        nu (-).

    Returns
    -------
    ndarray, shape of ``load``
        a (m).
    """
    curv_a, curv_b = 0.5 / wheel_radius, 0.5 / rail_head_radius
    radius_e = 1.0 / (2.0 * np.sqrt(curv_a * curv_b))
    e_star = youngs_modulus / (2.0 * (1.0 - poisson_ratio**2))
    return (3.0 * np.asarray(load, dtype=float) * radius_e / (4.0 * e_star)) ** (1.0 / 3.0)
