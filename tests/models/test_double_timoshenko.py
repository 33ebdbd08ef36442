"""Double Timoshenko beam rail (thesis ch. 2; docs/theory/rail_models.md): matrices, supports, thesis numbers.

Measured values are printed (``pytest -s``) and recorded as junit properties; the tolerances are
the framework's claims against numbers read off the thesis's plots (docs/validation.md).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks
from threadpoolctl import threadpool_limits

from railfw.errors import ConfigError
from railfw.interfaces import SupportValues
from railfw.kernels.dispersion import decay_rate_per_wave, dominant_dof, tracked_waves
from railfw.kernels.waveguide import cuton_frequencies, supported_stiffness
from railfw.models.rails.double_timoshenko import UIC60_DOUBLE, DoubleTimoshenkoRail
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers.base import TrackProblem
from railfw.solvers.continuous import ContinuousSolver, foundation_stiffness
from railfw.solvers.discrete import DiscreteGreenSolver

SPACING = 0.6
#: single Timoshenko beam of the same UIC 60 rail (ch. 6; docs/theory/rail_models.md#single-timoshenko-beam)
SINGLE = dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, shear_coefficient=0.4)


def ch2_supports(count: int) -> SupportValues:
    """Track of ch. 2 per support: K_p 350 MN/m, K_b 50 MN/m, M_s 162 kg, eta_p 0.25, eta_b 1.0."""
    full = lambda v: np.full(count, float(v))  # noqa: E731
    return SupportValues(full(350e6), full(0.25), full(162.0), full(50e6), full(1.0), full(0.0))


def double_rail(loss_factor: float) -> DoubleTimoshenkoRail:
    return DoubleTimoshenkoRail({**UIC60_DOUBLE, "loss_factor": loss_factor})


def continuous_problem(rail) -> TrackProblem:
    return TrackProblem(rail, PadSleeperBallast(), ch2_supports(1), np.zeros(1), "continuous", SPACING)


def report(record_property, name: str, value) -> None:
    print(f"{name}: {value}")
    record_property(name, value)


def peak_frequencies(freq, response, prominence_db: float = 0.5):
    level = 20 * np.log10(np.abs(response))
    peaks, _ = find_peaks(level, prominence=prominence_db)
    return freq[peaks]


# --------------------------------------------------------------------------------------------
# model definition
# --------------------------------------------------------------------------------------------


def test_matrices_are_eq_2_4_to_2_7_with_rail_loss_on_e_g_and_kf():
    eta = 0.02
    rail = double_rail(eta)
    m = rail.matrices(np.array([1000.0]))
    c = 1 + 1j * eta
    e, g, rho = 2.1e11 * c, 0.77e11 * c, 7850.0
    ah, ih, kh, af, i_f, kf_, kf = 7.09e-3, 30.40e-6, 0.45, 0.60e-3, 0.118e-6, 0.85, 5.33e9 * c
    sh, sf = g * ah * kh, g * af * kf_
    np.testing.assert_allclose(m.mass, rho * np.diag([ah, ih, af, i_f]), rtol=1e-14)
    np.testing.assert_allclose(m.d2, np.diag([sh, e * ih, sf, e * i_f]), rtol=1e-14)
    d1 = np.zeros((4, 4), complex)
    d1[0, 1], d1[1, 0], d1[2, 3], d1[3, 2] = -sh, sh, -sf, sf
    np.testing.assert_allclose(m.d1, d1, rtol=1e-14)
    stiffness = np.array([[kf, 0, -kf, 0], [0, sh, 0, 0], [-kf, 0, kf, 0], [0, 0, 0, sf]])
    np.testing.assert_allclose(m.stiffness, stiffness, rtol=1e-14)


def test_force_outputs_and_ports():
    rail = double_rail(0.01)
    assert rail.name == "double_timoshenko"
    assert rail.dof_names == ("u_h", "phi_h", "u_f", "phi_f")
    np.testing.assert_array_equal(rail.excitation(), [1, 0, 0, 0])
    outs = rail.outputs()
    assert [o.name for o in outs] == ["receptance", "foot_response"]
    np.testing.assert_array_equal(outs[0].vector, [1, 0, 0, 0])
    np.testing.assert_array_equal(outs[1].vector, [0, 0, 1, 0])
    assert all(o.units == "m/N" for o in outs)
    ports = rail.support_ports()
    assert [p.kind for p in ports] == ["translational"] * 2
    assert [p.pad_fraction for p in ports] == [0.5, 0.5]
    np.testing.assert_array_equal(np.stack([p.vector for p in ports], axis=1), np.eye(4)[:, [0, 2]])
    assert set(rail.parameter_names) == set(UIC60_DOUBLE)


@pytest.mark.parametrize(
    ("key", "value", "fragment"),
    [
        ("foot_stiffness", None, "missing"),
        ("foot_area", 600.0, "plausible"),  # mm^2 instead of m^2
        ("head_second_moment", -1.0, "positive"),
        ("loss_factor", 1.5, "plausible"),
        ("density", "heavy", "number"),
    ],
)
def test_parameter_validation_names_the_key(key, value, fragment):
    params = {**UIC60_DOUBLE, key: value}
    with pytest.raises(ConfigError) as err:
        DoubleTimoshenkoRail(params)
    assert err.value.key == f"rail.{key}"
    assert fragment in str(err.value)


def test_cuton_frequencies_k0_problem(record_property):
    m = double_rail(0.0).matrices(np.array([0.0]))
    cuts = cuton_frequencies(m.mass, m.stiffness)
    report(record_property, "cuton_frequencies_hz", [round(float(c), 2) for c in cuts])
    assert cuts[0] == 0.0  # rigid vertical motion of the whole section
    flapping = cuts[2]
    assert flapping == pytest.approx(5576.0, rel=0.005)  # 5576 Hz from the parameters (docs/validation.md)
    # closed form: the two masses on k_f, omega^2 = k_f (1/(rho A_h) + 1/(rho A_f))
    rho = UIC60_DOUBLE["density"]
    closed = np.sqrt(5.33e9 * (1 / (rho * 7.09e-3) + 1 / (rho * 0.60e-3))) / (2 * np.pi)
    assert flapping == pytest.approx(closed, rel=1e-10)
    # head rotation G A_h kappa_h / (rho I_h) -> 5.1 kHz; foot rotation cuts on above 32 kHz (ch. 2.3.2)
    assert cuts[1] == pytest.approx(np.sqrt(0.77e11 * 7.09e-3 * 0.45 / (rho * 30.40e-6)) / (2 * np.pi), rel=1e-10)
    assert cuts[3] > 32e3


# --------------------------------------------------------------------------------------------
# supports: the generic law with two half-pad ports is eq. 2.21 / 2.37
# --------------------------------------------------------------------------------------------


def _eq_2_21(omega, kp, eta_p, ms, kb, eta_b):
    kp1 = kp2 = kp * (1 + 1j * eta_p) / 2
    kb_ = kb * (1 + 1j * eta_b)
    den = kp1 + kp2 + kb_ - ms * omega**2
    z11 = kp1 * (kp2 + kb_ - ms * omega**2) / den
    z33 = kp2 * (kp1 + kb_ - ms * omega**2) / den
    z13 = -kp1 * kp2 / den
    return np.stack([np.stack([z11, z13], -1), np.stack([z13, z33], -1)], -2)


def test_support_law_reproduces_eq_2_37_discrete_and_2_21_continuous():
    omega = 2 * np.pi * np.array([10.0, 80.0, 300.0, 1000.0, 5600.0])
    rail = double_rail(0.01)
    law = PadSleeperBallast()
    values = SupportValues(
        np.array([350e6, 200e6]), np.array([0.25, 0.3]), np.array([162.0, 150.0]),
        np.array([50e6, 80e6]), np.array([1.0, 0.6]), np.zeros(2),
    )
    z = law.dynamic_stiffness(omega, values, rail.support_ports())  # (F, N, 2, 2)
    for n in range(2):
        expected = _eq_2_21(omega, 350e6 if n == 0 else 200e6, values.pad_loss_factor[n], values.sleeper_mass[n],
                            values.ballast_stiffness[n], values.ballast_loss_factor[n])
        np.testing.assert_allclose(z[:, n], expected, rtol=1e-12)
    # continuous: per-length values 583.3 MN/m^2, 83.3 MN/m^2, 270 kg/m
    problem = continuous_problem(rail)
    zc = foundation_stiffness(omega, problem)
    np.testing.assert_allclose(zc, _eq_2_21(omega, 350e6 / 0.6, 0.25, 162.0 / 0.6, 50e6 / 0.6, 1.0), rtol=1e-12)
    # K = K_R + [[Z11, 0, Z13, 0], 0, [Z31, 0, Z33, 0], 0] (eq. 2.23)
    k = supported_stiffness(rail.matrices(omega).stiffness, problem.port_matrix(), zc)
    extra = k - rail.matrices(omega).stiffness
    np.testing.assert_allclose(extra[:, [0, 0, 2, 2], [0, 2, 0, 2]], zc.reshape(-1, 4), rtol=1e-12)
    assert np.all(extra[:, [1, 3], :] == 0) and np.all(extra[:, :, [1, 3]] == 0)
    # the sleeper follows eq. 2.19: u_s = (k_p1 u_h + k_p2 u_f) / (k_p + k_b - m_s w^2)
    ratio = law.sleeper_transfer(omega, values, rail.support_ports())[:, 0]
    kp, kb = 350e6 * (1 + 0.25j), 50e6 * (1 + 1.0j)
    np.testing.assert_allclose(ratio, (kp / 2 / (kp + kb - 162 * omega**2))[:, None] * [1, 1], rtol=1e-12)


def test_green_function_matches_wavenumber_integral():
    """Independent check of the engine for the 4-DOF model: q(0) = (1/2 pi) int (H(k))^-1 f dk."""
    rail = double_rail(0.05)
    problem = continuous_problem(rail)
    omega = 2 * np.pi * np.array([300.0, 1500.0, 5600.0])
    solved = ContinuousSolver().solve(omega, problem, np.zeros(1)).point  # (F, 2)
    m = rail.matrices(omega)
    stiffness = supported_stiffness(m.stiffness, problem.port_matrix(), foundation_stiffness(omega, problem))
    k_max = 3000.0
    k = np.concatenate([np.linspace(0, 60, 120001)[:-1], np.linspace(60, k_max, 58801)])
    for i, w in enumerate(omega):
        integral = np.zeros(2, complex)
        for sign in (1.0, -1.0):
            kk = sign * k
            h = (kk[:, None, None] ** 2 * m.d2 + 1j * kk[:, None, None] * m.d1 - w**2 * m.mass + stiffness[i])
            q = np.linalg.solve(h, np.broadcast_to(rail.excitation().astype(complex), (k.size, 4))[..., None])[..., 0]
            integral += np.trapezoid(q[:, [0, 2]], k, axis=0)
        integral[0] += 2 / (m.d2[0, 0] * k_max)  # tail of 1/(G A_h kappa_h k^2)
        np.testing.assert_allclose(integral / (2 * np.pi), solved[i], rtol=2e-4)


# --------------------------------------------------------------------------------------------
# continuously supported rail (ch. 2.4)
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def continuous():
    freq = np.arange(20.0, 6500.5, 1.0)
    omega = 2 * np.pi * freq
    out = {"frequency": freq}
    with threadpool_limits(1):
        for eta in (0.0, 0.01):
            out[("double", eta)] = ContinuousSolver().solve(omega, continuous_problem(double_rail(eta)), np.zeros(1))
            single = TimoshenkoRail({**SINGLE, "loss_factor": eta})
            out[("single", eta)] = ContinuousSolver().solve(omega, continuous_problem(single), np.zeros(1))
    return out


@pytest.mark.parametrize("eta", [0.0, 0.01])
def test_continuous_point_receptance_peaks(continuous, eta, record_property):
    freq = continuous["frequency"]
    point = continuous[("double", eta)].point
    assert np.all(point[:, 0].imag <= 1e-18)  # passive
    peaks = peak_frequencies(freq, point[:, 0])
    report(record_property, f"continuous_peaks_hz_eta{eta}", peaks.tolist())
    assert peaks.size == 3
    computed = {0.0: (76.0, 544.0, 5705.0), 0.01: (76.0, 544.0, 5706.0)}[eta]  # docs/validation.md
    assert peaks == pytest.approx(computed, abs=1.0)  # one 1 Hz grid step
    assert peaks == pytest.approx([80.0, 520.0, 5600.0], rel=0.05)  # thesis plot readings


def test_continuous_foot_to_head_ratio(continuous, record_property):
    freq = continuous["frequency"]
    point = continuous[("double", 0.0)].point  # ch. 2.4: no rail damping
    ratio = np.abs(point[:, 1] / point[:, 0])
    i = int(np.argmax(ratio))
    report(record_property, "continuous_foot_head_ratio_max", (float(ratio[i]), float(freq[i])))
    assert ratio[i] == pytest.approx(8.62, rel=0.005) and freq[i] == pytest.approx(5626.0, abs=1.0)  # railfw
    assert 7.0 < ratio[i] < 13.0  # "up to a factor 10" near the foot-flapping cut-on
    assert freq[i] == pytest.approx(5600.0, rel=0.01)
    low = freq < 2000
    report(record_property, "continuous_foot_head_ratio_below_2k", (float(ratio[low].min()), float(ratio[low].max())))
    assert ratio[low].min() > 0.8 and ratio[low].max() < 1.25  # "very similar below 2000 Hz"
    assert ratio[low].min() == pytest.approx(0.88, abs=0.01) and ratio[low].max() == pytest.approx(1.16, abs=0.01)


@pytest.mark.parametrize("eta", [0.0, 0.01])
def test_continuous_head_matches_single_timoshenko_below_2khz(continuous, eta, record_property):
    freq = continuous["frequency"]
    double = continuous[("double", eta)].point[:, 0]
    single = continuous[("single", eta)].point[:, 0]
    diff = np.abs(20 * np.log10(np.abs(double / single)))
    low = freq <= 2000
    report(record_property, f"max_db_difference_single_below_2k_eta{eta}",
           (float(diff[low].max()), float(freq[low][np.argmax(diff[low])])))
    assert diff[low].max() < 1.5
    assert diff[(freq > 5500) & (freq < 5800)].max() > 4.0  # the single beam misses the foot-flapping peak


def _supported_waves(rail, freq):
    omega = 2 * np.pi * freq
    problem = continuous_problem(rail)
    m = rail.matrices(omega)
    stiffness = supported_stiffness(m.stiffness, problem.port_matrix(), foundation_stiffness(omega, problem))
    return tracked_waves(omega, m.mass, m.d2, m.d1, stiffness), m.mass


def _bending_decay(rail, freq):
    """Decay rate (dB/m) of the vertical bending wave: the tracked branch propagating best at 2 kHz."""
    (k, shapes), mass = _supported_waves(rail, freq)
    decay = decay_rate_per_wave(k)
    i2k = np.searchsorted(freq, 2000.0)
    bending = int(np.argmin(decay[i2k]))
    assert dominant_dof(shapes, mass)[i2k, bending] == 0  # u_h (or u): vertical bending
    assert k[i2k, bending].real == pytest.approx(7.8, rel=0.05)
    assert np.max(np.abs(np.diff(k[:, bending]))) < 0.2  # tracked continuously over the whole range
    return decay[:, bending]


def test_bending_wave_decay_levels_off_without_rail_damping(record_property):
    freq = np.arange(10.0, 6500.5, 5.0)
    double = _bending_decay(double_rail(0.0), freq)
    single = _bending_decay(TimoshenkoRail({**SINGLE, "loss_factor": 0.0}), freq)
    sel = {f: np.searchsorted(freq, f) for f in (1000, 2000, 3000, 4000, 5000, 5500, 6000, 6500)}
    report(record_property, "bending_decay_db_per_m", {f: round(float(double[i]), 3) for f, i in sel.items()})
    report(record_property, "single_timoshenko_decay_db_per_m", {f: round(float(single[i]), 3) for f, i in sel.items()})
    band = double[(freq >= 2500) & (freq <= 6500)]
    report(record_property, "bending_decay_2500_6500", (float(band.min()), float(band.mean()), float(band.max())))
    assert band.min() > 0.25 and band.max() < 0.5  # levels off around 0.4 dB/m (Fig. 2.8)
    assert np.mean(band) == pytest.approx(0.4, abs=0.08)
    # whereas the single Timoshenko beam keeps falling (Fig. 2.15)
    assert single[sel[6000]] < 0.2 < single[sel[2000]]
    assert double[sel[6000]] > 2.5 * single[sel[6000]]


# --------------------------------------------------------------------------------------------
# discretely supported rail (ch. 2.5.3)
# --------------------------------------------------------------------------------------------

BANDS = {"pinned_pinned": (900.0, 1200.0), "trough": (2600.0, 3050.0), "pinned_pinned_3": (4300.0, 4900.0),
         "foot_trough": (5550.0, 6000.0), "low": (30.0, 700.0)}
LAYOUTS = {"midspan": (np.arange(80) - 40 + 0.5) * SPACING, "sleeper": (np.arange(81) - 40) * SPACING}


@pytest.fixture(scope="module")
def discrete():
    freq = np.unique(np.concatenate([np.arange(lo, hi + 0.5, 2.0 if key == "low" else 1.0)
                                     for key, (lo, hi) in BANDS.items()]))
    rail = double_rail(0.01)
    out = {"frequency": freq}
    with threadpool_limits(1):
        for name, positions in LAYOUTS.items():
            problem = TrackProblem(rail, PadSleeperBallast(), ch2_supports(positions.size), positions, "discrete",
                                   SPACING)
            out[name] = DiscreteGreenSolver().solve(2 * np.pi * freq, problem, np.zeros(1)).point
    return out


def _band(discrete, name, key):
    freq = discrete["frequency"]
    sel = (freq >= BANDS[key][0]) & (freq <= BANDS[key][1])
    return freq[sel], 20 * np.log10(np.abs(discrete[name][sel]))


def test_discrete_midspan_pinned_pinned_and_troughs(discrete, record_property):
    assert np.all(discrete["midspan"][:, 0].imag <= 1e-18)
    f, level = _band(discrete, "midspan", "pinned_pinned")
    pp = f[np.argmax(level[:, 0])]
    f, level = _band(discrete, "midspan", "trough")
    trough = f[np.argmin(level[:, 0])]
    f, level = _band(discrete, "midspan", "pinned_pinned_3")
    pp3 = f[np.argmax(level[:, 0])]
    f, level = _band(discrete, "midspan", "foot_trough")
    foot_trough = f[np.argmin(level[:, 1])]
    flapping_peak = f[np.argmax(level[:, 1])]
    f, level = _band(discrete, "midspan", "low")
    low_peaks = peak_frequencies(f, 10 ** (level[:, 0] / 20))
    report(record_property, "discrete_midspan_hz",
           dict(pinned_pinned=float(pp), trough=float(trough), pinned_pinned_3=float(pp3),
                foot_trough=float(foot_trough), flapping_peak=float(flapping_peak), low_peaks=low_peaks.tolist()))
    # railfw's values (docs/validation.md) within one grid step (1 Hz; 2 Hz below 900 Hz) ...
    found = [pp, trough, pp3, foot_trough, flapping_peak]
    assert found == pytest.approx([1066.0, 2841.0, 4564.0, 5824.0, 5611.0], abs=1.0)
    assert low_peaks.size == 2 and low_peaks == pytest.approx([74.0, 504.0], abs=2.0)
    # ... and the thesis plot readings
    assert found == pytest.approx([1050.0, 2800.0, 4600.0, 5700.0, 5600.0], rel=0.025)
    assert low_peaks == pytest.approx([80.0, 520.0], rel=0.08)


def test_discrete_above_sleeper_troughs(discrete, record_property):
    assert np.all(discrete["sleeper"][:, 0].imag <= 1e-18)
    f, level = _band(discrete, "sleeper", "trough")
    trough = f[np.argmin(level[:, 0])]
    f, level = _band(discrete, "sleeper", "foot_trough")
    foot_trough = f[np.argmin(level[:, 1])]
    f, level = _band(discrete, "sleeper", "pinned_pinned")
    # above a sleeper the pinned-pinned frequency shows as a dip, not as a peak
    pp_dip = f[np.argmin(level[:, 0])]
    report(record_property, "discrete_sleeper_hz",
           dict(trough=float(trough), foot_trough=float(foot_trough), pinned_pinned_dip=float(pp_dip)))
    assert [trough, foot_trough, pp_dip] == pytest.approx([2841.0, 5728.0, 1102.0], abs=1.0)  # railfw, 1 Hz
    assert trough == pytest.approx(2800.0, rel=0.02)  # thesis plot readings
    assert foot_trough == pytest.approx(5700.0, rel=0.01)
    assert pp_dip == pytest.approx(1050.0, rel=0.06)
    # midspan and above-sleeper responses are similar at low frequency (ch. 2.5.3): same two peaks
    f, mid = _band(discrete, "midspan", "low")
    _, slp = _band(discrete, "sleeper", "low")
    peaks_mid = peak_frequencies(f, 10 ** (mid[:, 0] / 20))
    peaks_slp = peak_frequencies(f, 10 ** (slp[:, 0] / 20))
    report(record_property, "discrete_low_peaks_hz", dict(midspan=peaks_mid.tolist(), sleeper=peaks_slp.tolist()))
    np.testing.assert_allclose(peaks_slp, peaks_mid, atol=2.0 * 2)  # two grid steps (2 Hz)
    at_peaks = np.isin(f, peaks_mid)
    assert np.max(np.abs(mid[at_peaks, 0] - slp[at_peaks, 0])) < 3.0


def test_discrete_two_port_symmetry_folding_is_exact():
    """The folded (symmetric) and the full dense solve agree for the two-port rail."""
    rail = double_rail(0.01)
    omega = 2 * np.pi * np.array([80.0, 1050.0, 2800.0, 5600.0])
    for positions in (LAYOUTS["midspan"][30:50], LAYOUTS["sleeper"][30:51]):
        problem = TrackProblem(rail, PadSleeperBallast(), ch2_supports(positions.size), positions, "discrete", SPACING)
        folded = DiscreteGreenSolver("auto").solve(omega, problem, np.array([0.0, 1.3])).point
        full = DiscreteGreenSolver("off").solve(omega, problem, np.array([0.0, 1.3])).point
        np.testing.assert_allclose(folded, full, rtol=1e-9)
