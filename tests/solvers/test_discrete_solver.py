"""Green's function superposition: exactness of the folding, passivity, reciprocity, convergence in N."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CH6_RAIL, CH6_SUPPORT, make_problem

from railfw.assembly.track import support_positions
from railfw.kernels.peaks import level_db
from railfw.solvers import ContinuousSolver, DiscreteGreenSolver

FREQ = np.arange(50.0, 1501.0, 5.0)
OMEGA = 2 * np.pi * FREQ


@pytest.mark.parametrize("excitation", ["midspan", "sleeper"])
def test_folded_solution_equals_full_system(excitation):
    problem = make_problem(count=60, excitation=excitation)
    at = np.array([0.3, 2.1, 7.5])
    folded = DiscreteGreenSolver("auto").solve(OMEGA, problem, at)
    full = DiscreteGreenSolver("off").solve(OMEGA, problem, at)
    np.testing.assert_allclose(folded.point, full.point, rtol=1e-10)
    np.testing.assert_allclose(folded.transfer, full.transfer, rtol=1e-9)
    scale = np.abs(full.port_displacement).max()
    np.testing.assert_allclose(folded.port_displacement, full.port_displacement, rtol=1e-8, atol=1e-10 * scale)


def test_point_receptance_is_passive_everywhere():
    for excitation in ("midspan", "sleeper"):
        r = DiscreteGreenSolver().solve(OMEGA, make_problem(count=80, excitation=excitation), np.zeros(0))
        assert np.all(r.point[:, 0].imag < 0)


def test_transfer_receptances_are_reciprocal_on_an_irregular_track():
    rng = np.random.default_rng(3)
    spacing = rng.uniform(0.45, 0.75, 59)
    z = np.concatenate([[0.0], np.cumsum(spacing)]) - 17.3
    x = 1.37  # response point, m
    forward = DiscreteGreenSolver().solve(OMEGA, make_problem(positions=z), np.array([x]))
    # move the force to x: support positions relative to the new excitation point
    backward = DiscreteGreenSolver().solve(OMEGA, make_problem(positions=z - x), np.array([-x]))
    np.testing.assert_allclose(forward.transfer[:, 0], backward.transfer[:, 0], rtol=1e-9)


def test_excitation_exactly_above_support_equals_limit_of_nearby_force():
    # the support under the force is part of the system (eq. 2.47 / 4.18)
    z = support_positions(41, 0.6, "sleeper")
    on = DiscreteGreenSolver("off").solve(OMEGA, make_problem(positions=z), np.zeros(0)).point[:, 0]
    near = DiscreteGreenSolver("off").solve(OMEGA, make_problem(positions=z - 1e-6), np.zeros(0)).point[:, 0]
    np.testing.assert_allclose(on, near, rtol=1e-4)


def _level_change(count_a: int, count_b: int, excitation: str) -> float:
    a = DiscreteGreenSolver().solve(OMEGA, make_problem(count=count_a, excitation=excitation), np.zeros(0))
    b = DiscreteGreenSolver().solve(OMEGA, make_problem(count=count_b, excitation=excitation), np.zeros(0))
    return float(np.max(np.abs(level_db(a.point[:, 0]) - level_db(b.point[:, 0]))))


def test_point_receptance_converges_in_the_number_of_supports():
    # the change halves and more with every doubling of N; the default N = 200 is within 0.2 dB
    changes = [_level_change(n, 2 * n, "midspan") for n in (40, 80, 160)]
    assert changes[0] > changes[1] > changes[2]
    assert _level_change(200, 400, "midspan") < 0.2
    assert _level_change(201, 401, "sleeper") < 0.2


def test_continuous_and_discrete_agree_at_low_frequency():
    cont = ContinuousSolver().solve(OMEGA, make_problem(CH6_RAIL, CH6_SUPPORT, kind="continuous"), np.zeros(0))
    mid = DiscreteGreenSolver().solve(OMEGA, make_problem(CH6_RAIL, CH6_SUPPORT, count=200), np.zeros(0))
    above = DiscreteGreenSolver().solve(
        OMEGA, make_problem(CH6_RAIL, CH6_SUPPORT, count=201, excitation="sleeper"), np.zeros(0)
    )
    level = level_db(cont.point[:, 0])
    to_mid = level_db(mid.point[:, 0]) - level
    to_above = level_db(above.point[:, 0]) - level
    low = FREQ <= 150
    assert np.abs(to_mid[low]).max() < 0.5 and np.abs(to_above[low]).max() < 0.5  # dB
    # up to the pinned-pinned region the continuous model sits between mid-span and above-sleeper results
    band = FREQ <= 900
    assert np.abs(0.5 * (to_mid + to_above)[band]).max() < 2.0  # the discrete pad resonance sits ~4 % lower


# --- round-off floor of the dense sum -------------------------------------------------------------------


def _dense_study(caplog, overrides):
    import logging

    import railfw

    caplog.clear()
    with caplog.at_level(logging.INFO, logger="railfw.studies.receptance"):
        ds = railfw.run_study(railfw.compose([*overrides, "solver.name=dense", "n_jobs=1"]))
    records = [r for r in caplog.records if r.name == "railfw.studies.receptance" and "round-off" in r.getMessage()]
    return ds, [r.getMessage() for r in records if r.levelno >= logging.WARNING], [r.getMessage() for r in records]


def test_roundoff_warning_on_the_chapter6_dense_track(caplog):
    """Chapter 6 discrete track, dense: the 15 m transfer (decay rate) near 300 Hz is below the floor."""
    ds, warnings, _ = _dense_study(caplog, ["+experiment=thesis/ch6_discrete", "frequency.start=250",
                                            "frequency.stop=400", "frequency.num=16"])
    assert len(warnings) == 1  # once per run, not per frequency chunk
    assert "15 m" in warnings[0] and "solver.name=wave" in warnings[0]
    flags = ds["transfer_roundoff_limited"].sel(position=15.0, method="nearest")
    assert flags.values.any()


def test_no_roundoff_warning_on_the_chapter5_defaults(caplog):
    """Chapter 5 track (defaults), dense: the decay-rate position (15 m) is resolved everywhere: no warning.

    The far EN 15461 positions (>= 21.6 m) are lost below ~250 Hz (measured up to 140 dB off at
    39.6 m, 50 Hz): flagged in the result and named at INFO level, since the TDR does not depend on them.
    """
    low = ["solver.far_field=free", "frequency.stop=400", "frequency.num=36"]
    ds, warnings, notes = _dense_study(caplog, [*low, "study.tdr=false"])
    assert warnings == [] and notes == [] and "transfer_roundoff_limited" not in ds
    ds, warnings, notes = _dense_study(caplog, low)
    assert warnings == []
    text = " ".join(notes)
    assert "39.6 m" in text and " 15 m" not in text and "(50-" in text
    flags = ds["transfer_roundoff_limited"]
    assert flags.sel(position=39.6, method="nearest").values.any()
    assert not flags.sel(position=15.0, method="nearest").values.any()


def test_roundoff_flag_matches_the_wave_solver():
    """Every value the floor does not flag agrees with the wave sweep to 0.1 dB; every value off by more is flagged."""
    from railfw.solvers import WaveScatteringSolver
    from railfw.solvers.discrete import roundoff_limited

    problem = make_problem(CH6_RAIL, CH6_SUPPORT, count=200)
    omega = 2 * np.pi * np.arange(50.0, 1001.0, 25.0)
    at = np.array([3.0, 9.0, 15.0, 21.6, 30.0])
    dense = DiscreteGreenSolver().solve(omega, problem, at)
    wave = WaveScatteringSolver().solve(omega, problem, at)
    error = np.abs(level_db(dense.transfer) - level_db(wave.transfer))
    lost = roundoff_limited(dense.point[:, 0], dense.transfer, problem.positions.size)
    assert lost.any() and not lost.all()
    assert np.max(error[~lost]) <= 0.1
    assert np.all(lost[error > 0.1])


def test_observe_is_the_superposition_of_every_point_force():
    """observe (one batched product per output) equals the sum over the points written out."""
    from railfw.solvers.discrete import PointSet, observe

    problem = make_problem(count=12)
    rail, omega = problem.rail, OMEGA[:7]
    green = rail.green_function(omega)
    outputs, force = problem.output_matrix(), rail.excitation()[:, None]
    vectors = problem.port_matrix()
    rng = np.random.default_rng(5)
    shape = (omega.size, 12, vectors.shape[1])
    taken = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    sets = [PointSet(np.asarray(problem.positions, float), vectors, np.zeros((omega.size, 12, 1, 1)))]
    at = np.array([0.0, 0.45, 2.1])
    expected = green(at, outputs, force)[..., 0]
    for n, z in enumerate(problem.positions):
        expected = expected - np.einsum("fxop,fp->fxo", green(at - z, outputs, vectors), taken[:, n])
    np.testing.assert_allclose(observe(green, at, outputs, force, sets, [taken]), expected, rtol=1e-13, atol=0)
    assert observe(green, np.zeros(0), outputs, force, sets, [taken]).shape == (omega.size, 0, outputs.shape[1])


def test_values_equal_to_the_support_tolerance_fold():
    """Mirror symmetry reads SupportValues.is_mirror_symmetric: equal to SUPPORT_VALUE_RTOL counts as equal."""
    from dataclasses import replace

    from railfw.interfaces import SUPPORT_VALUE_RTOL
    from railfw.solvers.discrete import support_mirror

    problem = make_problem(count=20)
    assert support_mirror(problem) is not None
    for relative, folds in ((0.1 * SUPPORT_VALUE_RTOL, True), (1e3 * SUPPORT_VALUE_RTOL, False)):
        pad = problem.values.pad_stiffness.copy()
        pad[0] *= 1 + relative
        bent = replace(problem, values=problem.values.replace(pad_stiffness=pad))
        assert (support_mirror(bent) is not None) == folds
        assert DiscreteGreenSolver()._foldable_layout(bent) == folds
    shifted = replace(problem, positions=problem.positions + 0.1)
    assert support_mirror(shifted) is None
