"""Dispersion kernel: branch tracking across crossings, decay rates, wave labels (railfw.kernels.dispersion)."""

from __future__ import annotations

import numpy as np
import pytest

from railfw.kernels import dispersion
from railfw.kernels.dispersion import (
    branch_order,
    decay_rate_per_wave,
    dominant_dof,
    energy_fractions,
    reorder_waves,
    track_branches,
    tracked_waves,
)
from railfw.kernels.waveguide import cuton_frequencies, supported_stiffness, wavenumbers
from railfw.models.rails.double_timoshenko import UIC60_DOUBLE, DoubleTimoshenkoRail
from railfw.models.rails.timoshenko import TimoshenkoRail


def _shuffle_rows(values: np.ndarray, seed: int = 3) -> np.ndarray:
    rng = np.random.default_rng(seed)
    perm = np.argsort(rng.random(values.shape), axis=1)
    return np.take_along_axis(values, perm, axis=1)


def _assert_unswapped(tracked: np.ndarray, truth: np.ndarray) -> None:
    """Each tracked column equals one true curve at all frequencies (in row 0's order)."""
    col_of = [int(np.argmin(np.abs(truth[0] - tracked[0, j]))) for j in range(truth.shape[1])]
    assert sorted(col_of) == list(range(truth.shape[1]))
    np.testing.assert_allclose(tracked, truth[:, col_of], rtol=0, atol=1e-12)


@pytest.mark.parametrize("num", [201, 198])  # the lines cross at f = 500: on the grid, between grid points
def test_crossing_lines_stay_unswapped(num):
    """k1 = a f and k2 = c - b f cross; plain nearest-neighbour matching would swap them."""
    f = np.linspace(0.0, 1000.0, num)
    truth = np.stack([0.02 * f, 15.0 - 0.01 * f], axis=1).astype(complex)
    tracked = track_branches(2 * np.pi * f, _shuffle_rows(truth))
    _assert_unswapped(tracked, truth)


def test_crossing_complex_branches_off_grid_nonuniform_steps():
    f = np.sort(np.random.default_rng(1).uniform(10.0, 3000.0, 400))  # non-uniform spacing
    truth = np.stack(
        [
            (0.004 * f) - 0.3j,  # crosses the next one between grid points, same Im part
            (9.0 - 0.002 * f) - 0.3j,
            np.sqrt(f) * (0.3 - 0.01j),  # crosses both on the real part, smooth curve
            -2.0j + 0.0 * f,  # constant evanescent wave
        ],
        axis=1,
    )
    shuffled = _shuffle_rows(truth, seed=7)
    order = branch_order(f, shuffled)
    tracked = reorder_waves(shuffled, order)
    _assert_unswapped(tracked, truth)
    np.testing.assert_array_equal(track_branches(f, shuffled), tracked)
    # the same permutation reorders per-wave data with a leading DOF axis (wave shapes)
    shapes = np.broadcast_to(shuffled[:, None, :], (f.size, 3, 4))
    np.testing.assert_array_equal(reorder_waves(shapes, order), np.broadcast_to(tracked[:, None, :], (f.size, 3, 4)))


def test_branch_order_is_a_permutation_and_validates_shape():
    k = _shuffle_rows(np.arange(12.0).reshape(3, 4) + 0j)
    order = branch_order(np.arange(3.0), k)
    assert np.all(np.sort(order, axis=1) == np.arange(4))
    np.testing.assert_array_equal(order[0], np.arange(4))
    with pytest.raises(ValueError):
        branch_order(np.arange(4.0), k)


def test_decay_rate_per_wave_is_eq_2_24():
    k = np.array([[3.0 - 0.1j, -0.5j, 2.0 + 0.0j]])
    np.testing.assert_allclose(decay_rate_per_wave(k), [[0.8685889638, 4.342944819, 0.0]], rtol=1e-9)
    # 20 log10 of the amplitude ratio over 1 m
    assert decay_rate_per_wave(-0.1j) == pytest.approx(-20 * np.log10(abs(np.exp(-1j * -0.1j))))


def test_energy_fractions_and_dominant_dof():
    mass = np.diag([2.0, 0.5])
    shapes = np.array([[[1.0, 0.1], [0.1, 3.0]]])  # columns: waves
    frac = energy_fractions(shapes, mass)
    np.testing.assert_allclose(frac.sum(axis=1), 1.0)
    np.testing.assert_allclose(frac[0, :, 0], [2.0, 0.005] / np.float64(2.005))
    np.testing.assert_array_equal(dominant_dof(shapes, mass), [[0, 1]])


