"""The third-party Euler-Bernoulli rail plugin (plugins/railfw-euler-bernoulli) inside railfw.

Skipped unless the plugin is installed (``pip install -e plugins/railfw-euler-bernoulli``). Checks
discovery through the registry, the comparison with the built-in Timoshenko rail on the chapter-6
track (discrete and continuous), passivity and symmetry through the solvers, and its closed-form
waves through the wave scattering solver (against the dense solver, periodic far field, study). The closed form on its
own (ODE, inverse Fourier transform, branch, parameter errors) is covered by the plugin's tests.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

pytest.importorskip("railfw_euler_bernoulli")

from railfw import registry  # noqa: E402
from railfw.assembly.track import support_positions  # noqa: E402
from railfw.interfaces import SectionMatrices, SupportValues  # noqa: E402
from railfw.kernels.timoshenko import timoshenko_section  # noqa: E402
from railfw.models.rails.timoshenko import TimoshenkoRail  # noqa: E402
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast  # noqa: E402
from railfw.solvers import (  # noqa: E402
    ContinuousSolver,
    DiscreteGreenSolver,
    TrackProblem,
    WaveScatteringSolver,
    solver_for,
)
from railfw.solvers.continuous import foundation_stiffness  # noqa: E402

RAIL = dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, shear_coefficient=0.4,
            loss_factor=0.01)
N_SUPPORTS = 80
SPACING = 0.6
POSITIONS = (np.arange(N_SUPPORTS) - N_SUPPORTS / 2 + 0.5) * SPACING
VALUES = SupportValues(
    pad_stiffness=np.full(N_SUPPORTS, 350e6),
    pad_loss_factor=np.full(N_SUPPORTS, 0.25),
    sleeper_mass=np.full(N_SUPPORTS, 162.0),
    ballast_stiffness=np.full(N_SUPPORTS, 50e6),
    ballast_loss_factor=np.full(N_SUPPORTS, 1.0),
    pad_rotational_stiffness=np.zeros(N_SUPPORTS),
)
LOW = np.array([1.0, 10.0, 25.0, 50.0, 75.0, 100.0, 125.0, 150.0, 175.0])
RESONANT = np.array([200.0, 250.0, 300.0, 500.0, 1000.0])
HIGH = np.linspace(2000.0, 3000.0, 11)
FREQUENCIES = np.concatenate([LOW, RESONANT, HIGH])
SOLVERS = {"discrete": DiscreteGreenSolver, "continuous": ContinuousSolver}


@pytest.fixture(scope="module")
def euler_bernoulli():
    return registry.load("rails", "euler_bernoulli")


def _problem(rail, support: str) -> TrackProblem:
    return TrackProblem(rail, PadSleeperBallast(), VALUES, POSITIONS, support, SPACING)


def _point(rail, support: str, frequencies=FREQUENCIES, **solver_args) -> np.ndarray:
    omega = 2 * np.pi * np.asarray(frequencies, float)
    return SOLVERS[support](**solver_args).solve(omega, _problem(rail, support), np.zeros(1)).point[:, 0]


def _db(a, b) -> np.ndarray:
    return 20 * np.log10(np.abs(a) / np.abs(b))


@pytest.fixture(scope="module")
def track_levels(euler_bernoulli):
    """EB minus Timoshenko point receptance level (dB) at FREQUENCIES, per support type."""
    return {
        support: _db(_point(euler_bernoulli(RAIL), support), _point(TimoshenkoRail(RAIL), support))
        for support in SOLVERS
    }


# --- (1) discovery ---------------------------------------------------------------------------------------


def test_registry_finds_the_plugin(euler_bernoulli):
    registry.refresh()
    assert "euler_bernoulli" in registry.available("rails")
    assert "timoshenko" in registry.available("rails")
    assert registry.load("rails", "euler_bernoulli") is euler_bernoulli
    assert euler_bernoulli.__module__ == "railfw_euler_bernoulli.rail"
    assert euler_bernoulli.__name__ == "EulerBernoulliRail"
    rows = {name: source for name, source, _ in registry.describe("rails")}
    assert rows["euler_bernoulli"].startswith("railfw-euler-bernoulli:")


def test_switching_model_on_a_timoshenko_preset(euler_bernoulli):
    """``rail.model=euler_bernoulli`` on top of the Timoshenko keys: G and shear_coefficient are ignored."""
    rail = euler_bernoulli(dict(RAIL, model="euler_bernoulli"))
    assert set(rail.parameter_names) <= set(RAIL)
    assert "G" not in rail.parameter_names and "shear_coefficient" not in rail.parameter_names


# --- (2) closed form -------------------------------------------------------------------------------------


def _wavenumber_integral(receptance_of_xi, z: float, scale: float) -> complex:
    """(1/pi) int_0^inf cos(xi z) U(xi) d xi, real and imaginary parts by quad."""
    from scipy.integrate import quad

    cut = 8 * scale
    total = 0j
    for unit, part in ((1.0, np.real), (1j, np.imag)):
        def integrand(xi, part=part):
            return part(receptance_of_xi(xi))

        near = quad(lambda xi, f=integrand: f(xi) * np.cos(xi * z), 0.0, cut, points=[scale], limit=2000,
                    epsabs=0.0, epsrel=1e-11)[0]
        if z == 0.0:
            tail = quad(integrand, cut, np.inf, epsabs=0.0, epsrel=1e-11)[0]
        else:
            tail = quad(integrand, cut, np.inf, weight="cos", wvar=z, epsabs=1e-22)[0]
        total += unit * (near + tail)
    return total / np.pi


# --- (3) against the Timoshenko rail on the chapter-6 track ------------------------------------------------


@pytest.mark.parametrize(("support", "tolerance"), [("continuous", 0.65), ("discrete", 0.8)])
def test_agrees_with_timoshenko_at_low_frequency(track_levels, support, tolerance):
    """Below the track resonance the gap is the quasi-static shear deflection of the rail (kappa = 0.4).

    Measured EB - Timoshenko: continuous -0.625 dB (1-10 Hz), -0.39 (100), -0.42 (150), -0.55 (175);
    discrete -0.778 (1 Hz), -0.39 (100), -0.10 (150), +0.09 (175).
    """
    low = track_levels[support][: LOW.size]
    assert np.all(np.abs(low) <= tolerance)
    assert np.all(low[:2] < -0.5)  # EB is stiffer: it lacks shear flexibility


def test_low_frequency_gap_is_the_rail_shear_deflection(track_levels):
    """An independent wavenumber integral of both beams on the same foundation reproduces the 10 Hz gap."""
    omega = 2 * np.pi * 10.0
    z_f = foundation_stiffness(np.array([omega]), _problem(TimoshenkoRail(RAIL), "continuous"))[0, 0, 0]
    eta = 1 + 1j * RAIL["loss_factor"]
    ei = RAIL["E"] * eta * RAIL["second_moment"]
    gak = RAIL["G"] * eta * RAIL["area"] * RAIL["shear_coefficient"]
    mass, rotary = RAIL["density"] * RAIL["area"], RAIL["density"] * RAIL["second_moment"]

    def timoshenko(xi):
        bending = ei * xi**2 + gak - rotary * omega**2
        return bending / ((gak * xi**2 - mass * omega**2 + z_f) * bending - (gak * xi) ** 2)

    def euler_bernoulli(xi):
        return 1.0 / (ei * xi**4 - mass * omega**2 + z_f)

    scale = abs(z_f / ei) ** 0.25
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        expected = _db(_wavenumber_integral(euler_bernoulli, 0.0, scale), _wavenumber_integral(timoshenko, 0.0, scale))
    assert expected == pytest.approx(-0.623, abs=0.01)
    assert track_levels["continuous"][FREQUENCIES == 10.0][0] == pytest.approx(expected, abs=0.005)


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_agrees_with_shear_stiff_timoshenko_below_300_hz(euler_bernoulli, support):
    """With G A kappa 325 times stiffer (G = 1e13, kappa = 1) only rotary inertia is left: <= 0.05 dB to 300 Hz.

    Measured: continuous <= 0.025 dB, discrete <= 0.037 dB (at 300 Hz).
    """
    frequencies = np.concatenate([LOW, [200.0, 250.0, 300.0]])
    stiff = TimoshenkoRail(dict(RAIL, G=1e13, shear_coefficient=1.0))
    level = _db(_point(euler_bernoulli(RAIL), support, frequencies), _point(stiff, support, frequencies))
    assert np.all(np.abs(level) <= 0.05)


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_difference_grows_into_the_khz_range(track_levels, support):
    """Shear and rotary inertia matter at 2-3 kHz: EB is 2.4-4 dB low (continuous), 1-7.5 dB off (discrete).

    Measured band mean |EB - Timoshenko| over 2-3 kHz: continuous 3.2 dB (2.4-4.0), discrete 2.9 dB (1.1-7.5).
    """
    level = np.abs(track_levels[support])
    low, high = level[: LOW.size], level[-HIGH.size :]
    assert np.mean(high) > 2.0
    assert np.mean(high) > 3 * np.max(low)
    if support == "continuous":
        assert np.all(high > 2.0) and np.all(np.diff(high) > 0)


class _ShearRigidTimoshenko(TimoshenkoRail):
    """Timoshenko section with G A kappa x1e4 and rho I x1e-8: the Euler-Bernoulli limit of the engine."""

    def matrices(self, omega):
        youngs, shear = self.complex_moduli()
        mass, d2, d1, stiffness = timoshenko_section(
            youngs, shear * 1e4, self.density, self.area, self.second_moment, self.shear_coefficient
        )
        mass = mass.copy()
        mass[1, 1] *= 1e-8
        return SectionMatrices(mass, d2, d1, stiffness)


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_matches_the_waveguide_engine_in_the_euler_bernoulli_limit(euler_bernoulli, support):
    """Same track through the generic engine with a shear-rigid section: measured <= 1.8e-4 relative."""
    ours = _point(euler_bernoulli(RAIL), support)
    reference = _point(_ShearRigidTimoshenko(RAIL), support)
    assert np.max(np.abs(ours - reference) / np.abs(reference)) <= 1e-3


# --- (4) passivity and symmetry --------------------------------------------------------------------------


@pytest.mark.parametrize("support", ["continuous", "discrete"])
def test_track_receptance_is_passive(euler_bernoulli, support):
    frequencies = np.geomspace(5.0, 5000.0, 40)
    point = _point(euler_bernoulli(RAIL), support, frequencies)
    assert np.all(point.imag <= 0)
    assert np.all(np.isfinite(point))


def test_discrete_folding_and_symmetry(euler_bernoulli):
    rail = euler_bernoulli(RAIL)
    frequencies = np.array([80.0, 450.0, 1100.0, 2600.0])
    omega = 2 * np.pi * frequencies
    green = rail.green_function(omega)
    z = np.linspace(0.0, 12.0, 25)
    unit = np.array([[1.0], [0.0]])  # q = (u, u'): deflection per force
    np.testing.assert_array_equal(green(z, unit, unit), green(-z, unit, unit))
    at = np.array([-1.5, -0.3, 0.3, 1.5])
    folded = DiscreteGreenSolver().solve(omega, _problem(rail, "discrete"), at)
    full = DiscreteGreenSolver(symmetry="off").solve(omega, _problem(rail, "discrete"), at)
    np.testing.assert_allclose(folded.point, full.point, rtol=1e-10)
    np.testing.assert_allclose(folded.transfer, full.transfer, rtol=1e-9, atol=1e-22)
    np.testing.assert_allclose(full.transfer, full.transfer[:, ::-1], rtol=1e-9, atol=1e-22)


# --- (5) closed-form waves: the wave scattering solver --------------------------------------------------


def _uniform_problem(rail, count: int, excitation: str) -> TrackProblem:
    z = support_positions(count, SPACING, excitation)
    values = SupportValues(*(np.full(z.size, v[0]) for v in VALUES.__dict__.values()))
    return TrackProblem(rail, PadSleeperBallast(), values, z, "discrete", SPACING)


@pytest.mark.parametrize("excitation", ["midspan", "sleeper"])
def test_wave_solver_equals_dense_solver(euler_bernoulli, excitation):
    """Free far field: the same finite layout by wave scattering and by the dense superposition.

    Measured: point 5e-14, port displacements 6e-14 relative; transfer receptances 6e-12 relative
    where |transfer| > 1e-3 |point| and everywhere within 4e-14 |point| (the dense round-off floor).
    """
    problem = _uniform_problem(euler_bernoulli(RAIL), N_SUPPORTS, excitation)
    assert isinstance(solver_for(problem), WaveScatteringSolver)  # auto: the rail has waves
    omega = 2 * np.pi * np.linspace(10.0, 3000.0, 120)
    at = np.array([-2.1, 0.3, 1.5, 6.0, 12.0])
    dense = DiscreteGreenSolver().solve(omega, problem, at)
    wave = WaveScatteringSolver().solve(omega, problem, at)
    np.testing.assert_allclose(wave.point, dense.point, rtol=1e-10)
    scale = np.abs(dense.port_displacement).max()
    np.testing.assert_allclose(wave.port_displacement, dense.port_displacement, rtol=1e-8, atol=1e-12 * scale)
    point = np.abs(dense.point[:, :1])
    resolved = np.abs(wave.transfer) > 1e-3 * point
    assert resolved.mean() > 0.5
    relative = np.abs(wave.transfer - dense.transfer) / np.abs(wave.transfer)
    assert np.max(relative[resolved]) <= 1e-8
    assert np.max(np.abs(wave.transfer - dense.transfer) / point) <= 1e-12


def test_periodic_far_field(euler_bernoulli):
    """Periodic far field: independent of N (4 vs 160 supports, uniform) and close to the free layout of N = 400."""
    omega = 2 * np.pi * np.linspace(20.0, 1500.0, 75)
    rail = euler_bernoulli(RAIL)

    def solve(count: int, far_field: str):
        problem = _uniform_problem(rail, count, "midspan")
        return WaveScatteringSolver(far_field=far_field).solve(omega, problem, np.array([3.0]))

    short, long = solve(4, "periodic"), solve(160, "periodic")
    np.testing.assert_allclose(short.point, long.point, rtol=1e-8)
    np.testing.assert_allclose(short.transfer, long.transfer, rtol=1e-8)
    free = solve(400, "free")
    assert np.max(np.abs(_db(free.point[:, 0], long.point[:, 0]))) <= 0.05
    assert np.all(long.point[:, 0].imag < 0)


def test_wave_solver_on_the_track_through_the_study(euler_bernoulli):
    """The receptance study with rail.model=euler_bernoulli runs the wave solver by default (periodic)."""
    import railfw

    cfg = railfw.compose(["rail=uic60_timoshenko", "rail.model=euler_bernoulli", "frequency.num=30", "n_jobs=1",
                          "frequency.stop=500"])
    ds = railfw.run_study(cfg)
    assert ds.attrs["solver"] == "WaveScatteringSolver" and ds.attrs["far_field"] == "periodic"
    dense = railfw.run_study(railfw.compose(["rail=uic60_timoshenko", "rail.model=euler_bernoulli",
                                             "frequency.num=30", "n_jobs=1", "frequency.stop=500",
                                             "solver.name=dense", "solver.far_field=free", "study.tdr=false"]))
    free = railfw.run_study(railfw.compose(["rail=uic60_timoshenko", "rail.model=euler_bernoulli",
                                            "frequency.num=30", "n_jobs=1", "frequency.stop=500",
                                            "solver.far_field=free", "study.tdr=false"]))
    np.testing.assert_allclose(free.receptance, dense.receptance, rtol=1e-10)
    assert np.all(np.isfinite(ds.tdr_narrowband))
