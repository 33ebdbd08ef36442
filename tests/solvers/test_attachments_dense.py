"""Point attachments (passive wheels) in the dense and continuous solvers, against the closed forms of ch. 6."""

from __future__ import annotations

import dataclasses
import pickle
from dataclasses import dataclass

import numpy as np
import pytest
import wheel_closed_forms as wi
from conftest import CH6_RAIL, CH6_SUPPORT, make_problem

from railfw.assembly.track import support_positions
from railfw.errors import ModelDomainError
from railfw.kernels.wheels import wheel_dynamic_stiffness
from railfw.models.rails.double_timoshenko import UIC60_DOUBLE, DoubleTimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast
from railfw.solvers import ContinuousSolver, DiscreteGreenSolver, TrackProblem
from railfw.solvers import discrete as discrete_module
from railfw.solvers.base import Attachments
from railfw.solvers.continuous import foundation_stiffness

FREQ = np.arange(50.0, 3001.0, 10.0)
OMEGA = 2 * np.pi * FREQ
HEAD = np.array([[1.0], [0.0]])  # the Timoshenko rail's excitation vector: the wheel on the rail head


@dataclass(frozen=True)
class SimpleWheels:
    """Simple wheels (eq. 6.9) on linear contact springs: Z_w = 1/(1/K_M - 1/(M w^2) + 1/K_H), N/m (eq. 6.25).

    ``contact`` per wheel (N/m; np.inf: rigid contact); ``scale`` multiplies Z_w (0: no wheels).
    """

    contact: tuple[float, ...] = (1.14e9,)
    mass: float = 600.0
    modal_stiffness: float = 4.39e9
    scale: float = 1.0

    def dynamic_stiffness(self, omega):
        w = np.asarray(omega, dtype=float)[:, None]
        alpha = 1.0 / self.modal_stiffness - 1.0 / (self.mass * w**2) + 1.0 / np.asarray(self.contact)[None, :]
        return (self.scale / alpha).astype(complex)[..., None, None]


def wheels(positions, contact=None, vectors=HEAD, **kw) -> Attachments:
    positions = np.atleast_1d(np.asarray(positions, dtype=float))
    contact = (1.14e9,) * positions.size if contact is None else tuple(contact)
    return Attachments(positions, vectors, SimpleWheels(contact=contact, **kw))


def with_wheels(problem: TrackProblem, attachments: Attachments) -> TrackProblem:
    return dataclasses.replace(problem, attachments=attachments)


def z_w(omega=OMEGA) -> np.ndarray:
    return SimpleWheels().dynamic_stiffness(omega)[:, 0, 0, 0]


def ch6_continuous(rail=None) -> TrackProblem:
    problem = make_problem(CH6_RAIL, CH6_SUPPORT, kind="continuous")
    return problem if rail is None else dataclasses.replace(problem, rail=rail)


def double_rail() -> DoubleTimoshenkoRail:
    return DoubleTimoshenkoRail(UIC60_DOUBLE)


# --- the closed forms (tests/solvers/wheel_closed_forms.py) --------------------------------------------------


def test_general_kernel_reduces_to_the_one_and_two_wheel_forms():
    rng = np.random.default_rng(1)
    shape = (7,)
    cplx = lambda: rng.normal(size=shape) + 1j * rng.normal(size=shape)  # noqa: E731
    point, near, far, z = cplx() * 1e-9, cplx() * 1e-9, cplx() * 1e-10, cplx() * 1e9
    one = wi.wheel_forces(point[:, None, None], near[:, None], z[:, None])[:, 0]
    np.testing.assert_allclose(one, wi.one_wheel_force(near, point, z), rtol=1e-13)
    # two equal wheels at -a, a on a symmetric track: alpha(+-a, 0) = near, alpha(a, -a) = far
    matrix = np.stack([np.stack([point, far], -1), np.stack([far, point], -1)], -2)
    two = wi.wheel_forces(matrix, np.stack([near, near], -1), np.stack([z, z], -1))
    np.testing.assert_allclose(two[:, 0], wi.two_wheel_force(near, point, far, z), rtol=1e-13)
    np.testing.assert_allclose(two[:, 1], two[:, 0], rtol=1e-13)
    # the thesis's receptance form -alpha / (alpha_W + alpha_C + alpha_P) (eq. 6.4)
    np.testing.assert_allclose(wi.one_wheel_force(near, point, z), -near / (1 / z + point), rtol=1e-13)
    # eq. 6.21: alpha^R + 2 (P/F) alpha^RT(a)
    direct = wi.two_wheel_receptance(point, near, near, near, point, far, z)
    np.testing.assert_allclose(direct, point - 2 * near**2 / (1 / z + point + far), rtol=1e-13)


