"""One-third-octave bands (IEC 61260-1, base 10) and band averaging of narrow-band spectra.

Exact mid-band frequencies f_m = 1000 * 10^(n/10) Hz, band edges f_m * 10^(+-1/20); a band holds the
frequencies f with lower <= f < upper. A band holding no frequency of a grid has no average: every
study drops it (:func:`occupied_bands`) and says so (:func:`sparse_bands_note`). See
docs/theory/decay.md#band-averaging.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "MIN_BAND_POINTS", "third_octave_bands", "nominal_label", "band_counts", "band_average", "band_number",
    "band_edges", "occupied_bands", "sparse_bands_note",
]

#: fewest narrow-band points for a band average that represents the band (fewer: flagged, not dropped)
MIN_BAND_POINTS = 3

_NOMINAL = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)


def third_octave_bands(
    f_low: float, f_high: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Exact one-third-octave bands (IEC 61260-1, base 10) whose nominal centres lie in [f_low, f_high].

    Parameters
    ----------
    f_low, f_high : float
        Lowest and highest nominal band centre to include (Hz); nominal values such as 50 Hz
        (exact 50.1 Hz) are accepted within 0.05 of a band index.

    Returns
    -------
    centre, lower, upper : ndarray, shape (B,)
        Exact mid-band frequencies f_m = 1000 * 10^(n/10) and band edges f_m * 10^(-+1/20) (Hz).
    """
    n_low = int(np.ceil(10 * np.log10(f_low / 1000.0) - 0.05))  # tolerance: nominal 50 Hz is 50.1 Hz
    n_high = int(np.floor(10 * np.log10(f_high / 1000.0) + 0.05))
    centre = 1000.0 * 10.0 ** (np.arange(n_low, n_high + 1) / 10.0)
    return centre, centre * 10 ** (-1 / 20), centre * 10 ** (1 / 20)


def nominal_label(centre: float) -> str:
    """Nominal band label of an exact one-third-octave centre, e.g. 1000 -> '1000', 3981 -> '4000', 31.6 -> '31.5'.

    Parameters
    ----------
    centre : float
        Exact (or nominal) band centre (Hz).

    Returns
    -------
    str
        The nominal value of IEC 61260-1 nearest in log frequency, formatted with ``%g``.
    """
    exponent = int(np.floor(np.log10(centre) + 1e-9))
    mantissa = centre / 10**exponent
    nominal = min(_NOMINAL, key=lambda m: abs(np.log10(m / mantissa))) * 10**exponent
    return f"{nominal:g}"


def band_counts(frequency: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> NDArray[np.int64]:
    """Number of narrow-band frequencies inside each band [lower, upper).

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Narrow-band frequencies (Hz).
    lower, upper : array_like, shape (B,)
        Band edges (Hz).

    Returns
    -------
    ndarray of int, shape (B,)
        Points per band (compare with :data:`MIN_BAND_POINTS`).
    """
    f = np.asarray(frequency, dtype=float)[None, :]
    low = np.asarray(lower, dtype=float)[:, None]
    high = np.asarray(upper, dtype=float)[:, None]
    return ((f >= low) & (f < high)).sum(axis=1)


def occupied_bands(
    frequency: ArrayLike, centre: ArrayLike, lower: ArrayLike, upper: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """The bands holding at least one narrow-band frequency: centres, edges and point counts.

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Narrow-band frequencies (Hz).
    centre, lower, upper : array_like, shape (B,)
        Band centres and edges (Hz).

    Returns
    -------
    centre, lower, upper : ndarray, shape (K,)
        The K <= B bands with a frequency inside [lower, upper), in order.
    counts : ndarray of int, shape (K,)
        Their points per band (>= 1; compare with :data:`MIN_BAND_POINTS`).
    """
    counts = band_counts(frequency, lower, upper)
    keep = counts > 0
    return (np.asarray(centre, dtype=float)[keep], np.asarray(lower, dtype=float)[keep],
            np.asarray(upper, dtype=float)[keep], counts[keep])


def sparse_bands_note(total: int, counts: ArrayLike) -> str:
    """What a coarse grid does to ``total`` bands whose occupied ones hold ``counts`` points ('' if nothing).

    Parameters
    ----------
    total : int
        Bands asked for.
    counts : array_like of int, shape (K,)
        Points of each occupied band (:func:`occupied_bands`).

    Returns
    -------
    str
        e.g. ``"2 of 21 bands hold no frequency (dropped), 7 hold fewer than 3"``; empty if every
        band holds at least :data:`MIN_BAND_POINTS` points.
    """
    c = np.asarray(counts)
    dropped, coarse = int(total - c.size), int(np.count_nonzero(c < MIN_BAND_POINTS))
    parts = [f"{dropped} of {total} bands hold no frequency (dropped)"] if dropped else []
    parts += [f"{coarse} hold fewer than {MIN_BAND_POINTS}"] if coarse else []
    return ", ".join(parts)


def band_average(frequency: ArrayLike, values: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> NDArray[np.float64]:
    """Arithmetic mean of ``values`` over the narrow-band frequencies inside each band [lower, upper).

    Parameters
    ----------
    frequency : array_like, shape (F,)
        Narrow-band frequencies (Hz).
    values : array_like, shape (..., F)
        Quantity to average, typically |A|^2 (any unit).
    lower, upper : array_like, shape (B,)
        Band edges (Hz).

    Returns
    -------
    ndarray, shape (..., B)
        Band means, unit of ``values``; NaN for a band without a frequency point (callers drop them,
        see :func:`band_counts`). docs/theory/decay.md#band-averaging.
    """
    f = np.asarray(frequency, dtype=float)
    v = np.asarray(values, dtype=float)
    inside = (f[None, :] >= np.asarray(lower)[:, None]) & (f[None, :] < np.asarray(upper)[:, None])  # (B, F)
    counts = inside.sum(axis=1)
    sums = v @ inside.T.astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)


def band_number(centre: ArrayLike) -> NDArray[np.int64]:
    """Band index n of one-third-octave centres, f_m = 1000 * 10^(n/10) Hz.

    Parameters
    ----------
    centre : array_like
        Exact or nominal band centres (Hz, finite, > 0).

    Returns
    -------
    ndarray of int, shape of ``centre``
        Band indices (0 at 1 kHz).

    Raises
    ------
    ValueError
        If a centre is not within 0.05 of a band index (nominal labels lie within 1.2 % of exact).
    """
    c = np.asarray(centre, dtype=float)
    if np.any(~np.isfinite(c)) or np.any(c <= 0):
        raise ValueError("band centres must be finite and > 0 Hz")
    n = np.rint(10 * np.log10(c / 1000.0))
    if np.any(np.abs(10 * np.log10(c / 1000.0) - n) > 0.05):  # nominal labels lie within 1.2 % of exact
        raise ValueError("not one-third-octave band centres (IEC 61260-1, base 10)")
    return n.astype(np.int64)


def band_edges(centre: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Exact centre and edges of the one-third-octave bands with (nominal) centres ``centre``.

    Parameters
    ----------
    centre : array_like
        Exact or nominal band centres (Hz).

    Returns
    -------
    exact, lower, upper : ndarray, shape of ``centre``
        Exact centres 1000 * 10^(n/10) and edges exact * 10^(-+1/20) (Hz).
    """
    exact = 1000.0 * 10.0 ** (band_number(centre) / 10.0)
    return exact, exact * 10 ** (-1 / 20), exact * 10 ** (1 / 20)
