"""A-weighting (IEC 61672-1), one-third-octave band edges (IEC 61260-1), sound power levels."""

from __future__ import annotations

import numpy as np
import pytest

from railfw.kernels.bands import band_edges, band_number, nominal_label
from railfw.kernels.weighting import A_WEIGHTING_1KHZ, a_weighted_total, a_weighting, level_sum, power_level

#: IEC 61672-1 Table 3: A-weighting (dB) at the nominal one-third-octave frequencies 10 Hz - 20 kHz
IEC_61672_A = {
    10: -70.4, 12.5: -63.4, 16: -56.7, 20: -50.5, 25: -44.7, 31.5: -39.4, 40: -34.6, 50: -30.2, 63: -26.2,
    80: -22.5, 100: -19.1, 125: -16.1, 160: -13.4, 200: -10.9, 250: -8.6, 315: -6.6, 400: -4.8, 500: -3.2,
    630: -1.9, 800: -0.8, 1000: 0.0, 1250: 0.6, 1600: 1.0, 2000: 1.2, 2500: 1.3, 3150: 1.2, 4000: 1.0,
    5000: 0.5, 6300: -0.1, 8000: -1.1, 10000: -2.5, 12500: -4.3, 16000: -6.6, 20000: -9.3,
}
#: IEC 61260-1 base-10 one-third-octave bands: nominal -> (exact mid-band, lower edge, upper edge), Hz
IEC_61260_BANDS = {
    10: (10.000, 8.9125, 11.220), 25: (25.119, 22.387, 28.184), 50: (50.119, 44.668, 56.234),
    100: (100.00, 89.125, 112.20), 315: (316.23, 281.84, 354.81), 1000: (1000.0, 891.25, 1122.0),
    4000: (3981.1, 3548.1, 4466.8), 10000: (10000.0, 8912.5, 11220.0), 20000: (19953.0, 17783.0, 22387.0),
}


def test_a_weighting_equals_the_iec_61672_table_from_10_hz_to_20_khz():
    nominal = np.array(list(IEC_61672_A), dtype=float)
    exact, _, _ = band_edges(nominal)
    computed = a_weighting(exact)
    # the table is the analytic form at the exact frequencies, rounded to 0.1 dB
    assert np.max(np.abs(computed - np.array(list(IEC_61672_A.values())))) <= 0.05
    assert len(nominal) == 34


def test_a_weighting_is_normalised_at_1_khz():
    assert a_weighting(1000.0) == pytest.approx(0.0, abs=1e-12)
    assert pytest.approx(-2.000, abs=1e-3) == A_WEIGHTING_1KHZ  # the standard's A_1000


def test_a_weighting_refuses_non_physical_frequencies():
    for bad in (0.0, -10.0, np.nan):
        with pytest.raises(ValueError):
            a_weighting([100.0, bad])


def test_band_edges_within_0_1_percent_of_iec_61260():
    nominal = np.array(list(IEC_61260_BANDS), dtype=float)
    centre, lower, upper = band_edges(nominal)
    table = np.array(list(IEC_61260_BANDS.values()))
    np.testing.assert_allclose(centre, table[:, 0], rtol=1e-3)
    np.testing.assert_allclose(lower, table[:, 1], rtol=1e-3)
    np.testing.assert_allclose(upper, table[:, 2], rtol=1e-3)
    np.testing.assert_allclose(upper / lower, 10 ** 0.1, rtol=1e-12)
    assert [nominal_label(c) for c in centre] == [f"{n:g}" for n in IEC_61260_BANDS]


def test_band_number_refuses_frequencies_off_the_band_grid():
    assert list(band_number([1000.0, 31.5, 12500.0])) == [0, -15, 11]
    with pytest.raises(ValueError, match="one-third-octave"):
        band_number([1100.0])


def test_sound_power_levels_re_1_pw_and_energy_sums():
    assert power_level(1e-12) == pytest.approx(0.0)
    assert power_level(1.0) == pytest.approx(120.0)
    assert level_sum([100.0, 100.0]) == pytest.approx(100.0 + 10 * np.log10(2))
    assert level_sum([90.0, -np.inf]) == pytest.approx(90.0)
    # per-row sums along an axis
    np.testing.assert_allclose(level_sum(np.array([[0.0, 0.0, 0.0], [10.0, 20.0, 30.0]]), axis=1),
                               [10 * np.log10(3), 10 * np.log10(10 + 100 + 1000)])


def test_a_weighted_total_adds_the_weighting_band_by_band():
    centre, _, _ = band_edges([250.0, 1000.0, 4000.0])
    levels = np.array([[100.0, 90.0, 80.0], [80.0, 80.0, 80.0]])
    expected = 10 * np.log10(np.sum(10 ** ((levels + a_weighting(centre)) / 10), axis=1))
    np.testing.assert_allclose(a_weighted_total(levels, centre), expected, rtol=0, atol=1e-12)
    # a single band at 1 kHz is not changed; 100 dB at 250 Hz alone becomes 100 - 8.6 dB(A)
    assert a_weighted_total([94.0], [1000.0]) == pytest.approx(94.0)
    assert a_weighted_total([100.0], [centre[0]]) == pytest.approx(100.0 - 8.6, abs=0.05)
    with pytest.raises(ValueError):
        a_weighted_total(levels, centre[:2])
