"""Wheels (point attachments) in the wave scattering solver.

The attachments are checked against independent constructions: a wheel standing at a support is
that support with the wheel's stiffness added; W wheels follow from the track without wheels by
superposition (the rail displacement y at the wheels solves (I + Z H) y = a, H the receptances
between the wheel positions, a those from the excitation: thesis eq. 6.23-6.35), whose
receptances come from separate solves of the wheel-free track with the force moved. Errors are
relative to the largest magnitude per frequency (``relative_error``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest
from test_wave_solver import OMEGA, SPACING, _library_rail, assert_same_response, midspan, relative_error
from wheel_closed_forms import receptance_with_wheels, wheel_forces

from railfw.errors import ModelDomainError
from railfw.interfaces import SupportLaw, SupportValues
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers.base import Attachments, TrackProblem, TrackResponse
from railfw.solvers.discrete import DiscreteGreenSolver
from railfw.solvers.wave import WaveScatteringSolver

UIC60 = {
    "E": 2.1e11, "G": 0.77e11, "density": 7850.0, "area": 7.69e-3, "second_moment": 30.55e-6,
    "shear_coefficient": 0.4, "loss_factor": 0.01,
}
WHEEL_MASS, MODAL_STIFFNESS, CONTACT_STIFFNESS = 600.0, 4.39e9, 1.14e9  # kg, N/m, N/m


@dataclass(frozen=True)
class SimpleWheels:
    """W simple wheels on their contact springs: Z = 1 / (alpha_W + alpha_C), times ``scale``.

    alpha_W = 1/K_M - 1/(M omega^2) (mass and modal spring, eq. 6.9), alpha_C = 1/K_H (eq. 6.25).
    ``ports`` > 1: the wheel acts on the first port only (the others carry zero stiffness).
    """

    count: int
    scale: float = 1.0
    ports: int = 1

    def dynamic_stiffness(self, omega: np.ndarray) -> np.ndarray:
        alpha = 1 / MODAL_STIFFNESS - 1 / (WHEEL_MASS * omega**2) + 1 / CONTACT_STIFFNESS
        out = np.zeros((omega.size, self.count, self.ports, self.ports), dtype=complex)
        out[:, :, 0, 0] = (self.scale / alpha)[:, None]
        return out


def wheel_impedance(omega: np.ndarray) -> np.ndarray:
    """Z of one simple wheel, (F,) N/m."""
    return SimpleWheels(1).dynamic_stiffness(omega)[:, 0, 0, 0]


class WheelOnMarkedSupports(SupportLaw):
    """Test law: pad, sleeper and ballast, plus one simple wheel on the first port of every support whose
    pad rotational stiffness is 1 (a marker: the Timoshenko and double-beam rails have no rotational port)."""

    name = "wheel_on_marked_supports_test"

    def dynamic_stiffness(self, omega, values, ports):
        stiffness = PadSleeperBallast().dynamic_stiffness(omega, values, ports).copy()
        marked = np.asarray(values.pad_rotational_stiffness) == 1.0
        stiffness[:, marked, 0, 0] += wheel_impedance(omega)[:, None]
        return stiffness


def values(count: int, rng: np.random.Generator | None = None) -> SupportValues:
    """Chapter-6 supports (per support, SI); with ``rng`` the ballast stiffness varies +-50 %."""
    full = lambda value: np.full(count, value, dtype=float)  # noqa: E731
    ballast = full(50e6) if rng is None else 50e6 * rng.uniform(0.5, 1.5, count)
    return SupportValues(full(350e6), full(0.25), full(162.0), ballast, full(1.0), full(0.0))


def wheel_track(positions, wheels=(), rail=None, support_values=None, vectors=None, law=None) -> TrackProblem:
    rail = rail or TimoshenkoRail(UIC60)
    positions = np.asarray(positions, dtype=float)
    wheels = np.asarray(wheels, dtype=float)
    attachments = None
    if wheels.size:
        vectors = rail.excitation()[:, None] if vectors is None else vectors
        attachments = Attachments(wheels, vectors, law or SimpleWheels(wheels.size, ports=vectors.shape[1]))
    support_values = support_values or values(positions.size)
    return TrackProblem(rail, PadSleeperBallast(), support_values, positions, "discrete", SPACING, attachments)


def superposed(problem: TrackProblem, solver: WaveScatteringSolver, at: np.ndarray, omega=OMEGA) -> np.ndarray:
    """Receptance (F, P) at ``at`` with the wheels, from solves of the track without them (eq. 6.23-6.35).

    A unit force at z_j on the wheel-free track is the same track with positions shifted by -z_j.
    """
    wheels = problem.attachments.positions
    bare = replace(problem, attachments=None)

    def response(source: float, points: np.ndarray) -> np.ndarray:  # (F, P): force at source, response at points
        shifted = replace(bare, positions=problem.positions - source)
        return solver.solve(omega, shifted, points - source).transfer

    a = response(0.0, wheels)  # (F, W)
    h = np.stack([response(z, wheels) for z in wheels], axis=-1)  # (F, W receiver, W source)
    forces = wheel_forces(h, a, problem.attachments.dynamic_stiffness(omega)[:, :, 0, 0])  # P/F (F, W)
    to_points = np.stack([response(z, at) for z in wheels], axis=-1)  # (F, P, W)
    return receptance_with_wheels(response(0.0, at), to_points, forces)


AT = np.round(np.array([-7.3, -1.8, -0.45, 0.0, 0.6, 1.8, 2.55, 6.0, 12.3]), 6)
FAR_FIELDS = ["free", "periodic"]


# --------------------------------------------------------------------------------------------
# a wheel at a support; a wheel without stiffness
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("far_field", FAR_FIELDS)
@pytest.mark.parametrize("rail", ["timoshenko", "double_timoshenko"])
def test_wheel_at_a_support_is_that_support_with_the_wheel_stiffness_added(far_field, rail):
    rail_model = TimoshenkoRail(UIC60) if rail == "timoshenko" else _library_rail(rail)
    z = midspan(60)
    k = int(np.argmin(np.abs(z - 1.5)))
    solver = WaveScatteringSolver(far_field=far_field)
    with_wheel = solver.solve(OMEGA, wheel_track(z, [z[k]], rail=rail_model), AT)
    marked = values(z.size)
    marked.pad_rotational_stiffness[k] = 1.0
    reference = solver.solve(
        OMEGA, TrackProblem(rail_model, WheelOnMarkedSupports(), marked, z, "discrete", SPACING), AT
    )
    assert_same_response(with_wheel, reference, tolerance=1e-10)
    assert with_wheel.attachment_displacement.shape == (OMEGA.size, 1, 1)
    # C is the first port vector B: the wheel's displacement is the support's first port displacement
    assert relative_error(with_wheel.attachment_displacement[:, 0, 0], reference.port_displacement[:, k, 0]) <= 1e-10
    # and the wheel does something: up to several dB near the anti-resonance of the wheel on its contact spring
    bare = solver.solve(OMEGA, wheel_track(z, rail=rail_model), AT)
    assert np.max(np.abs(20 * np.log10(np.abs(with_wheel.point[:, 0] / bare.point[:, 0])))) > 3.0


def test_extra_attachment_ports_of_zero_stiffness_change_nothing():
    """q = 2 > p = 1 (a second port on the rotation, zero stiffness): the port count is padded to 2."""
    z = midspan(40)
    solver = WaveScatteringSolver(far_field="periodic")
    one = solver.solve(OMEGA, wheel_track(z, [1.1, -2.0]), AT)
    two = solver.solve(OMEGA, wheel_track(z, [1.1, -2.0], vectors=np.eye(2)), AT)
    assert_same_response(two, one, tolerance=1e-12)
    assert two.attachment_displacement.shape == (OMEGA.size, 2, 2)
    assert relative_error(two.attachment_displacement[..., 0], one.attachment_displacement[..., 0]) <= 1e-12


@pytest.mark.parametrize("far_field", FAR_FIELDS)
@pytest.mark.parametrize("where", [[1.8], [0.3, 2.1, -4.2]], ids=["between", "at-supports"])
def test_wheel_without_stiffness_changes_nothing(far_field, where):
    z = midspan(50)
    solver = WaveScatteringSolver(far_field=far_field)
    bare = solver.solve(OMEGA, wheel_track(z), AT)
    zero = solver.solve(OMEGA, wheel_track(z, where, law=SimpleWheels(len(where), scale=0.0)), AT)
    assert_same_response(zero, bare, tolerance=1e-12)
    # the free rail's displacement at the wheel is the receptance there
    transfer = solver.solve(OMEGA, wheel_track(z), np.asarray(where)).transfer
    assert relative_error(zero.attachment_displacement[..., 0], transfer) <= 1e-12


def test_wheel_at_mid_span_cancels_the_pinned_pinned_peak():
    """Chapter-6 discrete track, excitation and wheel at mid-span 1.8 m apart (thesis ch. 6.4)."""
    frequency = np.arange(700.0, 1400.0, 2.0)
    omega = 2 * np.pi * frequency
    solver = WaveScatteringSolver(far_field="periodic")
    bare = np.abs(solver.solve(omega, wheel_track(midspan(200)), np.zeros(0)).point[:, 0])
    result = solver.solve(omega, wheel_track(midspan(200), [1.8]), np.zeros(0))
    wheel = np.abs(result.point[:, 0])
    pinned = int(np.argmax(bare))
    assert 1040 < frequency[pinned] < 1080  # the pinned-pinned peak of the bare track (1058 Hz)
    band = (frequency > 960) & (frequency < 1120)
    inner = band[1:-1] & (wheel[1:-1] > wheel[:-2]) & (wheel[1:-1] > wheel[2:])
    assert not inner.any() and wheel[pinned] < 0.4 * bare[pinned]  # no peak left: 1.37e-9 against 4.5e-9 m/N
    force = np.abs(wheel_impedance(omega) * result.attachment_displacement[:, 0, 0])  # |P / F|
    above = (frequency > 1090) & (frequency < 1160)
    assert force[pinned] < 1 and np.all(force[above] > 1.1) and force.max() > 1.8  # max 1.99 at 1134 Hz


# --------------------------------------------------------------------------------------------
# W wheels against the superposition of wheel-free solves
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("far_field", FAR_FIELDS)
@pytest.mark.parametrize("rail", ["timoshenko", "double_timoshenko", "multi_beam"])
def test_two_wheels_equal_the_superposition_of_wheel_free_solves(far_field, rail):
    """Double beam (wheel on the head) and lateral multiple beam (lateral wheel at the top of the head), to 5 kHz."""
    rail_model = TimoshenkoRail(UIC60) if rail == "timoshenko" else _library_rail(rail)
    omega = OMEGA if rail == "timoshenko" else 2 * np.pi * np.arange(50.0, 5000.0 + 1e-9, 25.0)
    problem = wheel_track(midspan(60), [1.8, -3.65], rail=rail_model)
    solver = WaveScatteringSolver(far_field=far_field)
    result = solver.solve(omega, problem, AT)
    assert relative_error(result.transfer, superposed(problem, solver, AT, omega)) <= 1e-9
    assert relative_error(result.point[:, 0], superposed(problem, solver, np.zeros(1), omega)[:, 0]) <= 1e-9


@pytest.mark.parametrize("wheels", [[1.8], [-1.25, 2.1], [-18.0, -16.2, -3.6, -1.8, 1.85, 3.6, 16.2, 18.0]],
                         ids=["one", "two", "eight"])
@pytest.mark.parametrize("layout", ["midspan", "irregular"])
def test_wave_and_dense_solvers_agree_with_wheels(wheels, layout):
    """Free far field (the dense solver's finite layout), chapter-6 discrete track, 1e-8 relative."""
    rng = np.random.default_rng(12)
    z = midspan(80) if layout == "midspan" else np.round(np.cumsum(rng.uniform(0.45, 0.75, 80)) - 24.07, 6)
    support_values = values(z.size) if layout == "midspan" else values(z.size, rng)
    problem = wheel_track(z, wheels, support_values=support_values)
    at = np.round(np.concatenate([AT, [-16.9, 20.1]]), 6)
    dense = DiscreteGreenSolver(symmetry="off").solve(OMEGA, problem, at)
    wave = WaveScatteringSolver().solve(OMEGA, problem, at)
    assert_same_response(wave, dense, tolerance=1e-8)
    assert relative_error(wave.attachment_displacement, dense.attachment_displacement) <= 1e-8
    assert relative_error(wave.point, dense.point) <= 1e-10


@pytest.mark.parametrize("rail", ["double_timoshenko", "multi_beam"])
def test_wave_and_dense_solvers_agree_with_wheels_on_multi_port_rails(rail):
    omega = 2 * np.pi * np.arange(50.0, 5000.0 + 1e-9, 50.0)
    problem = wheel_track(midspan(40), [-1.25, 1.8], rail=_library_rail(rail))
    dense = DiscreteGreenSolver(symmetry="off").solve(omega, problem, AT)
    wave = WaveScatteringSolver().solve(omega, problem, AT)
    assert_same_response(wave, dense, tolerance=1e-8)
    assert relative_error(wave.attachment_displacement, dense.attachment_displacement) <= 1e-8


def test_eight_wheels_on_an_irregular_track_equal_the_superposition():
    rng = np.random.default_rng(4)
    z = np.round(np.cumsum(rng.uniform(0.45, 0.75, 70)) - 21.13, 6)
    train = np.array([-14.2, -12.4, -4.8, -3.0, 1.8, 3.6, 11.2, 13.0])
    problem = wheel_track(z, train, support_values=values(z.size, rng))
    solver = WaveScatteringSolver()
    result = solver.solve(OMEGA, problem, AT)
    assert relative_error(result.transfer, superposed(problem, solver, AT)) <= 1e-9


# --------------------------------------------------------------------------------------------
# uniform tails: the chain holds only the central region
# --------------------------------------------------------------------------------------------


def _loaded_like(count: int) -> SupportValues:
    """Stiffer pads and ballast on the 12 supports around the centre (like a preloaded track), uniform elsewhere."""
    out = values(count)
    centre = np.arange(count // 2 - 6, count // 2 + 6)
    out.pad_stiffness[centre] *= np.linspace(1.5, 3.0, 12)
    out.ballast_stiffness[centre] *= np.linspace(2.0, 1.2, 12)
    return out


CASES = {
    "uniform": (midspan(120), (), None),
    "loaded-like": (midspan(120), (), _loaded_like(120)),
    "wheels": (midspan(120), (1.8, 3.6, -1.8, -3.6), None),
    "loaded-wheels": (midspan(120), (1.8, 3.6, -1.8, -3.6), _loaded_like(120)),
    "wheels-at-supports-one-sided": (np.arange(100) * SPACING - 2.7, (0.3, 9.9, 11.7), None),
}


@pytest.mark.parametrize("far_field", FAR_FIELDS)
@pytest.mark.parametrize("case", list(CASES))
def test_uniform_tails_equal_the_full_sweep(case, far_field):
    z, wheels, support_values = CASES[case]
    problem = wheel_track(z, wheels, support_values=support_values)
    at = np.round(np.concatenate([AT, [25.2, 39.6]]), 6)
    fast = WaveScatteringSolver(far_field=far_field).solve(OMEGA, problem, at)
    full = WaveScatteringSolver(far_field=far_field, uniform_fast_path=False).solve(OMEGA, problem, at)
    assert_same_response(fast, full, tolerance=1e-10)
    if wheels:
        assert relative_error(fast.attachment_displacement, full.attachment_displacement) <= 1e-10
    if far_field == "free":  # the free far field has no tails: the same computation
        np.testing.assert_array_equal(fast.point, full.point)
        return
    nodes = WaveScatteringSolver(far_field="periodic")._chain_size(problem, at)
    # -39.9 .. 39.9 m at 0.6 m (the reach of the evaluation points, on both sides: the halves are
    # swept side by side), one beyond each end, the wheels; the same for the track extended both ways
    assert nodes <= 136 + len(wheels)
    extra = SPACING * np.arange(1, 2 * z.size + 1)
    longer = wheel_track(np.concatenate([z.min() - extra[::-1], z, z.max() + extra]), wheels)
    assert WaveScatteringSolver(far_field="periodic")._chain_size(longer, at) == nodes
    inner = WaveScatteringSolver(far_field="periodic", outer_ports=False).solve(OMEGA, longer, at)
    computed = ~np.isnan(inner.port_displacement[0, :, 0])
    assert computed[np.argmin(np.abs(longer.positions))] and not computed.all()  # the tails beyond: not computed
    outer = WaveScatteringSolver(far_field="periodic").solve(OMEGA, longer, at)
    np.testing.assert_array_equal(inner.point, outer.point)


# --------------------------------------------------------------------------------------------
# reciprocity, far field, bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("far_field", FAR_FIELDS)
def test_transfer_receptance_with_wheels_is_reciprocal_on_an_irregular_track(far_field):
    rng = np.random.default_rng(9)
    z = np.round(np.cumsum(rng.uniform(0.45, 0.75, 50)) - 14.17, 6)
    support_values = values(z.size, rng)
    wheels = np.array([-3.05, -1.25, 1.8, 3.6])
    receivers = np.round(np.array([-4.07, -0.5, 1.3, 2.95, 8.2]), 6)
    solver = WaveScatteringSolver(far_field=far_field)
    forward = solver.solve(OMEGA, wheel_track(z, wheels, support_values=support_values), receivers).transfer
    for i, x in enumerate(receivers):
        moved = wheel_track(np.round(z - x, 6), wheels - x, support_values=support_values)  # force at x
        backward = solver.solve(OMEGA, moved, np.array([-x])).transfer[:, 0]  # response at the original 0
        assert relative_error(backward, forward[:, i]) <= 1e-9


def test_wheels_make_the_point_receptance_no_less_passive():
    result = WaveScatteringSolver(far_field="periodic").solve(OMEGA, wheel_track(midspan(40), [1.8, -1.8]), AT)
    assert np.all(result.point[:, 0].imag < 0)


def test_periodic_far_field_needs_the_wheels_within_the_supports():
    z = midspan(20)  # -5.7 .. 5.7 m
    with pytest.raises(ModelDomainError, match="beyond the outermost support"):
        WaveScatteringSolver(far_field="periodic").solve(OMEGA[:3], wheel_track(z, [1.8, 6.0]), AT)
    # the free far field models the finite layout: a wheel on the free rail beyond it is fine
    free = WaveScatteringSolver().solve(OMEGA, wheel_track(z, [1.8, 6.0]), AT)
    assert relative_error(free.transfer, superposed(wheel_track(z, [1.8, 6.0]), WaveScatteringSolver(), AT)) <= 1e-9


@pytest.mark.parametrize("at", [AT, np.array([2.5, 7.0])], ids=["both-sides", "right-only"])
def test_wheel_on_the_free_rail(at):
    """No supports: one wheel on the free rail, against the superposition of free-rail solves."""
    problem = wheel_track(np.zeros(0), [1.8])
    result = WaveScatteringSolver().solve(OMEGA, problem, at)
    assert result.port_displacement.shape == (OMEGA.size, 0, 1)
    assert relative_error(result.transfer, superposed(problem, WaveScatteringSolver(), at)) <= 1e-12


def test_attachments_that_do_not_fit_the_rail_are_refused():
    z = midspan(10)
    with pytest.raises(ModelDomainError, match="vectors"):
        WaveScatteringSolver().solve(OMEGA[:3], wheel_track(z, [1.8], vectors=np.ones((3, 1))), AT)
    with pytest.raises(ModelDomainError, match="dynamic stiffness"):
        WaveScatteringSolver().solve(OMEGA[:3], wheel_track(z, [1.8, 2.0], law=SimpleWheels(1)), AT)
    with pytest.raises(ModelDomainError, match="finite"):
        WaveScatteringSolver().solve(OMEGA[:3], wheel_track(z, [np.nan]), AT)


def test_no_attachments_returns_no_attachment_displacement():
    response: TrackResponse = WaveScatteringSolver().solve(OMEGA[:3], wheel_track(midspan(10)), AT)
    assert response.attachment_displacement is None
    empty = Attachments(np.zeros(0), np.array([[1.0], [0.0]]), SimpleWheels(0))
    problem = replace(wheel_track(midspan(10)), attachments=empty)
    assert WaveScatteringSolver().solve(OMEGA[:3], problem, AT).attachment_displacement.shape == (3, 0, 1)
