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
    """Decay rate of a wave, 20 log10(e) |Im k| = 8.686 |Im k| dB/m (eq. 2.24); k in 1/m."""
    return 20 * np.log10(np.e) * np.abs(np.imag(wavenumber))


def level_decay_rate(point: ArrayLike, transfer: ArrayLike, distance: float) -> NDArray[np.float64]:
    """Thesis decay rate: level drop from the excitation to ``distance`` (m) divided by it, dB/m.

    ``point`` and ``transfer`` are receptances (any common unit) at 0 and at ``distance``.
    """
    return 20 * np.log10(np.abs(point) / np.abs(transfer)) / distance


def en15461_positions(spacing: float) -> NDArray[np.float64]:
    """The 29 positions x = (p - 0.5) d (m) of EN 15461 for sleeper spacing ``spacing`` (m)."""
    return (EN15461_BAYS - 0.5) * spacing


def en15461_weights(positions: ArrayLike) -> NDArray[np.float64]:
    """Length Delta x_n around each position: half-way to the neighbours (one-sided at the ends), m."""
    x = np.asarray(positions, dtype=float)
    edges = np.concatenate([[x[0]], 0.5 * (x[1:] + x[:-1]), [x[-1]]])
    return np.diff(edges)


def track_decay_rate(squared: ArrayLike, positions: ArrayLike) -> NDArray[np.float64]:
    """Track decay rate in the manner of EN 15461, dB/m.

    TDR = 4.343 / sum_n |A(x_n)|^2 / |A(x_0)|^2 Delta x_n.

    Parameters
    ----------
    squared : (..., P) mean-square response |A|^2 at the P positions (band-averaged or narrow-band).
    positions : (P,) positions in m, the first at the excitation point.
    """
    sq = np.asarray(squared, dtype=float)
    weights = en15461_weights(positions)
    return _DB_PER_NEPER_POWER / np.sum(sq / sq[..., :1] * weights, axis=-1)
