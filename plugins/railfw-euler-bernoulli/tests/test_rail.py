"""Own tests of the railfw-euler-bernoulli plugin: closed form, branch, passivity, parameters, registration."""

from __future__ import annotations

import logging
import warnings

import numpy as np
import pytest
from railfw_euler_bernoulli import EulerBernoulliRail, __version__
from railfw_euler_bernoulli.rail import bending_wavenumber, euler_bernoulli_green

from railfw import registry
from railfw.errors import ConfigError, ModelDomainError
from railfw.interfaces import SectionMatrices
from railfw.kernels.timoshenko import timoshenko_section
from railfw.models.rails.timoshenko import TimoshenkoRail

#: UIC60-type rail (thesis ch. 6); G and shear_coefficient only matter to the Timoshenko rail
RAIL = dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, shear_coefficient=0.4,
            loss_factor=0.01)
EI = RAIL["E"] * RAIL["second_moment"]
MASS = RAIL["density"] * RAIL["area"]
FREQUENCIES = np.array([1.0, 10.0, 50.0, 100.0, 300.0, 1000.0, 3000.0, 5000.0])
PASSIVE_FOUNDATION = 7.3e7 * (1 + 0.3j)  # N/m^2, pad and ballast in series per metre, with loss


DEFLECTION = np.array([[1.0], [0.0]])  # q = (u, u'): deflection observable, unit force


def _green(rail: EulerBernoulliRail, omega, separation, foundation=None):
    return rail.green_function(omega, foundation)(np.asarray(separation, float), DEFLECTION, DEFLECTION)[..., 0, 0]


# --- (1) registration ------------------------------------------------------------------------------


def test_entry_point_registers_the_class():
    registry.refresh()
    assert "euler_bernoulli" in registry.available("rails")
    assert registry.load("rails", "euler_bernoulli") is EulerBernoulliRail
    assert EulerBernoulliRail.name == "euler_bernoulli"
    assert isinstance(__version__, str) and __version__


def test_interface_vectors():
    rail = EulerBernoulliRail(RAIL)
    assert rail.dof_names == ("u", "slope")
    np.testing.assert_array_equal(rail.excitation(), [1.0, 0.0])
    (out,) = rail.outputs()
    assert out.name == "receptance" and out.units == "m/N"
    np.testing.assert_array_equal(out.vector, [1.0, 0.0])
    (port,) = rail.support_ports()
    assert port.name == "vertical" and port.kind == "translational"
    np.testing.assert_array_equal(port.vector, [1.0, 0.0])
    with pytest.raises(ModelDomainError):
        rail.matrices(np.array([1.0]))
    assert rail.has_waves() and not rail.has_waveguide_matrices()


# --- (2) closed form: branch, ODE, inverse Fourier transform --------------------------------------------


def test_branch_is_the_fourth_quadrant_root():
    rng = np.random.default_rng(1)
    k4 = rng.normal(size=200) + 1j * rng.normal(size=200)
    k4 = np.concatenate([k4, [2.0, -2.0, 2.0j, -2.0j, -2.0 - 0.0j]])
    k = bending_wavenumber(k4)
    np.testing.assert_allclose(k**4, k4, rtol=1e-12)
    assert np.all(k.real > 0) and np.all(k.imag <= 0)
    np.testing.assert_allclose(bending_wavenumber(16.0), 2.0)  # undamped free rail: real positive
    np.testing.assert_allclose(bending_wavenumber(-4.0), 2**0.5 * np.exp(-0.25j * np.pi))  # below cut-on


def test_undamped_free_rail_textbook_value():
    rail = EulerBernoulliRail(dict(RAIL, loss_factor=0.0))
    omega = 2 * np.pi * FREQUENCIES
    k = (MASS * omega**2 / EI) ** 0.25
    np.testing.assert_allclose(_green(rail, omega, [0.0])[:, 0], -(1 + 1j) / (4 * EI * k**3), rtol=1e-12)


