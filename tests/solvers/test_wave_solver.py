"""Tests of the wave scattering solver against the dense Green's function superposition.

Errors are measured per frequency relative to the largest magnitude of the compared quantity at
that frequency (over positions or supports), so small far-field values do not dominate.
Positions are kept on a 1 um grid: DiscreteGreenSolver rounds separations to 1 nm.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest

from railfw.errors import ModelDomainError
from railfw.interfaces import Output, RailModel, SectionMatrices, SupportPort, SupportValues
from railfw.kernels.timoshenko import timoshenko_section
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.solvers.base import TrackProblem, TrackResponse
from railfw.solvers.discrete import DiscreteGreenSolver
from railfw.solvers.wave import WaveScatteringSolver

SPACING = 0.6  # m
FREQUENCIES = np.arange(50.0, 1500.0 + 1e-9, 5.0)  # Hz, includes the pinned-pinned region ~1040 Hz
OMEGA = 2 * np.pi * FREQUENCIES
CH5_RAIL = {
    "E": 2.1e11, "G": 0.77e11, "density": 8000.0, "area": 7.69e-3, "second_moment": 30.55e-6,
    "shear_coefficient": 0.4, "loss_factor": 0.01,
}


def support_values(count: int, ballast_stiffness: float | np.ndarray = 151e6, loss: float = 1.0) -> SupportValues:
    """Chapter-5 supports (per support, SI); ``loss`` scales every loss factor."""
    full = lambda value: np.full(count, value, dtype=float)  # noqa: E731
    return SupportValues(
        pad_stiffness=full(68.8e6),
        pad_loss_factor=full(0.25 * loss),
        sleeper_mass=full(150.0),
        ballast_stiffness=np.broadcast_to(np.asarray(ballast_stiffness, dtype=float), (count,)).copy(),
        ballast_loss_factor=full(0.6 * loss),
        pad_rotational_stiffness=full(0.0),
    )


def track(positions: np.ndarray, rail: RailModel | None = None, **values) -> TrackProblem:
    from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast

    rail = rail or TimoshenkoRail(CH5_RAIL)
    positions = np.asarray(positions, dtype=float)
    values = support_values(positions.size, **values)
    return TrackProblem(rail, PadSleeperBallast(), values, positions, "discrete", SPACING)


def midspan(count: int) -> np.ndarray:
    """Excitation at mid-span between the two central supports (count even)."""
    return (np.arange(count) - count / 2 + 0.5) * SPACING


def above_sleeper(count: int) -> np.ndarray:
    """Excitation above the central support (count odd)."""
    return (np.arange(count) - (count - 1) / 2) * SPACING


def relative_error(result: np.ndarray, reference: np.ndarray) -> float:
    """max over frequency of max|result - reference| / max|reference| at that frequency."""
    num_f = reference.shape[0]
    diff = np.abs(result - reference).reshape(num_f, -1).max(axis=1)
    return float(np.max(diff / np.abs(reference).reshape(num_f, -1).max(axis=1)))


def assert_same_response(result: TrackResponse, reference: TrackResponse, tolerance: float = 1e-8) -> None:
    assert result.point.shape == reference.point.shape
    assert result.transfer.shape == reference.transfer.shape
    assert result.port_displacement.shape == reference.port_displacement.shape
    errors = {
        name: relative_error(getattr(result, name), getattr(reference, name))
        for name in ("point", "transfer", "port_displacement")
    }
    assert max(errors.values()) <= tolerance, errors


def level_difference_db(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(20 * np.log10(np.abs(a) / np.abs(b)))))


class TwoBeamRail(RailModel):
    """Test model: two Timoshenko beams coupled by a distributed spring, q = (u1, phi1, u2, phi2)."""

    name: ClassVar[str] = "two_beam_test"
    description: ClassVar[str] = "two Timoshenko beams coupled by a distributed spring (test only)"
    dof_names: ClassVar[tuple[str, ...]] = ("u1", "phi1", "u2", "phi2")
    parameter_names: ClassVar[tuple[str, ...]] = ()

    def __init__(self) -> None:
        super().__init__({})

    def matrices(self, omega: np.ndarray) -> SectionMatrices:
        youngs, shear = 2.1e11 * (1 + 0.01j), 0.77e11 * (1 + 0.01j)
        head = timoshenko_section(youngs, shear, 7850.0, 4.0e-3, 20.0e-6, 0.4)
        foot = timoshenko_section(youngs, shear, 7850.0, 3.5e-3, 8.0e-6, 0.5)
        blocks = [np.zeros((4, 4), dtype=complex) for _ in range(4)]
        for block, a, b in zip(blocks, head, foot, strict=True):
            block[:2, :2], block[2:, 2:] = a, b
        coupling = 2.0e9 * (1 + 0.05j) * np.outer([1, 0, -1, 0], [1, 0, -1, 0])
        mass, d2, d1, stiffness = blocks
        return SectionMatrices(mass, d2, d1, stiffness + coupling)

    def excitation(self) -> np.ndarray:
        return np.array([1.0, 0.0, 0.0, 0.0])

    def outputs(self) -> tuple[Output, ...]:
        return (
            Output("receptance", np.array([1.0, 0.0, 0.0, 0.0]), "point receptance of beam 1"),
            Output("cross", np.array([0.0, 0.0, 1.0, 0.0]), "beam 2 displacement"),
        )

    def support_ports(self) -> tuple[SupportPort, ...]:
        return (
            SupportPort("beam1", np.array([1.0, 0.0, 0.0, 0.0]), pad_fraction=0.5),
            SupportPort("beam2", np.array([0.0, 0.0, 1.0, 0.0]), pad_fraction=0.5),
        )


class GreenOnlyRail(TimoshenkoRail):
    """A rail with a Green's function but without waveguide matrices."""

    name: ClassVar[str] = "green_only_test"

    def green_function(self, omega, foundation=None):
        return TimoshenkoRail(CH5_RAIL).green_function(omega, foundation)

    def matrices(self, omega):
        return RailModel.matrices(self, omega)