def test_wheel_dynamic_stiffness_is_the_series_of_wheel_and_contact():
    omega = 2 * np.pi * np.array([100.0, 430.5, 1000.0])
    wheel = 1 / 4.39e9 - 1 / (600 * omega**2)
    np.testing.assert_allclose(wheel_dynamic_stiffness(wheel, 1 / 1.14e9), z_w(omega), rtol=1e-13)
    # the simple wheel's receptance vanishes at sqrt(K_M / M) / 2 pi = 430.5 Hz: Z_w -> K_H there
    omega_zero = np.sqrt(4.39e9 / 600)
    assert abs(omega_zero / (2 * np.pi) - 430.5) < 0.1
    assert abs(z_w(np.array([omega_zero]))[0] / 1.14e9 - 1) < 1e-9


# --- continuous track against the closed forms --------------------------------------------------------------


@pytest.mark.parametrize("rail", [None, "double"])
def test_continuous_one_wheel_equals_closed_form(rail):
    bare = ch6_continuous(double_rail() if rail else None)
    a, x = 1.8, np.array([-1.8, 0.9, 1.8, 3.6])
    solver = ContinuousSolver()
    loaded = solver.solve(OMEGA, with_wheels(bare, wheels([a], vectors=bare.rail.excitation()[:, None])), x)
    ref = solver.solve(OMEGA, bare, np.concatenate([[a], x - a]))
    alpha_a, from_wheel = ref.transfer[:, 0], ref.transfer[:, 1:]  # alpha(a, 0); alpha(x, a) = alpha(x - a)
    point = ref.point[:, 0]
    force = wi.one_wheel_force(alpha_a, point, z_w())
    np.testing.assert_allclose(loaded.point[:, 0], wi.one_wheel_receptance(point, alpha_a, alpha_a, point, z_w()),
                               rtol=1e-8)
    bare_x = solver.solve(OMEGA, bare, x).transfer
    np.testing.assert_allclose(loaded.transfer, wi.one_wheel_receptance(bare_x, alpha_a[:, None], from_wheel,
                                                                        point[:, None], z_w()[:, None]), rtol=1e-8)
    # the wheel's own displacement and force: u(a) = alpha(a, 0) + (P/F) alpha^R, P = -Z_w u(a)
    np.testing.assert_allclose(loaded.attachment_displacement[:, 0, 0], alpha_a + force * point, rtol=1e-8)
    np.testing.assert_allclose(-z_w() * loaded.attachment_displacement[:, 0, 0], force, rtol=1e-8)
    # the rail at its ports at z = 0 includes the wheel
    ports = solver.solve(OMEGA, bare, np.zeros(0)).port_displacement
    from_wheel_ports = bare.rail.green_function(OMEGA, foundation_stiffness(OMEGA, bare))(
        np.array([-a]), bare.port_matrix(), bare.rail.excitation()[:, None])[:, :, :, 0]
    np.testing.assert_allclose(loaded.port_displacement, ports + force[:, None, None] * from_wheel_ports, rtol=1e-8)


def test_continuous_two_wheels_equal_closed_form():
    bare = ch6_continuous()
    a, x = 1.8, np.array([0.9, 3.6])
    loaded = ContinuousSolver().solve(OMEGA, with_wheels(bare, wheels([-a, a])), x)
    ref = ContinuousSolver().solve(OMEGA, bare, np.concatenate([[a, 2 * a], x + a, x - a, x]))
    near, far = ref.transfer[:, 0], ref.transfer[:, 1]
    plus, minus, direct = ref.transfer[:, 2:4], ref.transfer[:, 4:6], ref.transfer[:, 6:]
    point = ref.point[:, 0]
    force = wi.two_wheel_force(near, point, far, z_w())
    np.testing.assert_allclose(-z_w()[:, None] * loaded.attachment_displacement[..., 0], np.stack([force, force], 1),
                               rtol=1e-8)
    np.testing.assert_allclose(loaded.point[:, 0], wi.two_wheel_receptance(point, near, near, near, point, far, z_w()),
                               rtol=1e-8)
    expected = wi.two_wheel_receptance(direct, plus, minus, near[:, None], point[:, None], far[:, None],
                                       z_w()[:, None])
    np.testing.assert_allclose(loaded.transfer, expected, rtol=1e-8)


