"""The numpy peak finder matches scipy.signal.find_peaks(x, prominence=p) exactly."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import find_peaks as scipy_find_peaks

from railfw.kernels.peaks import find_peaks, peaks, troughs


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(-6, 6), min_size=0, max_size=40), st.sampled_from([0.0, 0.5, 1.0, 2.0, 5.0]))
def test_matches_scipy_on_integer_signals_with_plateaus(values, prominence):
    x = np.asarray(values, dtype=float)
    np.testing.assert_array_equal(find_peaks(x, prominence), scipy_find_peaks(x, prominence=prominence)[0])


@pytest.mark.parametrize("seed", range(5))
def test_matches_scipy_on_noisy_receptance_levels(seed):
    rng = np.random.default_rng(seed)
    f = np.linspace(50, 1500, 1451)
    level = -160 + 10 * np.sin(f / 40) + 3 * np.sin(f / 7) + rng.normal(0, 0.5, f.size)
    for prominence in (0.5, 1.0, 3.0):
        expected = scipy_find_peaks(level, prominence=prominence)[0]
        np.testing.assert_array_equal(find_peaks(level, prominence), expected)
        np.testing.assert_array_equal(find_peaks(-level, prominence), scipy_find_peaks(-level, prominence=prominence)[0])


def test_peaks_and_troughs_of_a_resonance():
    f = np.linspace(50, 500, 451)
    receptance = 1 / (1 - (f / 200) ** 2 + 0.1j * f / 200) * 1 / (1 - (f / 400) ** 2 + 0.05j)
    assert peaks(f, receptance) == pytest.approx([199, 400], abs=2)
    assert troughs(f, receptance).size == 1 and 200 < troughs(f, receptance)[0] < 400