RESPONSE_POSITIONS = np.round(np.concatenate([np.linspace(-25.0, 25.0, 51), [0.0, 0.3, 0.6, -0.15]]), 6)


# --------------------------------------------------------------------------------------------
# (1) same results as DiscreteGreenSolver
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("positions", [midspan(80), above_sleeper(81), midspan(2), above_sleeper(1)],
                         ids=["midspan-80", "above-sleeper-81", "midspan-2", "single-support"])
def test_matches_dense_solver_on_chapter5_track(positions):
    problem = track(positions)
    reference = DiscreteGreenSolver(symmetry="off").solve(OMEGA, problem, RESPONSE_POSITIONS)
    result = WaveScatteringSolver().solve(OMEGA, problem, RESPONSE_POSITIONS)
    assert_same_response(result, reference)


def test_matches_dense_solver_on_random_layout_and_ballast():
    rng = np.random.default_rng(7)
    count = 60
    z = np.cumsum(rng.uniform(0.35, 0.85, count))
    z = np.round(z - z[rng.integers(10, 50)] + rng.uniform(-0.3, 0.3), 6)  # excitation anywhere
    shuffled = rng.permutation(count)  # supports need not be given in order
    ballast = rng.uniform(50e6, 300e6, count)
    problem = track(z[shuffled], ballast_stiffness=ballast[shuffled])
    reference = DiscreteGreenSolver(symmetry="off").solve(OMEGA, problem, RESPONSE_POSITIONS)
    result = WaveScatteringSolver().solve(OMEGA, problem, RESPONSE_POSITIONS)
    assert_same_response(result, reference)


