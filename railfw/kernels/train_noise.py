"""Train-on-track noise arithmetic (thesis ch. 8.3-8.4; docs/theory/train_noise.md): pure functions of arrays.

The train of Fig. 8.2: groups of wheels one wagon length apart; the response window is one wagon
length centred on the central group, sampled at dz = d / per_span (trapezoidal end weights 1/2,
so that a window repeated along the train counts every point once). Uncorrelated wheels add in
mean square (eq. 8.4-8.6): the velocity sums of the train are sum_j |F_j / r|^2 S_j with S_j the
velocity sums per unit force of wheel j.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "train_positions", "window_points", "window_sleepers", "mirror_cases", "band_mean", "band_power",
]

#: positions closer than this (m) count as equal
_RESOLUTION = 1e-9


def train_positions(groups: int, group: ArrayLike, wagon_length: float) -> NDArray[np.float64]:
    """Wheel positions of a train of wheel groups one wagon length apart (Fig. 8.2).

    The central group (``groups`` odd) is centred on z = 0 (Fig. 8.2: 3 groups of 4 wheels, 19.8 m apart).

    Parameters
    ----------
    groups : int
        Number of groups.
    group : array_like, shape (G,)
        Wheel positions within a group, from its centre (m).
    wagon_length : float
        Distance between group centres (m).

    Returns
    -------
    ndarray, shape (groups * G,)
        Wheel positions (m), sorted.
    """
    offsets = (np.arange(groups) - (groups - 1) / 2) * float(wagon_length)
    return np.sort((offsets[:, None] + np.asarray(group, dtype=float)[None, :]).ravel())


def window_points(length: float, spacing: float, per_span: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Points and weights of the window [-length/2, length/2] at dz = spacing / per_span (ch. 8.4.1).

    Each weight is dz, the end points' dz/2 (the window tiles the train), so sum(weights) = length
    when length is a multiple of dz: sum w |v|^2 is the sum |v|^2 dz of eq. 5.8 / ch. 8.4.1.

    Parameters
    ----------
    length : float
        Window length, one wagon length (m).
    spacing : float
        Sleeper spacing d (m).
    per_span : int
        Points per span.

    Returns
    -------
    z, weights : ndarray, shape (P,)
        Positions (m) and trapezoidal weights (m).
    """
    dz = spacing / per_span
    count = int(round(length / dz))
    z = (np.arange(count + 1) - count / 2) * dz
    weights = np.full(z.size, dz)
    weights[[0, -1]] = dz / 2
    return z, weights


def window_sleepers(positions: ArrayLike, length: float) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """Indices and weights of the supports in [-length/2, length/2]: 1, or 1/2 on an end (the window tiles).

    Parameters
    ----------
    positions : array_like, shape (N,)
        Support positions (m).
    length : float
        Window length (m).

    Returns
    -------
    indices : ndarray of intp, shape (S,)
        Supports inside the window.
    weights : ndarray, shape (S,)
        1 or 1/2 (-).
    """
    z = np.asarray(positions, dtype=float)
    half = length / 2
    inside = np.flatnonzero(np.abs(z) <= half + 1e-6)
    weights = np.where(np.abs(np.abs(z[inside]) - half) <= 1e-6, 0.5, 1.0)
    return inside, weights


def mirror_cases(wheels: ArrayLike, loads: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """Wheels to solve and their multiplicities when the train is symmetric about z = 0.

    A wheel at -z with the load of the wheel at +z gives the mirror image of its response, whose
    sum over a symmetric window is the same: only z >= 0 is solved, z > 0 counting twice.

    Parameters
    ----------
    wheels : array_like, shape (W,)
        Wheel positions (m).
    loads : array_like, shape (W,)
        Wheel loads (N) (or any per-wheel value that must mirror).

    Returns
    -------
    indices : ndarray of intp
        Wheels to solve.
    weights : ndarray
        Multiplicity of each (1 or 2); all wheels with weight 1 if the train is not symmetric.
    """
    z = np.asarray(wheels, dtype=float)
    f = np.asarray(loads, dtype=float)
    keys = np.round(z / _RESOLUTION).astype(np.int64)
    lookup = {k: i for i, k in enumerate(keys)}
    mirror = [lookup.get(-k) for k in keys]
    if any(m is None for m in mirror) or not np.array_equal(f, f[np.array(mirror)]):
        return np.arange(z.size), np.ones(z.size)
    keep = np.flatnonzero(z >= -_RESOLUTION / 2)
    return keep, np.where(np.abs(z[keep]) <= _RESOLUTION / 2, 1.0, 2.0)


def band_mean(frequency: ArrayLike, values: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> NDArray[np.float64]:
    """Frequency-integral mean of ``values`` over each band [lower, upper).

    Each narrow-band value carries the width of its frequency step (np.gradient of the grid), so
    linear and logarithmic grids both give (1/B) * integral over the band.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Frequencies (Hz).
    values : array_like, shape (..., F)
        Quantity to average (any unit).
    lower, upper : array_like, shape (B,)
        Band edges (Hz).

    Returns
    -------
    ndarray, shape (..., B)
        Band means, unit of ``values``; NaN for an empty band.
    """
    f = np.asarray(frequency, dtype=float)
    v = np.asarray(values, dtype=float)
    width = np.gradient(f) if f.size > 1 else np.ones(1)
    inside = (f[None, :] >= np.asarray(lower, dtype=float)[:, None]) & (f[None, :] < np.asarray(upper)[:, None])
    weights = inside * width[None, :]  # (B, F)
    total = weights.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.einsum("...f,bf->...b", v, weights) / total


def band_power(velocity_sum: ArrayLike, roughness_rms: ArrayLike, power_per_velocity: ArrayLike) -> NDArray[np.float64]:
    """Sound power per band, P(f_b) <|v/r|^2>_b r_b^2 (ch. 8.4; docs/theory/train_noise.md, section 3).

    Amplitude ratios hold for rms values, so the mean-square velocity is |v/r|^2 r_b^2.

    Parameters
    ----------
    velocity_sum : array_like, shape (..., B)
        Band mean of the summed squared velocity per unit roughness |v/r|^2 ((m/s)^2 per m^2; times
        m for the rail's dz sum).
    roughness_rms : array_like, shape (B,)
        r_b (m).
    power_per_velocity : array_like, shape (B,)
        W per unit mean-square velocity (W/(m/s)^2, per m of rail or per sleeper).

    Returns
    -------
    ndarray, shape (..., B)
        Sound power (W).
    """
    return np.asarray(velocity_sum) * np.asarray(roughness_rms) ** 2 * np.asarray(power_per_velocity)
