"""Multiple beam model for lateral vibration (thesis ch. 3, App. B/C; docs/theory/rail_models.md#multiple-beam-lateral).

Values measured with this implementation (recorded so that regressions show):

* k = 0 web-bending cut-ons: multiple beam I 1298.6 / 3631.6 Hz (thesis Table 3.1: 1299 / 3632),
  II 1236.9 / 3459.2 Hz (1237 / 3460); tuned set (App. C) 1353.6 / 4203.9 Hz (FE of the real
  UIC 60 section, ch. 3.7: 1358 / 4192).
* continuous track, point receptance peaks 94, 163, 389, 1481, 3660 Hz (thesis ~100, 160, 380,
  1400, 3600; the supports raise the first web-bending cut-on).
* continuous track, wave decay: lateral bending 0.57 dB/m at 1.5 kHz -> 2.44 dB/m at 3 kHz
  (thesis 0.5 -> 2.5); torsional wave peak 2.13 dB/m at ~2.36 kHz (thesis 2.1 at ~2.3 kHz).
  Re k = pi/d = 5.24 rad/m at 513 (I), 935 (II), 1762 Hz (III); 2 pi/d at 1548, 2381, 2657 Hz
  (thesis ~500, ~900, ~1700 and ~1600, ~2400, ~2600 Hz); k_I - k_II = 2.67 rad/m at 1.2 kHz (2.7).
* discrete track, mid-span excitation (N = 80, converged: N = 160 gives the same to 2 Hz):
  bending pinned-pinned 484 Hz (thesis ~500), torsional pinned-pinned in the foot displacement
  846 Hz (~850-900), web pinned-pinned in the rotations 1632 Hz (~1700); above a sleeper the
  point receptance has its trough at 500 Hz.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import find_peaks
from threadpoolctl import threadpool_limits

from railfw.errors import ConfigError
from railfw.interfaces import SupportValues
from railfw.kernels.decay import wave_decay_rate
from railfw.kernels.multi_beam import (
    effective_torsion_constants,
    multi_beam_section,
    web_element_mass,
    web_element_stiffness,
    web_transformation,
)
from railfw.kernels.waveguide import cuton_frequencies, supported_stiffness, wavenumbers
from railfw.models.rails.multi_beam import UIC60_LATERAL, UIC60_LATERAL_IW, UIC60_LATERAL_TUNED, MultiBeamRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers.base import TrackProblem
from railfw.solvers.continuous import ContinuousSolver, foundation_stiffness
from railfw.solvers.discrete import DiscreteGreenSolver

SPACING = 0.6


def lateral_supports(count: int) -> SupportValues:
    """Ch. 3 lateral track per support: K_p 50 MN/m, K_b 80 MN/m, K_pr 0.654 MN m, M_s 162 kg."""
    ones = np.ones(count)
    return SupportValues(50e6 * ones, 0.25 * ones, 162.0 * ones, 80e6 * ones, 0.6 * ones, 0.654e6 * ones)


def track(rail: MultiBeamRail, support: str, positions=(0.0,)) -> TrackProblem:
    positions = np.asarray(positions, dtype=float)
    return TrackProblem(rail, PadSleeperBallast(), lateral_supports(positions.size), positions, support, SPACING)


@pytest.fixture(scope="module")
def rail() -> MultiBeamRail:
    return MultiBeamRail(UIC60_LATERAL)


# ----------------------------------------------------------------------------- section matrices


def test_web_element_is_the_standard_cubic_beam_element():
    """B1/B2 are the Euler-Bernoulli element (head end first, slope = dv/dy with y up), K ~ EI/h^3."""
    h, rho, area, e, i_w = 0.114, 7850.0, 2.166e-3, 2.1e11, 0.63e-6
    m_w, k_w = web_element_mass(rho, area, h), web_element_stiffness(e, i_w, h).real
    # rigid-body motions of the web strip (translation, rotation about the foot end) cost no strain
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    rotation = np.array([h, 1.0, 0.0, 1.0])
    assert np.allclose(k_w @ translation, 0.0) and np.allclose(k_w @ rotation, 0.0, atol=1e-6 * e * i_w)
    # the mass matrix carries the strip's mass rho A_w and moment of inertia about the foot end
    assert translation @ m_w @ translation == pytest.approx(rho * area)
    assert rotation @ m_w @ rotation == pytest.approx(rho * area * h**2 / 3)
    # a unit lateral displacement of the head end with clamped ends needs 12 E I_w / h^3
    assert k_w[0, 0] == pytest.approx(12 * e * i_w / h**3)
    assert np.allclose(m_w, m_w.T) and np.allclose(k_w, k_w.T)


def test_section_structure(rail):
    mats = rail.matrices(np.array([1.0]))
    m, d2, d1, k = (np.asarray(a) for a in (mats.mass, mats.d2, mats.d1, mats.stiffness))
    assert np.allclose(m, m.T) and np.allclose(k, k.T) and np.allclose(d1, -d1.T)
    assert np.allclose(d2, np.diag(np.diag(d2)))
    # rigid lateral translation: total mass rho (A_h + A_w + A_f) = 59.96 kg/m (UIC 60: 60 kg/m)
    u = np.array([1.0, 0, 0, 1.0, 0, 0])
    assert (u @ m @ u).real == pytest.approx(7850 * (2.847e-3 + 2.166e-3 + 2.625e-3))
    assert (u @ m @ u).real == pytest.approx(60.0, rel=0.01)
    # rigid translation and rigid rotation about the rail axis (v = y theta) are strain-free at k = 0
    h_h, h_f, h_w = 0.0195, 0.00875, 0.114
    y_head = h_f + h_w + h_h  # head centre above the foot centre
    rotation = np.array([y_head, 0.0, 1.0, 0.0, 0.0, 1.0])
    assert np.allclose(k @ u, 0.0) and np.allclose(k @ rotation, 0.0, atol=1e-9 * np.abs(k).max())
    # D and G of B7/B8 with the web torsion shares of ch. 3.2.4
    shear, youngs = 0.77e11 * (1 + 0.01j), 2.1e11 * (1 + 0.01j)
    j_h, j_f = 0.9549e-6 + 0.2338e-6 / 3, 0.2471e-6 + 2 * 0.2338e-6 / 3
    assert np.allclose(
        np.diag(d2),
        [shear * 2.847e-3 * 0.85, youngs * 1.264e-6, shear * j_h,
         shear * 2.625e-3 * 0.85, youngs * 4.921e-6, shear * j_f],
    )
    assert d1[0, 1] == pytest.approx(-shear * 2.847e-3 * 0.85) and d1[3, 4] == pytest.approx(-shear * 2.625e-3 * 0.85)
    assert np.count_nonzero(d1) == 4


def test_torsion_constants_of_table_c1():
    """J_h + J_w/3 = 1.033e-6 and J_f + 2J_w/3 = 0.403e-6: Table C1, 'simplified version'."""
    j_h, j_f = effective_torsion_constants(0.9549e-6, 0.2471e-6, 0.2338e-6, include_web=True)
    assert j_h == pytest.approx(1.033e-6, rel=1e-3) and j_f == pytest.approx(0.403e-6, rel=2e-3)
    assert MultiBeamRail(UIC60_LATERAL_TUNED).torsion_constants() == (1.240e-6, 0.806e-6)


@pytest.mark.parametrize(
    ("preset", "expected"),
    [(UIC60_LATERAL, (1299.0, 3632.0)), (UIC60_LATERAL_IW, (1237.0, 3460.0))],
    ids=["multiple_beam_I", "multiple_beam_II"],
)
def test_web_bending_cuton_frequencies_table_3_1(preset, expected):
    mats = MultiBeamRail({**preset, "loss_factor": 0.0}).matrices(np.array([1.0]))
    cuts = cuton_frequencies(mats.mass, mats.stiffness)
    assert cuts[:2] == pytest.approx([0.0, 0.0], abs=1e-6)  # rigid translation and rotation
    assert cuts[2] == pytest.approx(expected[0], rel=0.005)
    assert cuts[3] == pytest.approx(expected[1], rel=0.005)


def test_tuned_set_reproduces_real_uic60_cutons():
    """App. C: the tuned model matches the FE model of the real UIC 60 (1358 / 4192 Hz, ch. 3.7)."""
    mats = MultiBeamRail({**UIC60_LATERAL_TUNED, "loss_factor": 0.0}).matrices(np.array([1.0]))
    cuts = cuton_frequencies(mats.mass, mats.stiffness)
    assert cuts[2] == pytest.approx(1358.0, rel=0.01) and cuts[3] == pytest.approx(4192.0, rel=0.01)


def test_ports_excitation_and_outputs(rail):
    assert np.allclose(rail.excitation(), [1, 0, 0.0195, 0, 0, 0])
    outs = rail.outputs()
    assert outs[0].name == "receptance" and np.allclose(outs[0].vector, [1, 0, 0.0195, 0, 0, 0])
    assert [o.name for o in outs[1:]] == ["head_displacement", "head_rotation", "foot_displacement", "foot_rotation"]
    assert all(o.group == "cross_receptance" for o in outs[1:])
    assert [o.units for o in outs] == ["m/N", "m/N", "rad/N", "m/N", "rad/N"]
    translational, rotational = rail.support_ports()
    assert translational.kind == "translational" and translational.pad_fraction == 1.0
    assert np.allclose(translational.vector, [0, 0, 0, 1, 0, -0.00875])
    assert rotational.kind == "rotational" and np.allclose(rotational.vector, np.eye(6)[5])


def test_parameter_validation():
    with pytest.raises(ConfigError, match="rail.web_height"):
        MultiBeamRail({k: v for k, v in UIC60_LATERAL.items() if k != "web_height"})
    with pytest.raises(ConfigError, match="rail.head_half_height"):
        MultiBeamRail({**UIC60_LATERAL, "head_half_height": 19.5})  # mm instead of m
    with pytest.raises(ConfigError, match="rail.include_web_torsion"):
        MultiBeamRail({**UIC60_LATERAL, "include_web_torsion": "maybe"})
    without_jw = {k: v for k, v in UIC60_LATERAL_TUNED.items() if k != "web_torsion_constant"}
    assert MultiBeamRail(without_jw).torsion_constants() == (1.240e-6, 0.806e-6)


def test_kernel_matches_rail_model(rail):
    j_h, j_f = rail.torsion_constants()
    direct = multi_beam_section(
        2.1e11, 0.77e11, 7850, 2.847e-3, 1.264e-6, 1.625e-6, j_h, 2.625e-3, 4.921e-6, 4.988e-6, j_f,
        0.85, 0.85, 2.166e-3, 0.630e-6, 0.114, 0.0195, 0.00875,
    )
    t = web_transformation(0.0195, 0.00875)
    assert np.allclose(t @ np.array([1.0, 0, 0.0, 0, 0, 0]), [1, 0, 0, 0])
    assert np.allclose(MultiBeamRail({**UIC60_LATERAL, "loss_factor": 0.0}).matrices(np.ones(1)).stiffness, direct[3])


# ----------------------------------------------------------------------------- Green's function symmetry


@pytest.mark.parametrize("supported", [False, True], ids=["free", "continuous"])
def test_green_function_reciprocity_and_mirror_symmetry(rail, supported):
    """L = -D d2 - G d - (w^2 M - K) with M, K, D symmetric and G antisymmetric is formally
    self-adjoint under the bilinear pairing (integrating G q' by parts flips the sign twice), so
    g(z, z') = g(z', z)^T: g_ij(z) = g_ji(-z) with no sign changes, also with damping. Mirroring
    z -> -z flips the bending rotations psi: g(-z) = P g(z) P, P = diag(1, -1, 1, 1, -1, 1); together
    g_ij(z) = P_i P_j g_ji(z), i.e. psi-vs-other entries are antisymmetric."""
    omega = 2 * np.pi * np.array([150.0, 900.0, 2300.0, 4000.0])
    foundation = foundation_stiffness(omega, track(rail, "continuous")) if supported else None
    g = rail.green_function(omega, foundation)(np.array([0.37, -0.37, 0.0, 1.9]), np.eye(6), np.eye(6))
    mirror = np.diag([1.0, -1, 1, 1, -1, 1])
    scale = np.abs(g).max()
    assert np.abs(g[:, 0] - np.swapaxes(g[:, 1], -1, -2)).max() <= 1e-10 * scale
    assert np.abs(g[:, 1] - mirror @ g[:, 0] @ mirror).max() <= 1e-10 * scale
    assert np.abs(g[:, 3] - mirror @ np.swapaxes(g[:, 3], -1, -2) @ mirror).max() <= 1e-10 * scale
    assert np.abs(g[:, 2] - np.swapaxes(g[:, 2], -1, -2)).max() <= 1e-10 * scale  # z = 0
    # generalised point receptances are passive (Im <= 0 with exp(+i w t))
    assert np.all(np.diagonal(g[:, 2], axis1=-2, axis2=-1).imag < 0)


# ----------------------------------------------------------------------------- continuous track


def test_continuous_foundation_is_eq_3_7(rail):
    omega = 2 * np.pi * np.array([50.0, 700.0])
    z = foundation_stiffness(omega, track(rail, "continuous"))
    kp, kb, ms, kpr = 83.33e6 * (1 + 0.25j), 133.33e6 * (1 + 0.6j), 270.0, 1.09e6 * (1 + 0.25j)
    z_t = kp * (kb - ms * omega**2) / (kp + kb - ms * omega**2)
    assert np.allclose(z[:, 0, 0], z_t, rtol=1e-3) and np.allclose(z[:, 1, 1], kpr, rtol=1e-3)
    assert np.allclose(z[:, 0, 1], 0.0) and np.allclose(z[:, 1, 0], 0.0)


def test_continuous_point_receptance_peaks(rail):
    """Fig. 3.10: peaks at about 100, 160, 380, 1400 and 3600 Hz; measured 94, 163, 389, 1481, 3660."""
    freq = np.arange(50.0, 5000.0, 5.0)
    response = ContinuousSolver().solve(2 * np.pi * freq, track(rail, "continuous"), np.zeros(1))
    alpha = response.point[:, 0]
    assert np.all(alpha.imag < 0)
    peaks, _ = find_peaks(np.abs(alpha))
    assert freq[peaks] == pytest.approx([94.0, 163.0, 389.0, 1481.0, 3660.0], abs=5.0)  # railfw, one 5 Hz step
    assert freq[peaks] == pytest.approx([100.0, 160.0, 380.0, 1400.0, 3600.0], rel=0.065)  # thesis plot readings
    assert freq[peaks][3] > 1400.0  # the foundation stiffens web bending I above its free cut-on 1299 Hz
    # Fig. 3.11: the head usually responds more than the foot, and the head displacement has
    # almost no peak at the second web-bending cut-on, whereas the rotations do
    head_v, head_r, foot_v = (np.abs(response.point[:, j]) for j in (1, 2, 3))
    assert np.mean(head_v > foot_v) > 0.8
    band = (freq > 3300) & (freq < 4000)
    assert head_v[band].max() / np.median(head_v[band]) < 1.3
    assert head_r[band].max() / np.median(head_r[band]) > 2.0


@pytest.fixture(scope="module")
def supported_waves(rail):
    """Propagating waves of the damped, continuously supported rail ranked by Re k (wave I first)."""
    freq = np.arange(1000.0, 3001.0, 10.0)
    omega = 2 * np.pi * freq
    mats = rail.matrices(omega)
    ports = np.stack([port.vector for port in rail.support_ports()], axis=1)
    foundation = foundation_stiffness(omega, track(rail, "continuous"))
    stiffness = supported_stiffness(mats.stiffness, ports, foundation)  # K_R + B Z B^T
    k = wavenumbers(omega, mats.mass, mats.d2, mats.d1, stiffness)
    ranked = np.take_along_axis(k, np.argsort(-k.real, axis=1), axis=1)
    return freq, k, ranked


def test_wave_identification_is_continuous(supported_waves):
    """Waves I (lateral bending) and II (torsional) are the two shortest propagating waves; their
    ranking by Re k has no crossing here, so it is the same as following each branch."""
    freq, k, ranked = supported_waves
    for wave in (0, 1):
        assert np.all(np.abs(ranked[:, wave].imag) < 0.1 * ranked[:, wave].real)
        assert np.all(np.abs(np.diff(ranked[:, wave])) < 0.5)
    assert np.all(ranked[:, 0].real - ranked[:, 1].real > 0.4)
    try:
        from railfw.kernels.dispersion import track_branches
    except ImportError:  # pragma: no cover - optional cross-check
        return
    branches = track_branches(2 * np.pi * freq, k)
    for wave in (0, 1):
        column = np.argmin(np.abs(branches[0] - ranked[0, wave]))
        assert np.allclose(branches[:, column], ranked[:, wave])


def test_lateral_bending_wave_decay(supported_waves):
    """Fig. 3.9: wave I decay rises steadily from 0.5 to 2.5 dB/m over 1.5-3 kHz (measured 0.57 -> 2.44)."""
    freq, _, ranked = supported_waves
    decay = wave_decay_rate(ranked[:, 0])
    band = (freq >= 1500) & (freq <= 3000)
    # railfw (docs/validation.md: 0.57 -> 2.44 dB/m), then the thesis reading off Fig. 3.9
    assert decay[freq == 1500][0] == pytest.approx(0.564, abs=0.005)
    assert decay[freq == 3000][0] == pytest.approx(2.445, abs=0.005)
    assert decay[freq == 1500][0] == pytest.approx(0.5, abs=0.1)
    assert decay[freq == 3000][0] == pytest.approx(2.5, abs=0.1)
    assert np.all(np.diff(decay[band]) > 0)


def test_torsional_wave_decay_peak(supported_waves):
    """Fig. 3.9: the torsional wave's decay peaks at 2.1 dB/m at about 2300 Hz (measured 2.13 at ~2360)."""
    freq, _, ranked = supported_waves
    decay = wave_decay_rate(ranked[:, 1])
    band = (freq >= 1800) & (freq <= 3000)
    peak = np.argmax(decay[band])
    # railfw (docs/validation.md: 2.13 dB/m at 2355 Hz; this grid has 10 Hz steps), then the thesis reading
    assert decay[band][peak] == pytest.approx(2.132, abs=0.005) and freq[band][peak] == pytest.approx(2355.0, abs=10.0)
    assert decay[band][peak] == pytest.approx(2.1, abs=0.1)
    assert freq[band][peak] == pytest.approx(2300.0, rel=0.03)
    assert decay[freq == 1500][0] < 1.0 and decay[freq == 3000][0] < 1.5  # a peak, not a rise


def test_wavelengths_at_span_multiples(supported_waves):
    """Ch. 3.5.3 / 3.6: Re k = 2 pi/d (10.4 rad/m) near 1600 (I) and 2400 Hz (II); k_I - k_II = 2.7 rad/m at 1.2 kHz."""
    freq, _, ranked = supported_waves
    k_span = 2 * np.pi / SPACING
    assert freq[np.argmax(ranked[:, 0].real >= k_span)] == pytest.approx(1600.0, rel=0.06)
    assert freq[np.argmax(ranked[:, 1].real >= k_span)] == pytest.approx(2400.0, rel=0.05)
    at_1200 = ranked[freq == 1200][0]
    assert (at_1200[0] - at_1200[1]).real == pytest.approx(2.7, abs=0.15)


# ----------------------------------------------------------------------------- discrete track


def _discrete(rail, positions, freq):
    with threadpool_limits(1):
        return DiscreteGreenSolver().solve(2 * np.pi * freq, track(rail, "discrete", positions), np.zeros(1)).point


MIDSPAN = (np.arange(80) - 40 + 0.5) * SPACING
ABOVE_SLEEPER = (np.arange(81) - 40) * SPACING


def _peak(freq, values):
    magnitude = np.abs(values)
    i = np.argmax(magnitude)
    return freq[i], magnitude[i] / np.median(magnitude)


def test_discrete_pinned_pinned_resonances(rail):
    """Fig. 3.12, 3.14: pinned-pinned at ~500 Hz (bending, point receptance), ~850-900 Hz (torsion, foot
    displacement), ~1700 Hz (web bending, rotations); measured 484, 846, 1632 Hz at mid-span."""
    bending = np.arange(400.0, 601.0, 4.0)
    torsion = np.arange(750.0, 1001.0, 4.0)
    web = np.arange(1500.0, 1901.0, 4.0)
    f_a, sharp_a = _peak(bending, _discrete(rail, MIDSPAN, bending)[:, 0])
    f_b, sharp_b = _peak(torsion, _discrete(rail, MIDSPAN, torsion)[:, 3])
    web_response = _discrete(rail, MIDSPAN, web)
    f_c, sharp_c = _peak(web, web_response[:, 2])
    f_c_foot, _ = _peak(web, web_response[:, 4])
    assert f_a == pytest.approx(500.0, rel=0.05) and sharp_a > 2.0
    assert 850.0 * 0.95 <= f_b <= 900.0 * 1.05 and sharp_b > 3.0
    assert f_c == pytest.approx(1700.0, rel=0.05) and sharp_c > 3.0
    assert f_c_foot == pytest.approx(f_c, abs=8.0)  # head and foot rotations resonate together
    # above a sleeper the bending pinned-pinned frequency gives a trough of the point receptance
    above = np.abs(_discrete(rail, ABOVE_SLEEPER, bending)[:, 0])
    assert bending[np.argmin(above)] == pytest.approx(f_a, rel=0.05)


def test_discrete_track_low_and_high_frequency_limits(rail):
    """Below ~400 Hz mid-span and above-sleeper receptances are almost the same and similar to the
    continuous track (Fig. 3.12 vs 3.10; measured |mid/above| <= 1.05 to 250 Hz, |mid/continuous|
    1.04-1.34, largest near the 100 Hz track resonance: the torsional decay length sqrt(GJ/k_pr) =
    0.32 m is shorter than the span, so discreteness shows even here). At high frequency the
    supports matter little and mid-span and above-sleeper agree again (within 2 % at 4.3-4.5 kHz)."""
    freq = np.array([60.0, 100.0, 160.0, 250.0, 380.0, 4300.0, 4500.0])
    mid = _discrete(rail, MIDSPAN, freq)[:, 0]
    above = _discrete(rail, ABOVE_SLEEPER, freq)[:, 0]
    cont = ContinuousSolver().solve(2 * np.pi * freq, track(rail, "continuous"), np.zeros(1)).point[:, 0]
    assert np.all(mid.imag < 0) and np.all(above.imag < 0)

    def within(a, b, factor):
        return np.all(np.abs(np.log(np.abs(a / b))) < np.log(factor))

    low, high = freq < 300, freq > 4000
    assert within(mid[low], above[low], 1.1)
    assert within(mid[freq < 400], cont[freq < 400], 1.5)
    assert within(mid[high], above[high], 1.05)


def test_outputs_in_two_groups_are_refused_before_computing(monkeypatch):
    from dataclasses import replace

    import railfw
    from railfw.api import resolved_config
    from railfw.errors import ModelDomainError
    from railfw.models.rails.multi_beam import MultiBeamRail
    from railfw.studies.receptance import ReceptanceStudy

    outputs = MultiBeamRail.outputs

    def two_groups(self):
        found = list(outputs(self))
        last = max(i for i, out in enumerate(found) if out.group is not None)
        found[last] = replace(found[last], group="other_group")
        return found

    monkeypatch.setattr(MultiBeamRail, "outputs", two_groups)
    cfg = resolved_config(railfw.compose(["rail=uic60_lateral", "track=ch3_lateral", "frequency.num=10"]))
    with pytest.raises(ModelDomainError, match="form the groups .*other_group.*one 'output' axis"):
        ReceptanceStudy().prepare(cfg)