@pytest.mark.parametrize("positions", [
    np.round(np.cumsum(np.random.default_rng(3).uniform(0.4, 0.8, 20)) - 5.13, 6),
    above_sleeper(15),
    np.arange(6) * SPACING + 0.25,  # all supports on one side of the excitation
], ids=["random", "above-sleeper", "one-sided"])
def test_matches_dense_solver_on_two_port_rail(positions):
    problem = track(positions, rail=TwoBeamRail())
    reference = DiscreteGreenSolver(symmetry="off").solve(OMEGA, problem, RESPONSE_POSITIONS)
    result = WaveScatteringSolver().solve(OMEGA, problem, RESPONSE_POSITIONS)
    assert result.point.shape == (OMEGA.size, 2)
    assert result.port_displacement.shape == (OMEGA.size, positions.size, 2)
    assert_same_response(result, reference)


def _library_rail(name: str) -> RailModel:
    if name == "double_timoshenko":
        from railfw.models.rails.double_timoshenko import UIC60_DOUBLE, DoubleTimoshenkoRail

        return DoubleTimoshenkoRail(UIC60_DOUBLE)
    from railfw.models.rails.multi_beam import UIC60_LATERAL, MultiBeamRail

    return MultiBeamRail(UIC60_LATERAL)


@pytest.mark.parametrize("name", ["double_timoshenko", "multi_beam"])
def test_matches_dense_solver_on_library_multi_port_rails(name):
    """The railfw multi-port rails (n = 4 and 6, two ports) up to 5 kHz, excitation above a sleeper."""
    omega = 2 * np.pi * np.arange(50.0, 5000.0 + 1e-9, 25.0)
    positions = above_sleeper(21)
    problem = track(positions, rail=_library_rail(name))
    reference = DiscreteGreenSolver(symmetry="off").solve(omega, problem, RESPONSE_POSITIONS)
    assert_same_response(WaveScatteringSolver().solve(omega, problem, RESPONSE_POSITIONS), reference)


def test_no_supports_is_the_free_rail():
    problem = track(np.zeros(0))
    rail = problem.rail
    result = WaveScatteringSolver().solve(OMEGA, problem, RESPONSE_POSITIONS)
    green = rail.green_function(OMEGA)(RESPONSE_POSITIONS, problem.output_matrix()[:, :1], rail.excitation()[:, None])
    assert relative_error(result.transfer, green[..., 0, 0]) <= 1e-12
    assert result.port_displacement.shape == (OMEGA.size, 0, 1)


# --------------------------------------------------------------------------------------------
# (2) periodic far field
# --------------------------------------------------------------------------------------------


def test_periodic_far_field_agrees_with_long_free_track():
    positions = np.round(np.linspace(-6.0, 6.0, 25), 6)
    long_free = WaveScatteringSolver().solve(OMEGA, track(midspan(600)), positions)
    periodic = WaveScatteringSolver(far_field="periodic").solve(OMEGA, track(midspan(40)), positions)
    assert level_difference_db(periodic.point, long_free.point) < 0.05
    assert level_difference_db(periodic.transfer, long_free.transfer) < 0.05
    # the truncated track of the same size is far off near the pinned-pinned frequency
    short_free = WaveScatteringSolver().solve(OMEGA, track(midspan(40)), positions)
    assert level_difference_db(short_free.point, long_free.point) > 1.0


@pytest.mark.parametrize("layout", [midspan, above_sleeper], ids=["midspan", "above-sleeper"])
def test_periodic_far_field_is_independent_of_near_field_size(layout):
    small, large = (10, 60) if layout is midspan else (11, 61)
    positions = np.round(np.linspace(-30.0, 30.0, 41), 6)  # reaches into the far field of both
    solver = WaveScatteringSolver(far_field="periodic")
    a = solver.solve(OMEGA, track(layout(small)), positions)
    b = solver.solve(OMEGA, track(layout(large)), positions)
    assert relative_error(a.point, b.point) <= 1e-9
    assert relative_error(a.transfer, b.transfer) <= 1e-9
    inner = np.isin(np.round(layout(large), 6), np.round(layout(small), 6))
    assert relative_error(a.port_displacement, b.port_displacement[:, inner]) <= 1e-9


