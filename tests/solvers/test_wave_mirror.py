"""Mirror-image waves and the one-sided inward sweep of the wave solver (docs/theory/rail_models.md,
"Mirror-image waves"; docs/performance.md)."""

from __future__ import annotations

import numpy as np
import pytest

import railfw
from railfw.api import resolved_config
from railfw.assembly.track import build_track
from railfw.kernels.waveguide import parity_classes, waveguide_modes
from railfw.solvers import wave
from railfw.solvers.wave import WaveScatteringSolver

OMEGA = 2 * np.pi * np.linspace(50.0, 6000.0, 300)
POSITIONS = np.array([-2.1, -0.3, 0.0, 0.45, 0.9, 1.8, 7.2])
SYMMETRIC = np.array([-1.8, -0.9, 0.0, 0.9, 1.8])  # a periodic far field's chain covers the evaluation points


def _problem(experiment: str, excitation: str = "midspan", far_field: str = "free", extra: list[str] | None = None):
    plain = resolved_config(railfw.compose([f"+experiment={experiment}", *(extra or [])]))
    return build_track(plain["rail"], plain["track"], excitation, far_field)


@pytest.mark.parametrize("experiment", ["thesis/ch5_uniform", "thesis/fig2_12", "thesis/fig3_12"])
def test_left_going_waves_are_the_mirror_images_of_the_right_going_ones(experiment):
    """lambda_L = -lambda_R, Phi_L = T Phi_R, P_L = -P_R T, pair by pair, T = diag(+-1) of the mirror classes."""
    m = _problem(experiment).rail.matrices(OMEGA)
    odd = parity_classes(m.mass, m.d2, m.d1, m.stiffness)
    modes = waveguide_modes(OMEGA, m.mass, m.d2, m.d1, m.stiffness)
    sign = np.where(odd, -1.0, 1.0)
    np.testing.assert_array_equal(modes.exponents_left, -modes.exponents_right)
    np.testing.assert_array_equal(modes.shapes_left, sign[None, :, None] * modes.shapes_right)
    np.testing.assert_array_equal(modes.amplitudes_left, -modes.amplitudes_right * sign[None, None, :])
    assert np.all(modes.exponents_left.real > 0)  # still the waves that decay towards -z


def _sweeps(monkeypatch) -> list[tuple[int, int]]:
    """Record (steps swept on one side only, all steps) of each solve."""
    seen: list[tuple[int, int]] = []
    original = wave._mirror_steps

    def recording(tables, gains, rows, *args):
        seen.append((original(tables, gains, rows, *args), rows.shape[0]))
        return seen[-1][0]

    monkeypatch.setattr(wave, "_mirror_steps", recording)
    return seen


@pytest.mark.parametrize(("experiment", "excitation", "far_field"), [
    ("thesis/fig2_12", "midspan", "free"), ("thesis/fig3_12", "midspan", "free"),
    ("thesis/ch6_discrete", "midspan", "free"), ("thesis/ch5_uniform", "midspan", "periodic"),
    ("thesis/fig2_12", "sleeper", "free"), ("thesis/fig3_12", "sleeper", "free"),
    ("thesis/ch5_uniform", "sleeper", "periodic"),
])
def test_a_symmetric_track_is_swept_on_one_side_with_the_same_bits(experiment, excitation, far_field, monkeypatch):
    """Mid-span: every step shared; above a sleeper: all but the support at the excitation."""
    problem = _problem(experiment, excitation, far_field)
    positions = POSITIONS if far_field == "free" else SYMMETRIC
    seen = _sweeps(monkeypatch)
    one_side = WaveScatteringSolver(far_field).solve(OMEGA, problem, positions)
    [(shared, steps)] = seen
    assert shared == (steps if excitation == "midspan" else steps - 1) and steps >= 2
    both = WaveScatteringSolver(far_field, mirror=False).solve(OMEGA, problem, positions)
    for name in ("point", "transfer", "port_displacement"):
        np.testing.assert_array_equal(getattr(one_side, name), getattr(both, name))


#: 80 supports at mid-span positions, the one at 0.3 m moved to 0.35 m
_MOVED = "[" + ",".join(f"{0.6 * (k + 0.5) + (0.05 if k == 0 else 0.0):.2f}" for k in range(-40, 40)) + "]"


def _planned(extra: list[str]):
    """The track the receptance study solves (wheels attached) for the chapter 6 preset plus ``extra``."""
    from railfw.studies.receptance import ReceptanceStudy

    plain = resolved_config(railfw.compose(["+experiment=thesis/ch6_discrete", "study.tdr=false", *extra]))
    return ReceptanceStudy().prepare(plain).problem


@pytest.mark.parametrize(("extra", "mirrored"), [
    (["track.layout=explicit", "track.positions=" + _MOVED], False),  # not a mirror image near the centre
    (["vehicle.wheel_positions=[1.8]"], False),  # a passive wheel on one side
    (["vehicle.wheel_positions=[-1.8,1.8]"], True),  # a wheel on each side, mirror images
])
def test_layouts_and_wheels_decide_the_one_sided_sweep(extra, mirrored, monkeypatch):
    """Shared from the outer ends inwards up to the first step that is not a mirror image."""
    problem = _planned(extra)
    seen = _sweeps(monkeypatch)
    one_side = WaveScatteringSolver("free").solve(OMEGA, problem, POSITIONS)
    [(shared, steps)] = seen
    assert shared == steps if mirrored else 0 < shared < steps - 1
    both = WaveScatteringSolver("free", mirror=False).solve(OMEGA, problem, POSITIONS)
    for name in ("point", "transfer", "port_displacement", "attachment_displacement"):
        np.testing.assert_array_equal(getattr(one_side, name), getattr(both, name))


def test_shifted_supports_share_all_but_the_innermost_spans(monkeypatch):
    """The same uniform supports moved by a third of a span: no longer symmetric about the
    excitation, but seen from their free outer ends both halves are the same chain up to the
    innermost span (0.1 against 0.5 of a span), as far as the rounding of the shifted positions
    keeps the spans bitwise equal (spans are told apart bit by bit)."""
    from dataclasses import replace

    problem = _problem("thesis/ch6_discrete")
    shifted = replace(problem, positions=np.asarray(problem.positions) + 0.2)
    seen = _sweeps(monkeypatch)
    one = WaveScatteringSolver("free").solve(OMEGA, shifted, POSITIONS)
    both = WaveScatteringSolver("free", mirror=False).solve(OMEGA, shifted, POSITIONS)
    [(shared, steps)] = seen
    assert 0 < shared < steps
    for name in ("point", "transfer", "port_displacement"):
        np.testing.assert_array_equal(getattr(one, name), getattr(both, name))