def _bare_receptance_matrix(solver, bare, targets, sources):
    """alpha(target, source) of the bare track (F, T, S): the force moved to each source by shifting the layout."""
    columns = []
    for s in sources:
        shifted = dataclasses.replace(bare, positions=bare.positions - s)
        columns.append(solver.solve(OMEGA, shifted, np.asarray(targets) - s).transfer)
    return np.stack(columns, axis=-1)


def test_continuous_many_wheels_equal_general_kernel():
    bare = ch6_continuous()
    at = np.array([-2.0, 1.8, 3.64, 5.44])  # an uneven train
    x = np.array([0.0, 0.7, 12.0])
    contact = (1.14e9, 0.684e9, 1.14e9, 0.9e9)
    loaded = ContinuousSolver().solve(OMEGA, with_wheels(bare, wheels(at, contact)), x)
    z = SimpleWheels(contact=contact).dynamic_stiffness(OMEGA)[..., 0, 0]
    matrix = _bare_receptance_matrix(ContinuousSolver(), bare, at, at)
    excitation = ContinuousSolver().solve(OMEGA, bare, at).transfer
    forces = wi.wheel_forces(matrix, excitation, z)
    np.testing.assert_allclose(-z * loaded.attachment_displacement[..., 0], forces, rtol=1e-8)
    direct = ContinuousSolver().solve(OMEGA, bare, x).transfer
    expected = wi.receptance_with_wheels(direct, _bare_receptance_matrix(ContinuousSolver(), bare, x, at), forces)
    np.testing.assert_allclose(loaded.transfer, expected, rtol=1e-8)
    np.testing.assert_allclose(loaded.point[:, 0], loaded.transfer[:, 0], rtol=1e-12)


# --- the chapter 6 continuous track, one wheel (Fig. 6.7, 6.8) ----------------------------------------------


def test_thesis_chapter6_single_wheel_targets():
    freq = np.arange(100.0, 5001.0, 1.0)
    omega = 2 * np.pi * freq
    bare = ch6_continuous()
    alpha = ContinuousSolver().solve(omega, bare, np.zeros(0)).point[:, 0]
    found = {}
    for a in (1.8, 3.6):
        r = ContinuousSolver().solve(omega, with_wheels(bare, wheels([a])), np.zeros(0))
        ratio = np.abs(r.point[:, 0] / alpha)
        force = np.abs(z_w(omega) * r.attachment_displacement[:, 0, 0])
        found[a] = (ratio.max(), freq[ratio.argmax()], force.max(), freq[force.argmax()])
    ratio, at, force, force_at = found[1.8]
    assert abs(ratio - 1.38) < 0.03 and 900 <= at <= 960  # 1.380 at 933 Hz
    assert abs(force - 0.60) < 0.03 and 840 <= force_at <= 900  # 0.599 at 868 Hz
    ratio, at, _, _ = found[3.6]
    assert abs(ratio - 1.23) < 0.03 and 1000 <= at <= 1080  # 1.234 at 1038 Hz


# --- the dense solver ---------------------------------------------------------------------------------------


def test_dense_with_zero_wheel_stiffness_equals_bare_track():
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, count=40)
    at = np.array([0.3, 1.8, 7.5])
    ref = DiscreteGreenSolver().solve(OMEGA, bare, at)
    zero = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels([1.8, -2.45, 4.0], scale=0.0)), at)
    np.testing.assert_allclose(zero.point, ref.point, rtol=1e-12)
    # far transfer values below the dense round-off floor (eps N |point|) differ in their last digits
    floor = 1e-13 * np.abs(ref.point[:, :1])
    np.testing.assert_array_less(np.abs(zero.transfer - ref.transfer), floor + 1e-10 * np.abs(ref.transfer))
    scale = np.abs(ref.port_displacement).max()
    np.testing.assert_allclose(zero.port_displacement, ref.port_displacement, rtol=1e-10, atol=1e-13 * scale)
    assert zero.attachment_displacement.shape == (FREQ.size, 3, 1)
    assert ref.attachment_displacement is None


