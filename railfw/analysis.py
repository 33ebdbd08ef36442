"""Reading features off computed spectra: resonance peaks and troughs (pure numpy/scipy)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["level_db", "peaks", "troughs", "nearest"]


def level_db(receptance: ArrayLike, reference: float = 1.0) -> NDArray[np.float64]:
    """20 log10(|receptance| / reference), dB (reference 1 m/N by default)."""
    return 20 * np.log10(np.abs(np.asarray(receptance)) / reference)


def _extrema(frequency: ArrayLike, level: NDArray, prominence_db: float) -> NDArray[np.float64]:
    from scipy.signal import find_peaks

    idx, _ = find_peaks(level, prominence=prominence_db)
    return np.asarray(frequency, dtype=float)[idx]


def peaks(frequency: ArrayLike, receptance: ArrayLike, prominence_db: float = 1.0) -> NDArray[np.float64]:
    """Frequencies (Hz) of local maxima of |receptance| standing out by ``prominence_db``."""
    return _extrema(frequency, level_db(receptance), prominence_db)


def troughs(frequency: ArrayLike, receptance: ArrayLike, prominence_db: float = 1.0) -> NDArray[np.float64]:
    """Frequencies (Hz) of local minima of |receptance| deeper than ``prominence_db``."""
    return _extrema(frequency, -level_db(receptance), prominence_db)


def nearest(candidates: ArrayLike, target: float) -> float:
    """The candidate closest to ``target`` (NaN if there is none)."""
    c = np.asarray(candidates, dtype=float)
    return float(c[np.argmin(np.abs(c - target))]) if c.size else float("nan")