@pytest.mark.parametrize("foundation", [None, PASSIVE_FOUNDATION])
def test_closed_form_satisfies_the_differential_equation(foundation):
    """EI g'''' - (m w^2 - Z) g = 0 for z != 0, g'(0) = 0, EI [g'''] = 1 across the load."""
    rail = EulerBernoulliRail(RAIL)
    omega = 2 * np.pi * np.array([50.0, 500.0, 3000.0])
    stiffness = None if foundation is None else np.full((omega.size, 1, 1), foundation)
    ei = rail.bending_stiffness()
    k4 = (MASS * omega**2 - (0.0 if foundation is None else foundation)) / ei
    scale = np.abs(k4) ** 0.25  # 1/m
    for f_idx in range(omega.size):
        w = omega[f_idx : f_idx + 1]
        found = None if stiffness is None else stiffness[f_idx : f_idx + 1]
        h = 0.02 / scale[f_idx]
        for z0 in (0.7 / scale[f_idx], 2.0 / scale[f_idx]):
            z = z0 + h * np.arange(-3, 4)
            g = _green(rail, w, z, found)[0]
            d4 = (-g[0] + 12 * g[1] - 39 * g[2] + 56 * g[3] - 39 * g[4] + 12 * g[5] - g[6]) / (6 * h**4)
            residual = ei * d4 - ei * k4[f_idx] * g[3]
            assert abs(residual) <= 1e-5 * abs(ei * k4[f_idx] * g[3])
        h = 1e-3 / scale[f_idx]
        g = _green(rail, w, h * np.arange(4), found)[0]
        slope = (g[1] - g[0]) / h
        third = (g[3] - 3 * g[2] + 3 * g[1] - g[0]) / h**3
        assert abs(slope) <= 1e-2 * abs(g[0]) * scale[f_idx]
        # EI (g'''(0+) - g'''(0-)) = 2 EI g'''(0+) = 1 (unit force)
        assert abs(2 * ei * third - 1.0) <= 1e-2


def _inverse_fourier(omega: float, z: float, ei: complex, foundation: complex = 0.0) -> complex:
    """(1/pi) int_0^inf cos(xi z) / (EI (xi^4 - k^4)) d xi, numerically (independent of the branch)."""
    from scipy.integrate import quad

    k4 = (MASS * omega**2 - foundation) / ei
    peak = abs(k4) ** 0.25
    cut = 6 * peak
    value = 0j
    for unit, part in ((1.0, np.real), (1j, np.imag)):
        def integrand(xi, part=part):
            return part(1.0 / (ei * (xi**4 - k4)))

        near = quad(lambda xi, f=integrand: f(xi) * np.cos(xi * z), 0.0, cut, points=[peak], limit=2000,
                    epsabs=0.0, epsrel=1e-11)[0]
        if z == 0.0:
            tail = quad(integrand, cut, np.inf, epsabs=0.0, epsrel=1e-11)[0]
        else:
            tail = quad(integrand, cut, np.inf, weight="cos", wvar=z, epsabs=1e-22)[0]
        value += unit * (near + tail)
    return value / np.pi


@pytest.mark.parametrize("foundation", [0.0, PASSIVE_FOUNDATION])
@pytest.mark.parametrize("frequency", [50.0, 500.0, 3000.0])
def test_closed_form_matches_numerical_inverse_fourier_transform(frequency, foundation):
    rail = EulerBernoulliRail(RAIL)
    omega = np.array([2 * np.pi * frequency])
    separations = np.array([0.0, 0.2, 1.0, 3.0])
    stiffness = None if foundation == 0.0 else np.full((1, 1, 1), foundation)
    closed = _green(rail, omega, separations, stiffness)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # quad's tail accuracy notes; the tail is ~1e-20 m/N
        numeric = np.array([_inverse_fourier(omega[0], z, rail.bending_stiffness(), foundation) for z in separations])
    np.testing.assert_allclose(closed, numeric, rtol=0, atol=1e-7 * abs(closed[0]))


# --- (3) the Timoshenko engine in the Euler-Bernoulli limit, and the real Timoshenko rail ------------------


class _ShearRigidTimoshenko(TimoshenkoRail):
    """Timoshenko section with G A kappa x ``factor`` and rho I / ``factor``^2: tends to Euler-Bernoulli."""

    def __init__(self, params, factor: float) -> None:
        super().__init__(params)
        self.factor = factor

    def matrices(self, omega):
        youngs, shear = self.complex_moduli()
        mass, d2, d1, stiffness = timoshenko_section(
            youngs, shear * self.factor, self.density, self.area, self.second_moment, self.shear_coefficient
        )
        mass = mass.copy()
        mass[1, 1] /= self.factor**2
        return SectionMatrices(mass, d2, d1, stiffness)