def test_dense_wheels_equal_general_kernel_on_an_irregular_track():
    rng = np.random.default_rng(5)
    z = np.concatenate([[0.0], np.cumsum(rng.uniform(0.45, 0.75, 49))]) - 14.1
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, positions=z)
    at = np.array([1.83, -2.2])
    x = np.array([0.5, 4.0])
    loaded = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels(at, (1.14e9, 0.7e9))), x)
    solver = DiscreteGreenSolver()
    z_ = SimpleWheels(contact=(1.14e9, 0.7e9)).dynamic_stiffness(OMEGA)[..., 0, 0]
    forces = wi.wheel_forces(_bare_receptance_matrix(solver, bare, at, at), solver.solve(OMEGA, bare, at).transfer, z_)
    np.testing.assert_allclose(-z_ * loaded.attachment_displacement[..., 0], forces, rtol=1e-8)
    targets = np.concatenate([[0.0], x])
    direct = solver.solve(OMEGA, bare, targets).transfer
    expected = wi.receptance_with_wheels(direct, _bare_receptance_matrix(solver, bare, targets, at), forces)
    np.testing.assert_allclose(loaded.point[:, 0], expected[:, 0], rtol=1e-8)
    np.testing.assert_allclose(loaded.transfer, expected[:, 1:], rtol=1e-8)


def test_transfer_receptances_with_wheels_are_reciprocal_on_an_irregular_track():
    rng = np.random.default_rng(3)
    z = np.concatenate([[0.0], np.cumsum(rng.uniform(0.45, 0.75, 59))]) - 17.3
    w = np.array([-3.1, 1.8, 5.57])
    contact = (1.14e9, 0.684e9, 2.0e9)
    x = 1.37  # response point, m
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, positions=z)
    forward = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels(w, contact)), np.array([x]))
    # move the force to x: supports and wheels relative to the new excitation point
    shifted = dataclasses.replace(bare, positions=z - x)
    backward = DiscreteGreenSolver().solve(OMEGA, with_wheels(shifted, wheels(w - x, contact)), np.array([-x]))
    np.testing.assert_allclose(forward.transfer[:, 0], backward.transfer[:, 0], rtol=1e-9)
    # and the wheels change it (by more than 10 % somewhere)
    plain = DiscreteGreenSolver().solve(OMEGA, bare, np.array([x])).transfer[:, 0]
    assert np.max(np.abs(forward.transfer[:, 0] / plain - 1)) > 0.1


def test_point_receptance_with_wheels_is_passive():
    # mobility i w alpha has a non-negative real part: Im alpha <= 0 (docs/theory/conventions.md#passivity)
    for excitation, w in (("midspan", [1.8, -1.8]), ("sleeper", [0.9, 3.6, -5.1])):
        problem = with_wheels(make_problem(CH6_RAIL, CH6_SUPPORT, count=61, excitation=excitation), wheels(w))
        point = DiscreteGreenSolver().solve(OMEGA, problem, np.zeros(0)).point[:, 0]
        assert np.all((1j * OMEGA * point).real > 0)
    point = ContinuousSolver().solve(OMEGA, with_wheels(ch6_continuous(), wheels([1.8, 3.6])), np.zeros(0)).point
    assert np.all(point[:, 0].imag < 0)


@pytest.mark.parametrize("excitation", ["midspan", "sleeper"])
def test_folding_with_symmetric_wheels_is_exact(excitation, monkeypatch):
    calls = []
    original = discrete_module._solve_folded
    monkeypatch.setattr(discrete_module, "_solve_folded", lambda *a: calls.append(1) or original(*a))
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, count=40, excitation=excitation)
    at = np.array([0.3, 2.1, 7.5])
    w = [-3.6, -1.8, 1.8, 3.6] + ([0.0] if excitation == "sleeper" else [])
    problem = with_wheels(bare, wheels(w))
    folded = DiscreteGreenSolver("auto").solve(OMEGA, problem, at)
    assert calls == [1]
    full = DiscreteGreenSolver("off").solve(OMEGA, problem, at)
    np.testing.assert_allclose(folded.point, full.point, rtol=1e-10)
    # far transfer values below the dense round-off floor (eps N |point|) differ in their last digits
    floor = 1e-13 * np.abs(full.point[:, :1])
    np.testing.assert_array_less(np.abs(folded.transfer - full.transfer), floor + 1e-9 * np.abs(full.transfer))
    scale = np.abs(full.attachment_displacement).max()
    np.testing.assert_allclose(folded.attachment_displacement, full.attachment_displacement, rtol=1e-8,
                               atol=1e-10 * scale)
    solver = DiscreteGreenSolver("auto")
    assert solver.estimated_seconds(problem, at, 10) < DiscreteGreenSolver("off").estimated_seconds(problem, at, 10)


