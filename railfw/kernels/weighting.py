"""A-weighting (IEC 61672-1) and sound power levels in one-third-octave bands.

The A-weighting is the analytic form of IEC 61672-1 (Annex E): four real poles f_1..f_4 and the
1 kHz normalisation, so that A(1000 Hz) = 0 dB. Levels are 10 lg(W / W_ref) with W_ref = 1e-12 W;
band levels are combined on an energy basis.
See docs/theory/noise.md#6-one-third-octave-bands-sound-power-levels-and-a-weighting.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "POLE_FREQUENCIES", "A_WEIGHTING_1KHZ", "REFERENCE_POWER", "a_weighting", "power_level", "level_sum",
    "a_weighted_total",
]

#: pole frequencies f_1, f_2, f_3, f_4 of the A-weighting (Hz), IEC 61672-1 eq. E.1-E.6 values
POLE_FREQUENCIES = (20.598997, 107.65265, 737.86223, 12194.217)
#: reference sound power, W (ISO 80000-8: 1 pW)
REFERENCE_POWER = 1e-12


def _a_unnormalised(frequency: NDArray) -> NDArray:
    f1, f2, f3, f4 = POLE_FREQUENCIES
    f2s = frequency**2
    gain = f4**2 * f2s**2 / ((f2s + f1**2) * np.sqrt(f2s + f2**2) * np.sqrt(f2s + f3**2) * (f2s + f4**2))
    return 20.0 * np.log10(gain)


#: the unnormalised response at 1 kHz (about -2.000 dB); subtracting it makes A(1 kHz) = 0 dB
A_WEIGHTING_1KHZ = float(_a_unnormalised(np.array(1000.0)))


def a_weighting(frequency: ArrayLike) -> NDArray[np.float64]:
    """A-weighting A(f) of IEC 61672-1 (Annex E), normalised to 0 dB at 1 kHz.

    Parameters
    ----------
    frequency : array_like
        f (Hz, finite, > 0).

    Returns
    -------
    ndarray, shape of ``frequency``
        A (dB).
    """
    f = np.asarray(frequency, dtype=float)
    if np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ValueError("A-weighting needs finite frequencies > 0 Hz")
    return _a_unnormalised(f) - A_WEIGHTING_1KHZ


def power_level(power: ArrayLike, reference: float = REFERENCE_POWER) -> NDArray[np.float64]:
    """Sound power level 10 lg(W / reference); -inf for zero power.

    Parameters
    ----------
    power : array_like
        W (W).
    reference : float, optional
        Reference power (W); default 1e-12 W.

    Returns
    -------
    ndarray, shape of ``power``
        Level (dB re ``reference``).
    """
    w = np.asarray(power, dtype=float)
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(w / reference)


def level_sum(levels: ArrayLike, axis: int = -1) -> NDArray[np.float64]:
    """Energy sum 10 lg(sum 10^(L/10)) of levels along ``axis``; -inf levels contribute nothing.

    Parameters
    ----------
    levels : array_like
        Levels (dB).
    axis : int, optional
        Axis to sum over.

    Returns
    -------
    ndarray
        Total level (dB), ``axis`` removed.
    """
    lv = np.asarray(levels, dtype=float)
    peak = np.max(lv, axis=axis, keepdims=True)
    peak = np.where(np.isfinite(peak), peak, 0.0)
    with np.errstate(divide="ignore"):
        total = 10.0 * np.log10(np.sum(10.0 ** ((lv - peak) / 10.0), axis=axis, keepdims=True)) + peak
    return np.squeeze(total, axis=axis)


def a_weighted_total(levels: ArrayLike, band_centres: ArrayLike, axis: int = -1) -> NDArray[np.float64]:
    """A-weighted total level L_A = 10 lg sum_b 10^((L_b + A(f_b))/10) of band levels.

    A is evaluated at the exact (base-10) band centres.

    Parameters
    ----------
    levels : array_like
        Band levels L_b (dB), bands along ``axis``.
    band_centres : array_like, shape (B,)
        Band centres f_b (Hz).
    axis : int, optional
        Band axis of ``levels``.

    Returns
    -------
    ndarray
        L_A (dB(A)), ``axis`` removed.
    """
    lv = np.moveaxis(np.asarray(levels, dtype=float), axis, -1)
    weights = a_weighting(band_centres)
    if weights.shape != lv.shape[-1:]:
        raise ValueError(f"{lv.shape[-1]} band levels but {weights.size} band centres")
    return level_sum(lv + weights, axis=-1)