@pytest.mark.parametrize("foundation", [None, PASSIVE_FOUNDATION])
def test_waveguide_engine_converges_to_closed_form_in_the_shear_rigid_limit(foundation):
    """The generic engine (state-space eigenvectors) applied to an ever stiffer-in-shear Timoshenko section."""
    omega = 2 * np.pi * FREQUENCIES
    stiffness = None if foundation is None else np.full((omega.size, 1, 1), foundation)
    z = np.array([0.0, 0.3, -0.3, 1.7])
    e_vec = np.array([[1.0], [0.0]])
    ours = _green(EulerBernoulliRail(RAIL), omega, z, stiffness)
    errors = []
    for factor in (1e3, 1e4):
        reference = _ShearRigidTimoshenko(RAIL, factor).green_function(omega, stiffness)(z, e_vec, e_vec)[..., 0, 0]
        errors.append(np.max(np.abs(ours - reference) / np.abs(reference[:, :1]), axis=1))
    # measured at factor 1e4: <= 7.5e-4 (at 5 kHz), 4e-7..7e-6 below 100 Hz; the error is O(1/factor)
    assert np.max(errors[1]) <= 1e-3
    high = FREQUENCIES >= 300
    np.testing.assert_allclose(errors[0][high] / errors[1][high], 10.0, rtol=0.05)


def test_free_rail_converges_to_timoshenko_at_low_frequency():
    frequency = np.array([1.0, 10.0, 20.0, 50.0, 100.0, 200.0, 300.0, 1000.0, 2000.0, 3000.0])
    omega = 2 * np.pi * frequency
    e_vec = np.array([[1.0], [0.0]])
    timo = TimoshenkoRail(RAIL).green_function(omega)(np.zeros(1), e_vec, e_vec)[:, 0, 0, 0]
    ours = _green(EulerBernoulliRail(RAIL), omega, [0.0])[:, 0]
    level = np.abs(20 * np.log10(np.abs(ours / timo)))
    # measured: 0.000 dB (1 Hz), 0.003 (50), 0.011 (100), 0.039 (200), 0.085 (300), 0.82 (1k), 2.48 (2k), 4.11 (3k)
    assert np.all(level[frequency <= 300] <= 0.1)
    assert np.all(np.diff(level) > 0)
    assert level[frequency == 2000.0][0] > 2.0 and level[frequency == 3000.0][0] > 3.5
    relative = np.abs(ours - timo) / np.abs(timo)
    assert relative[0] < 1e-3
    assert relative[1] / relative[2] == pytest.approx(0.5, rel=0.05)  # the gap closes linearly in omega


# --- (4) passivity and symmetry --------------------------------------------------------------------------


@pytest.mark.parametrize("loss_factor", [0.0, 0.01, 0.3])
def test_point_receptance_is_passive(loss_factor):
    rng = np.random.default_rng(7)
    omega = 2 * np.pi * np.geomspace(1.0, 5000.0, 60)
    rail = EulerBernoulliRail(dict(RAIL, loss_factor=loss_factor))
    free = _green(rail, omega, [0.0])[:, 0]
    assert np.all(free.imag < 0)
    # any passive foundation: Im Z >= 0, real part of either sign (mass- or stiffness-like)
    foundation = (rng.normal(scale=1e8, size=omega.size) + 1j * rng.uniform(0, 5e7, size=omega.size))[:, None, None]
    supported = _green(rail, omega, [0.0], foundation)[:, 0]
    assert np.all(supported.imag <= 0)


def test_symmetric_in_separation_and_outgoing():
    rail = EulerBernoulliRail(RAIL)
    omega = 2 * np.pi * FREQUENCIES
    z = np.linspace(0.05, 10.0, 40)
    np.testing.assert_array_equal(_green(rail, omega, z), _green(rail, omega, -z))
    far = _green(rail, omega, [20.0, 40.0])
    assert np.all(np.abs(far[:, 1]) <= np.abs(far[:, 0]))  # decays away from the load


def test_projection_shapes():
    rail = EulerBernoulliRail(RAIL)
    omega = 2 * np.pi * np.array([100.0, 200.0, 300.0])
    green = rail.green_function(omega)
    out = green(np.array([0.0, 0.6]), np.array([[1.0, 2.0], [0.0, 0.0]]), np.array([[1.0, -1.0, 0.5], [0.0, 0.0, 0.0]]))
    assert out.shape == (3, 2, 2, 3) and out.dtype == complex
    scalar = out[:, :, 0, 0]
    np.testing.assert_allclose(out, scalar[..., None, None] * np.outer([1.0, 2.0], [1.0, -1.0, 0.5]))
    full = green(np.array([0.0, 0.6]))  # identity projections by default
    assert full.shape == (3, 2, 2, 2)
    np.testing.assert_allclose(full[..., 0, 0], scalar)
    with pytest.raises(ValueError, match="two rows"):
        green(np.zeros(1), np.ones((1, 1)), np.ones((1, 1)))
    with pytest.raises(ValueError, match="foundation"):
        rail.green_function(omega, np.zeros((3, 2, 2)))


