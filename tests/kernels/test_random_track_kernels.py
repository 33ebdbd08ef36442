"""The random-track kernels: the 2 sin^2 distribution, its samplers, the seeds, layouts, vibration sums."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate, stats

from railfw.assembly.track import support_positions
from railfw.kernels import random_track as rt
from railfw.kernels.vibration import (
    rail_vibration_sum,
    roughness_vibration,
    sleeper_vibration_sum,
    vibration_positions,
)
from railfw.kernels.wheels import roughness_contact_force


def test_std_factor_is_the_formula_and_the_integral():
    assert pytest.approx(0.1808, abs=5e-5) == rt.SIN2_STD_FACTOR
    mean = integrate.quad(lambda x: x * rt.sin2_pdf(x), 0, 1)[0]
    var = integrate.quad(lambda x: (x - 0.5) ** 2 * rt.sin2_pdf(x), 0, 1)[0]
    assert integrate.quad(rt.sin2_pdf, 0, 1)[0] == pytest.approx(1.0, abs=1e-12)
    assert mean == pytest.approx(0.5, abs=1e-12)
    assert np.sqrt(var) == pytest.approx(rt.SIN2_STD_FACTOR, rel=1e-10)


def test_inverse_cdf_is_exact():
    u = np.concatenate([[0.0, 1.0, 1e-12, 1 - 1e-12], np.linspace(0, 1, 10001)])
    x = rt.sin2_ppf(u)
    assert np.all((x >= 0) & (x <= 1))
    np.testing.assert_allclose(rt.sin2_cdf(x), u, rtol=0, atol=1e-15)  # a few ulps of P itself
    inner = np.linspace(0.01, 0.99, 999)
    np.testing.assert_allclose(rt.sin2_ppf(rt.sin2_cdf(inner)), inner, rtol=0, atol=1e-12)
    assert rt.sin2_ppf(0.5) == pytest.approx(0.5, abs=1e-15)


@pytest.mark.parametrize("method", ["inverse_cdf", "table"])
@pytest.mark.parametrize(("lo", "hi"), [(0.3, 0.9), (0.45, 0.75), (0.0, 2.0), (0.5, 1.5)])
def test_sampled_mean_and_std_match_the_formula(method, lo, hi):
    """10^5 draws: mean within 1 % of (lo + hi)/2, std within 1 % of 0.1808 (hi - lo) (about 4 sigma)."""
    dist = rt.Sin2(lo, hi)
    x = rt.draw(dist.ppf, np.random.default_rng(7), 100_000, method, 100)
    assert np.all((x >= lo) & (x <= hi))
    assert x.mean() == pytest.approx((lo + hi) / 2, rel=0.01)
    assert x.std() == pytest.approx(0.1808 * (hi - lo), rel=0.01)
    assert dist.std() == pytest.approx(0.1808 * (hi - lo), rel=3e-4)


def test_inverse_cdf_follows_the_cdf_and_table_agrees_in_distribution():
    """A table of M entries resolves the CDF to 1/(2M); the thesis's M = 100 and 10,000 draws."""
    rng = np.random.default_rng(11)
    n = 10_000
    exact = rt.draw(rt.sin2_ppf, rng, n, "inverse_cdf")
    assert stats.kstest(exact, rt.sin2_cdf).pvalue > 0.01
    fine = rt.draw(rt.sin2_ppf, rng, n, "table", 1000)
    assert stats.ks_2samp(exact, fine).pvalue > 0.01
    thesis = rt.draw(rt.sin2_ppf, rng, n, "table", 100)
    assert stats.kstest(thesis, rt.sin2_cdf).statistic < 1 / 200 + 1.63 / np.sqrt(n)  # resolution + 1 % level
    # the uniform distribution is far from it: the test can fail
    assert stats.kstest(rng.random(20_000), rt.sin2_cdf).pvalue < 1e-6
    table = rt.table(rt.sin2_ppf, 100)
    np.testing.assert_allclose(rt.sin2_cdf(table), (np.arange(100) + 0.5) / 100, atol=1e-15)


def test_zero_width_interval_is_the_constant():
    x = rt.draw(rt.Sin2(0.6, 0.6).ppf, np.random.default_rng(0), 50)
    assert np.all(x == 0.6)


def test_sample_streams_are_spawned_children():
    child = np.random.SeedSequence(5).spawn(4)[3].spawn(2)[1]
    expected = np.random.Generator(np.random.PCG64(child)).random(5)
    np.testing.assert_array_equal(rt.sample_stream(5, 3, "ballast_factor").random(5), expected)
    assert not np.array_equal(rt.sample_stream(5, 3, "spacing").random(5), expected)
    assert not np.array_equal(rt.sample_stream(6, 3, "ballast_factor").random(5), expected)


@pytest.mark.parametrize(("excitation", "count"), [("midspan", 80), ("sleeper", 81)])
def test_uniform_spacings_give_the_uniform_layout(excitation, count):
    z = rt.random_positions(np.full(count - 1, 0.6), excitation)
    np.testing.assert_allclose(z, support_positions(count, 0.6, excitation), rtol=0, atol=1e-12)


def test_random_positions_cumulate_outwards():
    s = np.array([0.5, 0.7, 0.4, 0.9, 0.3])  # midspan: centre span 0.4
    np.testing.assert_allclose(rt.random_positions(s, "midspan"), [-1.4, -0.9, -0.2, 0.2, 1.1, 1.4])
    np.testing.assert_allclose(rt.random_positions(s[:4], "sleeper"), [-1.2, -0.7, 0.0, 0.4, 1.3])
    with pytest.raises(ValueError):
        rt.random_positions(s[:4], "midspan")


def test_vibration_sums():
    z = vibration_positions(0.6)
    assert z.size == 157 and z[0] == pytest.approx(-11.7) and z[-1] == pytest.approx(11.7)
    assert np.diff(z) == pytest.approx(np.full(156, 0.15))
    omega = np.array([100.0, 2000.0])
    u = np.full((2, 157), 1e-9 * (1 - 1j))
    np.testing.assert_allclose(rail_vibration_sum(omega, u, 0.15), omega**2 * 2e-18 * 157 * 0.15, rtol=1e-14)
    us = np.array([[1e-9, 2e-9j], [0, 1e-10]])
    np.testing.assert_allclose(sleeper_vibration_sum(omega, us), omega**2 * np.array([5e-18, 1e-20]), rtol=1e-14)
    # eq. 5.7: 1 um on a total receptance of 1e-9 m/N is a 1 kN force (opposite sign), so a sum per
    # unit force of 2 (m^3/s^2 per N^2) becomes 2e6 m^3/s^2; per sample rows broadcast against F
    force = roughness_contact_force([2e-10], [5e-10], [3e-10])
    assert force[0] == pytest.approx(-1e9)
    assert roughness_vibration([2.0], force, 1e-6)[0] == pytest.approx(2e6, rel=1e-14)
    rows = roughness_vibration(np.array([[1.0, 2.0], [3.0, 4.0]]), np.array([1e6, 2e6j]), 1e-6)
    np.testing.assert_allclose(rows, [[1.0, 8.0], [3.0, 16.0]], rtol=1e-14)
