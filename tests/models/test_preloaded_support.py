"""Preloaded pad-sleeper-ballast law: per-support values for the existing solvers (ch. 4.4-4.5)."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from conftest import CH5_RAIL, CH5_SUPPORT, uniform_values
from scipy.signal import find_peaks

from railfw.assembly.track import support_positions
from railfw.errors import ConfigError
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.models.supports.preloaded import PreloadedPadSleeperBallast
from railfw.solvers import DiscreteGreenSolver, TrackProblem

OMEGA = 2 * np.pi * np.linspace(10, 2000, 50)


def test_unloaded_support_is_the_ch4_track():
    kp, kb = PreloadedPadSleeperBallast().unloaded_stiffnesses()
    assert kp / 1e6 == pytest.approx(68.8, abs=0.1)
    assert kb / 1e6 == pytest.approx(151.0, abs=0.1)


def test_preloaded_values_feed_the_linear_law_unchanged():
    law = PreloadedPadSleeperBallast(static_ballast="stiff")
    z = support_positions(41, 0.6, "sleeper")
    base = uniform_values(z.size, **CH5_SUPPORT, rotational=1e5)
    values, state = law.loaded_values(base, z, [0.0], [75e3], 0.6, domain_length=4.0)
    centre = int(np.argmin(np.abs(z)))
    # Table 4.5, stiff ballast, above a sleeper: 183.7 / 122.9 MN/m (pad), 374.5 / 327.4 (ballast)
    np.testing.assert_allclose(values.pad_stiffness[centre:centre + 2] / 1e6, [183.7, 122.9], rtol=0.02)
    np.testing.assert_allclose(values.ballast_stiffness[centre:centre + 2] / 1e6, [374.5, 327.4], rtol=0.01)
    # far supports: unloaded; loss factors and masses kept; rotational stiffness scales with the pad
    assert values.pad_stiffness[0] / 1e6 == pytest.approx(68.8, abs=0.2)
    np.testing.assert_array_equal(values.pad_loss_factor, base.pad_loss_factor)
    np.testing.assert_array_equal(values.sleeper_mass, base.sleeper_mass)
    np.testing.assert_allclose(values.pad_rotational_stiffness / base.pad_rotational_stiffness,
                               values.pad_stiffness / base.pad_stiffness)
    assert state.pad_preload[centre] == pytest.approx(46.88e3, abs=1e3)
    # the dynamic stiffness is the linear pad-sleeper-ballast one with these values
    ports = TimoshenkoRail(CH5_RAIL).support_ports()
    np.testing.assert_array_equal(law.dynamic_stiffness(OMEGA, values, ports),
                                  PadSleeperBallast().dynamic_stiffness(OMEGA, values, ports))


@pytest.mark.parametrize("wheels", [[0.0], [-3.6, -1.8, 1.8, 3.6]])
def test_symmetric_loading_gives_exactly_symmetric_values(wheels):
    """Mirror-image supports get identical values, so the dense solver can still fold the track."""
    law = PreloadedPadSleeperBallast()
    z = support_positions(60, 0.6, "midspan")
    values, _ = law.loaded_values(uniform_values(z.size, **CH5_SUPPORT), z, wheels, [75e3] * len(wheels), 0.6)
    np.testing.assert_array_equal(values.pad_stiffness, values.pad_stiffness[::-1])
    np.testing.assert_array_equal(values.ballast_stiffness, values.ballast_stiffness[::-1])


def test_preloaded_values_need_one_preload_per_support():
    base = uniform_values(5, **CH5_SUPPORT)
    with pytest.raises(ConfigError, match="track.preload"):
        PreloadedPadSleeperBallast().preloaded_values(base, np.full(4, 30e3), np.full(5, 10e3))


def _two_resonances(load: float | None, excitation: str) -> np.ndarray:
    """The two most prominent point-receptance peaks below 700 Hz, Hz (ch. 4 track, stiff ballast)."""
    freq = np.arange(60.0, 700.0, 2.0)
    z = support_positions(80, 0.6, excitation)
    law = PreloadedPadSleeperBallast(static_ballast="stiff")
    values = uniform_values(z.size, **CH5_SUPPORT)
    if load is not None:
        values, _ = law.loaded_values(values, z, [0.0], [load], 0.6, domain_length=4.0)
    problem = TrackProblem(TimoshenkoRail(CH5_RAIL), law, values, z, "discrete", 0.6)
    level = np.log(np.abs(DiscreteGreenSolver().solve(2 * np.pi * freq, problem, np.zeros(0)).point[:, 0]))
    peaks, props = find_peaks(level, prominence=0.0)
    best = peaks[np.argsort(props["prominences"])[-2:]]
    return np.sort(freq[best])


@pytest.mark.parametrize("excitation", ["sleeper", "midspan"])
@pytest.mark.parametrize(("load", "expected", "rtol"), [
    (None, (130, 260), 0.04),  # measured 132 & 256 Hz
    (75e3, (200, 400), 0.06),  # measured 196-198 & 380-386 Hz
    (125e3, (220, 600), 0.05),  # measured 214-222 & 578-584 Hz
])
def test_ch4_resonances_rise_under_the_wheel_load(excitation, load, expected, rtol):
    np.testing.assert_allclose(_two_resonances(load, excitation), expected, rtol=rtol)


if __name__ == "__main__":  # print the readings for the docs
    for exc in ("sleeper", "midspan"):
        for p in (None, 75e3, 125e3):
            print(exc, p, _two_resonances(p, exc), file=sys.stdout)