# --- (5) closed-form waves ----------------------------------------------------------------------------------


@pytest.mark.parametrize("loss_factor", [0.0, 0.01, 0.3])
def test_waves_rebuild_the_closed_form_green_matrix(loss_factor):
    """The waves through the engine's residue sum (green_matrix) equal the closed form, all four entries.

    Measured: <= 6e-16 of the largest entry per frequency.
    """
    from railfw.kernels.waveguide import green_matrix

    rail = EulerBernoulliRail(dict(RAIL, loss_factor=loss_factor))
    omega = 2 * np.pi * np.array([1.0, 50.0, 300.0, 1000.0, 5000.0])
    z = np.array([-7.3, -0.6, -1e-3, 0.0, 1e-3, 0.6, 3.1, 15.0])
    closed = rail.green_function(omega)(z)
    from_waves = green_matrix(rail.free_waves(omega), z)
    scale = np.abs(closed).max(axis=(1, 2, 3), keepdims=True)
    assert np.all(np.abs(from_waves - closed) <= 1e-13 * scale)
    # per entry where it does not vanish (g_u'F and g_uM are zero at z = 0)
    nonzero = np.abs(closed) > 1e-6 * scale
    assert np.max(np.abs(from_waves - closed)[nonzero] / np.abs(closed)[nonzero]) <= 1e-10


def test_waves_are_outgoing_and_the_green_matrix_is_reciprocal():
    rail = EulerBernoulliRail(RAIL)
    omega = 2 * np.pi * FREQUENCIES
    modes = rail.free_waves(omega)
    assert np.all(modes.exponents_right.real < 0) and np.all(modes.exponents_left.real > 0)
    np.testing.assert_allclose(modes.exponents_left, -modes.exponents_right)
    k = rail.wavenumber(omega)
    np.testing.assert_allclose(k**4 * rail.bending_stiffness(), MASS * omega**2, rtol=1e-12)
    z = np.array([0.3, 1.1, 4.0])
    g = rail.green_function(omega)
    # g_ij(z) = g_ji(-z); the slope per force is the derivative of the deflection per force
    np.testing.assert_allclose(g(z), np.swapaxes(g(-z), -1, -2), rtol=1e-12)
    h = 1e-6
    slope = (g(z + h)[..., 0, 0] - g(z - h)[..., 0, 0]) / (2 * h)
    np.testing.assert_allclose(g(z)[..., 1, 0], slope, rtol=1e-6)


# --- (6) parameters --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("key", "value"),
    [("E", -2.1e11), ("E", 2.1e5), ("density", float("nan")), ("area", 0.0), ("second_moment", "big"),
     ("loss_factor", -0.1), ("loss_factor", 2.0)],
)
def test_bad_parameters_name_the_key(key, value):
    with pytest.raises(ConfigError, match=rf"^rail\.{key}=") as err:
        EulerBernoulliRail(dict(RAIL, **{key: value}))
    assert err.value.key == f"rail.{key}"


def test_missing_parameter_names_the_key():
    params = dict(RAIL)
    del params["second_moment"]
    with pytest.raises(ConfigError, match=r"rail\.second_moment"):
        EulerBernoulliRail(params)


def test_timoshenko_keys_are_ignored_and_logged(caplog):
    with caplog.at_level(logging.INFO, logger="railfw_euler_bernoulli.rail"):
        rail = EulerBernoulliRail(dict(RAIL, model="euler_bernoulli", G="not used", shear_coefficient=None))
    assert "rail.G" in caplog.text and "rail.shear_coefficient" in caplog.text
    lean = {key: RAIL[key] for key in EulerBernoulliRail.parameter_names}
    np.testing.assert_array_equal(_green(rail, np.array([600.0]), [0.0]),
                                  _green(EulerBernoulliRail(lean), np.array([600.0]), [0.0]))
    assert set(EulerBernoulliRail.parameter_names) == {"E", "density", "area", "second_moment", "loss_factor"}


def test_kernel_function_matches_the_model():
    rail = EulerBernoulliRail(RAIL)
    omega = 2 * np.pi * np.array([20.0, 700.0])
    z = np.array([0.0, -0.6, 2.4])
    foundation = np.full(omega.size, PASSIVE_FOUNDATION)
    kernel = euler_bernoulli_green(omega, z, rail.bending_stiffness(), rail.mass_per_length(), foundation)
    np.testing.assert_allclose(_green(rail, omega, z, foundation[:, None, None]), kernel, rtol=1e-14)