def test_folding_with_symmetric_wheels_on_the_double_beam_is_exact(monkeypatch):
    calls = []
    original = discrete_module._solve_folded
    monkeypatch.setattr(discrete_module, "_solve_folded", lambda *a: calls.append(1) or original(*a))
    rail = double_rail()
    bare = dataclasses.replace(make_problem(CH6_RAIL, CH6_SUPPORT, count=41, excitation="sleeper"), rail=rail)
    problem = with_wheels(bare, wheels([-1.8, 0.0, 1.8], vectors=rail.excitation()[:, None]))
    folded = DiscreteGreenSolver("auto").solve(OMEGA, problem, np.array([0.9]))
    full = DiscreteGreenSolver("off").solve(OMEGA, problem, np.array([0.9]))
    assert calls == [1]
    np.testing.assert_allclose(folded.point, full.point, rtol=1e-10)
    np.testing.assert_allclose(folded.transfer, full.transfer, rtol=1e-9)
    np.testing.assert_allclose(folded.attachment_displacement, full.attachment_displacement, rtol=1e-9)


def test_asymmetric_wheels_are_not_folded(monkeypatch):
    calls = []
    original = discrete_module._solve_folded
    monkeypatch.setattr(discrete_module, "_solve_folded", lambda *a: calls.append(1) or original(*a))
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, count=40)
    at = np.array([0.3, -2.1])
    # symmetric positions but different contact stiffness; then one wheel only
    for attachments in (wheels([-1.8, 1.8], (1.14e9, 0.7e9)), wheels([1.8])):
        problem = with_wheels(bare, attachments)
        auto = DiscreteGreenSolver("auto").solve(OMEGA, problem, at)
        off = DiscreteGreenSolver("off").solve(OMEGA, problem, at)
        np.testing.assert_array_equal(auto.point, off.point)
        estimate = DiscreteGreenSolver("auto").estimated_seconds(problem, at, 10)
        assert estimate == DiscreteGreenSolver("off").estimated_seconds(problem, at, 10)
    assert calls == []


def _stiffened(law_index: int, extra):
    """A support law adding ``extra`` (F, p, p) to the support ``law_index``."""

    class Stiffened(PadSleeperBallast):
        def dynamic_stiffness(self, omega, values, ports):
            z = np.array(super().dynamic_stiffness(omega, values, ports))
            z[:, law_index] += extra
            return z

    return Stiffened()


def test_wheel_on_a_support_equals_the_support_with_the_wheel_added():
    # the two unknown sets at one point are not singular (C = B: a combined point impedance)
    z = support_positions(41, 0.6, "sleeper")
    index = int(np.argmin(np.abs(z - 1.8)))
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, positions=z)
    at = np.array([0.9, 1.8, 3.0])
    on = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels([z[index]])), at)
    merged = dataclasses.replace(bare, support_law=_stiffened(index, z_w()[:, None, None]))
    ref = DiscreteGreenSolver("off").solve(OMEGA, merged, at)
    np.testing.assert_allclose(on.point, ref.point, rtol=1e-9)
    np.testing.assert_allclose(on.transfer, ref.transfer, rtol=1e-9)
    np.testing.assert_allclose(on.attachment_displacement[:, 0, 0], ref.port_displacement[:, index, 0], rtol=1e-9)
    # and it is the limit of a wheel next to the support
    near = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels([z[index] + 1e-6])), at)
    np.testing.assert_allclose(near.point, on.point, rtol=1e-4)