def test_periodic_far_field_of_symmetric_track_is_symmetric():
    result = WaveScatteringSolver(far_field="periodic").solve(OMEGA, track(midspan(8)), np.array([-3.3, 3.3]))
    assert relative_error(result.port_displacement, result.port_displacement[:, ::-1]) <= 1e-10
    assert relative_error(result.transfer[:, :1], result.transfer[:, 1:]) <= 1e-10


def test_periodic_far_field_needs_damping():
    rail = TimoshenkoRail({**CH5_RAIL, "loss_factor": 0.0})
    problem = track(midspan(10), rail=rail, loss=0.0)
    with pytest.raises(ModelDomainError, match="damping"):
        WaveScatteringSolver(far_field="periodic", max_doublings=20).solve(OMEGA[::10], problem, np.zeros(1))
    # the finite free layout has no such requirement
    reference = DiscreteGreenSolver(symmetry="off").solve(OMEGA[::10], problem, np.zeros(1))
    assert_same_response(WaveScatteringSolver().solve(OMEGA[::10], problem, np.zeros(1)), reference)


# --------------------------------------------------------------------------------------------
# (3) passivity, (4) reciprocity
# --------------------------------------------------------------------------------------------


def _random_positions(seed: int, count: int = 30) -> np.ndarray:
    rng = np.random.default_rng(seed)
    z = np.cumsum(rng.uniform(0.4, 0.8, count))
    return np.round(z - z[count // 2] + 0.21, 6)


@pytest.mark.parametrize("far_field", ["free", "periodic"])
@pytest.mark.parametrize("rail", [None, TwoBeamRail()], ids=["timoshenko", "two-beam"])
def test_point_receptance_is_passive(far_field, rail):
    problem = track(_random_positions(11), rail=rail)
    result = WaveScatteringSolver(far_field=far_field).solve(OMEGA, problem, np.zeros(0))
    assert np.all(result.point[:, 0].imag < 0)


@pytest.mark.parametrize("far_field", ["free", "periodic"])
@pytest.mark.parametrize("rail", [None, TwoBeamRail()], ids=["timoshenko", "two-beam"])
def test_transfer_receptance_is_reciprocal(far_field, rail):
    z = _random_positions(5)
    receivers = np.round(np.array([-4.07, -0.5, 1.3, 2.95, 12.2]), 6)
    solver = WaveScatteringSolver(far_field=far_field)
    forward = solver.solve(OMEGA, track(z, rail=rail), receivers).transfer  # force at 0, response at x
    for i, x in enumerate(receivers):
        moved = track(np.round(z - x, 6), rail=rail)  # force at x of the original track
        backward = solver.solve(OMEGA, moved, np.array([-x])).transfer[:, 0]  # response at its 0
        assert relative_error(backward, forward[:, i]) <= 1e-9


# --------------------------------------------------------------------------------------------
# interface
# --------------------------------------------------------------------------------------------


def test_rejects_rails_without_waveguide_matrices():
    problem = track(midspan(4), rail=GreenOnlyRail(CH5_RAIL))
    with pytest.raises(ModelDomainError, match="DiscreteGreenSolver"):
        WaveScatteringSolver().solve(OMEGA[:3], problem, np.zeros(1))
    DiscreteGreenSolver().solve(OMEGA[:3], problem, np.zeros(1))  # the general fallback still works


def test_rejects_unknown_far_field():
    with pytest.raises(ValueError, match="far_field"):
        WaveScatteringSolver(far_field="absorbing")  # type: ignore[arg-type]


# --------------------------------------------------------------------------------------------
# uniform track, periodic far field: the chain covers only the evaluation points
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("layout, count", [(midspan, 80), (above_sleeper, 81), (midspan, 2)],
                         ids=["midspan-80", "above-sleeper-81", "midspan-2"])
@pytest.mark.parametrize("rail", [None, TwoBeamRail()], ids=["timoshenko", "two-beam"])
def test_uniform_periodic_fast_path_equals_the_full_periodic_sweep(layout, count, rail):
    positions = np.round(np.concatenate([np.linspace(-4.0, 9.0, 27), [0.0, 0.3]]), 6)
    problem = track(layout(count), rail=rail)
    fast = WaveScatteringSolver(far_field="periodic").solve(OMEGA, problem, positions)
    full = WaveScatteringSolver(far_field="periodic", uniform_fast_path=False).solve(OMEGA, problem, positions)
    assert_same_response(fast, full, tolerance=1e-10)
    inner = WaveScatteringSolver(far_field="periodic", outer_ports=False).solve(OMEGA, problem, positions)
    computed = ~np.isnan(inner.port_displacement[0, :, 0])
    nearest = np.argmin(np.abs(problem.positions))
    assert computed[nearest] and computed.sum() >= 2
    np.testing.assert_array_equal(inner.port_displacement[:, computed], fast.port_displacement[:, computed])
    np.testing.assert_array_equal(inner.point, fast.point)


@pytest.mark.parametrize("far_field", ["periodic", "free"])
def test_ports_of_chosen_supports_are_those_of_the_whole_solve(far_field):
    """solve_ports marches a periodic far field's tails only to the farthest support asked for; the
    values are bit for bit those of solve (and DiscreteGreenSolver's default picks its own)."""
    problem = track(midspan(2000 if far_field == "periodic" else 80))
    count = problem.positions.size
    chosen = np.array([count // 2, 0, count // 2 - 3, count - 1, count // 2 + min(40, count // 2 - 1)])
    whole = WaveScatteringSolver(far_field=far_field).solve(OMEGA, problem, np.zeros(1))
    some = WaveScatteringSolver(far_field=far_field).solve_ports(OMEGA, problem, np.zeros(1), chosen)
    assert some.port_displacement.shape == (OMEGA.size, chosen.size, 1)
    np.testing.assert_array_equal(some.port_displacement, whole.port_displacement[:, chosen])
    np.testing.assert_array_equal(some.point, whole.point)
    near = chosen[[0, 2]]  # inside the periodic chain: nothing marched
    np.testing.assert_array_equal(
        WaveScatteringSolver(far_field=far_field).solve_ports(OMEGA, problem, np.zeros(1), near).port_displacement,
        whole.port_displacement[:, near])
    if far_field == "free":
        dense = DiscreteGreenSolver()
        np.testing.assert_array_equal(dense.solve_ports(OMEGA[:20], problem, np.zeros(1), chosen).port_displacement,
                                      dense.solve(OMEGA[:20], problem, np.zeros(1)).port_displacement[:, chosen])


def test_memory_estimate_of_a_uniform_periodic_track_follows_the_positions_not_n():
    """The periodic chain covers only the positions' reach: a long uniform track needs no more
    memory per frequency than a short one (a study cuts no extra chunks for it)."""
    positions = np.linspace(0.0, 20.0, 41)
    solver = WaveScatteringSolver(far_field="periodic")
    short, long = track(midspan(80)), track(midspan(2000))
    by_positions = [solver.bytes_per_frequency(p, positions.size, positions) for p in (short, long)]
    ports = 16.0 * 2 * (2000 - 80)  # what differs: the port displacements of every support, returned by solve
    assert by_positions[1] - by_positions[0] == ports
    assert solver.bytes_per_frequency(long, positions.size) > 2 * by_positions[1]  # bound without positions: N nodes
    free = WaveScatteringSolver(far_field="free")
    assert free.bytes_per_frequency(long, positions.size, positions) == free.bytes_per_frequency(long, positions.size)


def test_uniform_tails_end_at_the_first_perturbation():
    """A perturbation of 0 keeps the whole track a tail; a real one (values or position) ends the tail there."""
    from railfw.solvers.wave_chain import ChainInput, build_chain

    z = midspan(40)
    none = np.zeros(0)

    def chain(positions, rows):
        layout = ChainInput(positions, rows, none, none.astype(np.intp), (0.0, 6.0), SPACING)
        return build_chain(layout, "periodic", uniform_tails=True)

    uniform = chain(z, np.zeros(40, dtype=np.intp))
    np.testing.assert_allclose(uniform.z, np.arange(-0.9, 6.95, SPACING))  # one support beyond -0.3 and 6.3
    rows = np.zeros(40, dtype=np.intp)
    rows[5] = 1  # other values at -8.7 m: supports 4 .. 31 in the chain, 4 the outermost of the left tail
    assert chain(z, rows).z[0] == z[4] and chain(z, rows).z.size == 28
    moved = z + np.where(np.arange(40) == 5, 1e-6, 0.0)
    assert chain(moved, np.zeros(40, dtype=np.intp)).z[0] == z[4]  # the spacing 4 -> 5 breaks the tail
    ballast = np.full(40, 151e6)
    ballast[3] *= 1.0 + 1e-12
    positions = np.round(np.linspace(-3.0, 6.0, 10), 6)
    solver = WaveScatteringSolver(far_field="periodic")
    perturbed = solver.solve(OMEGA, track(z, ballast_stiffness=ballast), positions)
    reference = WaveScatteringSolver(far_field="periodic", uniform_fast_path=False).solve(OMEGA, track(z), positions)
    assert_same_response(perturbed, reference, tolerance=1e-9)


def test_free_waves_are_reused_across_layouts_of_the_same_rail(monkeypatch):
    import railfw.solvers.wave_base as wave_base

    calls = []
    original = wave_base.free_modes
    monkeypatch.setattr(wave_base, "free_modes", lambda *args: calls.append(1) or original(*args))
    monkeypatch.setattr(wave_base, "_WAVES_CACHE", {})
    solver = WaveScatteringSolver()
    first = solver.solve(OMEGA, track(midspan(20)), np.zeros(1))
    solver.solve(OMEGA, track(above_sleeper(21)), np.zeros(1))
    again = solver.solve(OMEGA, track(midspan(20)), np.zeros(1))
    assert len(calls) == 1
    np.testing.assert_array_equal(again.point, first.point)
    solver.solve(OMEGA[:5], track(midspan(20)), np.zeros(1))  # other frequencies: computed anew
    assert len(calls) == 2


@pytest.mark.parametrize("far_field", ["periodic", "free"])
@pytest.mark.parametrize("experiment", ["thesis/ch5_uniform", "thesis/fig3_12"])
def test_results_do_not_depend_on_the_frequency_chunking(experiment, far_field):
    """A frequency solved alone, in a chunk of easy ones or of hard ones gives the same bits (any
    n_jobs, any chunking): each frequency's far-field doubling stops when that frequency has
    converged, and sums over waves run in a fixed order whatever the chunk's size."""
    import railfw
    from railfw.api import resolved_config
    from railfw.assembly.track import build_track

    plain = resolved_config(railfw.compose([f"+experiment={experiment}"]))
    problem = build_track(plain["rail"], plain["track"], "midspan", far_field)
    omega = 2 * np.pi * np.geomspace(20.0, 5000.0, 240)
    at = np.array([0.0, 0.9, 3.6])
    solver = WaveScatteringSolver(far_field=far_field)
    whole = solver.solve(omega, problem, at)
    cuts = [0, 1, 37, 38, 200, 240]
    parts = [solver.solve(omega[a:b], problem, at) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]
    for name in ("point", "transfer", "port_displacement"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, name) for p in parts]), getattr(whole, name))
