"""Decay rates of vibration along the rail (thesis eq. 2.24, ch. 2.5.4/5.4; docs/theory/decay.md).

Pure numpy. Levels are 20 log10 |A|; positions in m from the excitation point.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "EN15461_BAYS",
    "en15461_positions",
    "en15461_weights",
    "level_decay_rate",
    "track_decay_rate",
    "wave_decay_rate",
]

#: measurement positions of EN 15461 in sleeper bays p; x = (p - 0.5) d from a mid-span excitation
EN15461_BAYS = np.array([
    0.5, 0.75, 1, 1.25, 1.5, 1.75, 2, 2.25, 2.5, 2.75, 3, 3.5, 4, 4.5, 5.5, 6.5, 7.5, 8.5,
    10.5, 12.5, 16.5, 20.5, 24.5, 30.5, 36.5, 42.5, 48.5, 54.5, 66.5,
])

#: 10 log10(e) = 4.343: converts the energy integral to dB/m (docs/theory/decay.md#track-decay-rate-en-15461)
_DB_PER_NEPER_POWER = 10 * np.log10(np.e)


def wave_decay_rate(wavenumber: ArrayLike) -> NDArray[np.float64]:
    """Decay rate of a wave, 20 log10(e) |Im k| = 8.686 |Im k| dB/m (eq. 2.24).

    Parameters
    ----------
    wavenumber : array_like, complex
        Wavenumbers k (1/m), any shape.

    Returns
    -------
    ndarray, shape of ``wavenumber``
        Decay rate (dB/m). docs/theory/decay.md#decay-rate-of-a-wave.
    """
    return 20 * np.log10(np.e) * np.abs(np.imag(wavenumber))


def level_decay_rate(point: ArrayLike, transfer: ArrayLike, distance: float) -> NDArray[np.float64]:
    """Thesis decay rate: level drop from the excitation to ``distance`` divided by it (ch. 2.5.4, 5.4).

    Parameters
    ----------
    point, transfer : array_like, broadcastable
        Receptances (any common unit, e.g. m/N) at the excitation and at ``distance``.
    distance : float
        Distance of the transfer point from the excitation (m).

    Returns
    -------
    ndarray
        20 log10(|point| / |transfer|) / distance (dB/m). docs/theory/decay.md.
    """
    return 20 * np.log10(np.abs(point) / np.abs(transfer)) / distance


def en15461_positions(spacing: float) -> NDArray[np.float64]:
    """The 29 measurement positions of EN 15461, x = (p - 0.5) d, p in :data:`EN15461_BAYS`.

    Parameters
    ----------
    spacing : float
        Sleeper spacing d (m).

    Returns
    -------
    ndarray, shape (29,)
        Positions from a mid-span excitation (m), the first at 0.
    """
    return (EN15461_BAYS - 0.5) * spacing


def en15461_weights(positions: ArrayLike) -> NDArray[np.float64]:
    """Length Delta x_n around each position: half-way to the neighbours, one-sided at the ends.

    Parameters
    ----------
    positions : array_like, shape (P,)
        Ascending positions (m).

    Returns
    -------
    ndarray, shape (P,)
        Weights Delta x_n (m); they sum to positions[-1] - positions[0].
    """
    x = np.asarray(positions, dtype=float)
    edges = np.concatenate([[x[0]], 0.5 * (x[1:] + x[:-1]), [x[-1]]])
    return np.diff(edges)


def track_decay_rate(squared: ArrayLike, positions: ArrayLike) -> NDArray[np.float64]:
    """Track decay rate in the manner of EN 15461 (docs/theory/decay.md#track-decay-rate-en-15461).

    TDR = 4.343 / sum_n (|A(x_n)|^2 / |A(x_0)|^2) Delta x_n.

    Parameters
    ----------
    squared : array_like, shape (..., P)
        Mean-square response |A|^2 at the P positions (band-averaged or narrow-band; any unit).
    positions : array_like, shape (P,)
        Positions (m), the first at the excitation point.

    Returns
    -------
    ndarray, shape (...)
        Track decay rate (dB/m).
    """
    sq = np.asarray(squared, dtype=float)
    weights = en15461_weights(positions)
    return _DB_PER_NEPER_POWER / np.sum(sq / sq[..., :1] * weights, axis=-1)