def test_double_beam_dense_wheel_on_the_head():
    rail = double_rail()
    head = rail.excitation()[:, None]
    z = support_positions(41, 0.6, "sleeper")
    index = int(np.argmin(np.abs(z - 1.8)))
    bare = dataclasses.replace(make_problem(CH6_RAIL, CH6_SUPPORT, positions=z), rail=rail)
    at = np.array([1.8, 4.0])
    on = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels([1.8], vectors=head)), at)
    # the head port of the support at 1.8 m takes the wheel's Z_w too (head = first support port)
    extra = np.zeros((OMEGA.size, 2, 2), dtype=complex)
    extra[:, 0, 0] = z_w()
    ref = DiscreteGreenSolver("off").solve(OMEGA, dataclasses.replace(bare, support_law=_stiffened(index, extra)), at)
    np.testing.assert_allclose(on.point, ref.point, rtol=1e-9)
    np.testing.assert_allclose(on.transfer, ref.transfer, rtol=1e-9)
    np.testing.assert_allclose(on.attachment_displacement[:, 0, 0], ref.port_displacement[:, index, 0], rtol=1e-9)
    assert on.point.shape == (OMEGA.size, 2) and np.all(on.point[:, 0].imag < 0)
    # off the support, two wheels: the dense solution against the general kernel
    w = np.array([1.5, -2.7])
    two = DiscreteGreenSolver().solve(OMEGA, with_wheels(bare, wheels(w, vectors=head)), np.zeros(0))
    solver = DiscreteGreenSolver()
    forces = wi.wheel_forces(_bare_receptance_matrix(solver, bare, w, w), solver.solve(OMEGA, bare, w).transfer,
                             np.stack([z_w(), z_w()], -1))
    direct = solver.solve(OMEGA, bare, np.zeros(1)).transfer
    expected = wi.receptance_with_wheels(direct, _bare_receptance_matrix(solver, bare, np.zeros(1), w), forces)
    np.testing.assert_allclose(two.point[:, 0], expected[:, 0], rtol=1e-8)


def test_unknown_count_and_estimates_include_the_wheels():
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, count=40)
    problem = with_wheels(bare, wheels([1.8, 3.6, 5.4]))
    solver = DiscreteGreenSolver("off")
    assert discrete_module.unknown_count(bare) == 40 and discrete_module.unknown_count(problem) == 43
    assert solver.bytes_per_frequency(problem, 5) > solver.bytes_per_frequency(bare, 5)
    assert solver.estimated_seconds(problem, np.zeros(5), 10) > solver.estimated_seconds(bare, np.zeros(5), 10)
    # a transfer receptance between the round-off floors of 40 and 43 unknowns (2 eps K / 1 % of the point value)
    between = np.array([[2.0 * np.finfo(float).eps * 41.5 / 1e-2]])
    assert not solver.roundoff_limited(bare, np.ones(1), between)[0, 0]
    assert solver.roundoff_limited(problem, np.ones(1), between)[0, 0]


def test_attachments_that_do_not_fit_the_rail_are_refused():
    bare = make_problem(CH6_RAIL, CH6_SUPPORT, count=20)
    with pytest.raises(ModelDomainError, match="attachment vectors"):
        DiscreteGreenSolver().solve(OMEGA[:3], with_wheels(bare, wheels([1.8], vectors=np.ones((4, 1)))), np.zeros(0))
    with pytest.raises(ModelDomainError, match="dynamic stiffness"):
        ContinuousSolver().solve(OMEGA[:3], with_wheels(ch6_continuous(), Attachments(
            np.array([1.0, 2.0]), HEAD, SimpleWheels())), np.zeros(0))


def test_attachment_law_travels_to_worker_processes():
    law = pickle.loads(pickle.dumps(SimpleWheels(contact=(1.0e9, 2.0e9))))
    assert law.dynamic_stiffness(OMEGA[:4]).shape == (4, 2, 1, 1)


def test_double_beam_continuous_runs_with_a_wheel():
    bare = ch6_continuous(double_rail())
    problem = with_wheels(bare, wheels([1.8], vectors=bare.rail.excitation()[:, None]))
    r = ContinuousSolver().solve(OMEGA, problem, np.array([1.8]))
    assert r.point.shape == (OMEGA.size, 2) and r.port_displacement.shape == (OMEGA.size, 1, 2)
    np.testing.assert_allclose(r.transfer[:, 0], r.attachment_displacement[:, 0, 0], rtol=1e-10)
    assert np.all(r.point[:, 0].imag < 0)
