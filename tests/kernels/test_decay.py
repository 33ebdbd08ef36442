"""Decay-rate kernels: the thesis definition and the EN 15461-style track decay rate (docs/theory/decay.md)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CH6_RAIL, CH6_SUPPORT, make_problem

from railfw.kernels.bands import band_average, nominal_label, third_octave_bands
from railfw.kernels.decay import (
    EN15461_BAYS,
    en15461_positions,
    en15461_weights,
    level_decay_rate,
    track_decay_rate,
    wave_decay_rate,
)
from railfw.kernels.waveguide import supported_stiffness, wavenumbers
from railfw.solvers import ContinuousSolver
from railfw.solvers.continuous import foundation_stiffness


def test_en15461_positions_and_weights():
    x = en15461_positions(0.6)
    assert x.size == 29 == EN15461_BAYS.size
    assert x[0] == 0.0 and x[2] == pytest.approx(0.3) and x[-1] == pytest.approx(39.6)
    w = en15461_weights(x)
    assert w.sum() == pytest.approx(x[-1] - x[0])
    assert w[0] == pytest.approx(0.075) and w[-1] == pytest.approx(3.6)


@pytest.mark.parametrize("rate", [0.5, 2.0, 6.0])
def test_tdr_of_a_single_decaying_wave_is_its_decay_rate(rate):
    # |A(x)|^2 = 10^(-rate x / 10): TDR = 4.343 / integral = rate, up to the quadrature of the 29 points
    x = en15461_positions(0.6)
    tdr = track_decay_rate(10 ** (-rate * x / 10), x)
    assert tdr == pytest.approx(rate, rel=0.08)


def test_level_decay_rate_is_level_drop_per_metre():
    assert level_decay_rate(1.0, 0.1, 15.0) == pytest.approx(20 / 15)
    assert wave_decay_rate(0.1 - 0.05j) == pytest.approx(8.686 * 0.05, rel=1e-4)


def test_continuous_track_decay_equals_least_decaying_wave_at_high_frequency():
    # far from the source a continuously supported rail carries its least-decaying wave only
    problem = make_problem(CH6_RAIL, CH6_SUPPORT, kind="continuous")
    frequency = np.array([3000.0, 4000.0, 5000.0])  # near-field waves negligible
    omega = 2 * np.pi * frequency
    x = en15461_positions(0.6)
    response = ContinuousSolver().solve(omega, problem, x)
    tdr = track_decay_rate(np.abs(response.transfer) ** 2, x)
    mats = problem.rail.matrices(omega)
    b = problem.port_matrix()
    k = wavenumbers(omega, mats.mass, mats.d2, mats.d1,
                    supported_stiffness(mats.stiffness, b, foundation_stiffness(omega, problem)))
    slowest = wave_decay_rate(k).min(axis=1)
    np.testing.assert_allclose(tdr, slowest, rtol=0.03)
    level = level_decay_rate(response.transfer[:, 0], response.transfer[:, -1], x[-1])
    np.testing.assert_allclose(level, slowest, rtol=0.03)


def test_third_octave_bands_and_band_average():
    centre, lower, upper = third_octave_bands(50, 5000)
    assert [nominal_label(c) for c in centre[[0, 13, -1]]] == ["50", "1000", "5000"]
    np.testing.assert_allclose(upper / lower, 10**0.1)
    f = np.linspace(890, 1120, 500)
    values = np.where(f < 1000, 1.0, 3.0)
    avg = band_average(f, values, [891.3], [1122.0])
    assert avg[0] == pytest.approx(np.mean(values[(f >= 891.3) & (f < 1122.0)]))
    assert np.isnan(band_average(f, values, [10.0], [12.0])[0])