def test_supported_stiffness_matches_rail_green_function():
    rail = DoubleTimoshenkoRail(UIC60_DOUBLE)
    omega = 2 * np.pi * np.array([100.0, 2000.0])
    ports = np.stack([p.vector for p in rail.support_ports()], axis=1)
    foundation = np.array([[[3e8, -1e8], [-1e8, 3e8]], [[2e8 + 1e7j, -5e7], [-5e7, 2e8]]], dtype=complex)
    m = rail.matrices(omega)
    k = supported_stiffness(m.stiffness, ports, foundation)
    expected = np.broadcast_to(m.stiffness, (2, 4, 4)).copy()
    expected[:, [0, 0, 2, 2], [0, 2, 0, 2]] += foundation.reshape(2, 4)
    np.testing.assert_allclose(k, expected)


def test_cuton_frequencies_are_reused_not_duplicated():
    assert not hasattr(dispersion, "cuton_frequencies")
    assert callable(cuton_frequencies)


# --------------------------------------------------------------------------------------------
# double Timoshenko beam, free rail (thesis Fig. 2.4)
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def free_rail_waves():
    freq = np.arange(10.0, 7000.5, 1.0)
    rail = DoubleTimoshenkoRail({**UIC60_DOUBLE, "loss_factor": 0.0})
    m = rail.matrices(2 * np.pi * freq)
    k, shapes = tracked_waves(2 * np.pi * freq, m.mass, m.d2, m.d1, m.stiffness)
    raw = wavenumbers(2 * np.pi * freq, m.mass, m.d2, m.d1, m.stiffness)
    return freq, k, shapes, raw, m.mass


def test_free_rail_branches_are_continuous(free_rail_waves, record_property):
    freq, k, _, raw, _ = free_rail_waves
    # the same set of roots, only reordered
    np.testing.assert_allclose(np.sort_complex(k), np.sort_complex(raw))
    scale = np.abs(k).max()
    jumps = np.abs(np.diff(k, axis=0))
    raw_jumps = np.abs(np.diff(raw, axis=0))
    print("max jump per branch (rad/m, 1 Hz steps):", jumps.max(axis=0), "at", freq[1:][jumps.argmax(axis=0)])
    print("max jump in the engine's order:", raw_jumps.max())
    record_property("free_rail_max_jump", jumps.max().item())
    assert raw_jumps.max() > 0.5 * scale  # the engine's eigenvalue order does swap
    # everywhere: at most a few per cent of |k|max per 1 Hz step (only square-root branch points,
    # at cut-ons and where the complex foot-flapping pair meets the imaginary axis, come near)
    assert jumps.max() < 0.04 * scale
    # below the first cut-on above zero (5106 Hz) every branch is smooth
    smooth = freq[1:] < 5000
    assert jumps[smooth].max() < 0.005 * scale


def test_free_rail_wave_identities(free_rail_waves):
    freq, k, shapes, _, mass = free_rail_waves
    dom = dominant_dof(shapes, mass)
    at = {f: int(np.searchsorted(freq, f)) for f in (1000.0, 3000.0, 5300.0, 6500.0)}
    undamped_real = np.abs(k.imag) < 1e-6 * np.abs(k).max()
    # wave I, vertical bending: the one branch propagating at 1 kHz, propagating over the whole range
    bending = int(np.flatnonzero(undamped_real[at[1000.0]])[0])
    assert undamped_real[:, bending].all()
    assert np.all(np.diff(k[:, bending].real) > 0)
    assert dom[at[1000.0], bending] == 0
    # close to the single Timoshenko beam below 2 kHz (Fig. 2.4)
    single = TimoshenkoRail(dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6,
                                 shear_coefficient=0.4, loss_factor=0.0))
    low = freq <= 2000
    ms = single.matrices(2 * np.pi * freq[low])
    k_single = track_branches(freq[low], wavenumbers(2 * np.pi * freq[low], ms.mass, ms.d2, ms.d1, ms.stiffness))
    bend_single = k_single[:, int(np.argmin(np.abs(k_single[-1].imag)))]
    np.testing.assert_allclose(k[low, bending].real, bend_single.real, rtol=0.03)
    # two more waves are propagating at 6.5 kHz (II and III), the fourth cuts on above 32 kHz
    assert undamped_real[at[6500.0]].sum() == 3
    assert undamped_real[at[5300.0]].sum() == 2  # wave II cuts on at the 5106 Hz cut-on
