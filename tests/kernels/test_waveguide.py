"""Generic waveguide engine against the closed-form Timoshenko Green's function (eq. 4.11-4.13)."""

from __future__ import annotations

import numpy as np
import pytest

from railfw.kernels.timoshenko import timoshenko_green_closed_form, timoshenko_section
from railfw.kernels.waveguide import cuton_frequencies, green_matrix, waveguide_modes, wavenumbers

RAIL = dict(density=7850.0, area=7.69e-3, second_moment=30.55e-6, kappa=0.4)
FREQ = np.linspace(20.0, 6000.0, 400)
OMEGA = 2 * np.pi * FREQ
SEPARATIONS = np.array([0.0, 0.07, 0.3, -0.6, 1.8, -4.2, 12.0])


def _moduli(eta):
    return 2.1e11 * (1 + 1j * eta), 0.77e11 * (1 + 1j * eta)


@pytest.mark.parametrize("eta", [0.0, 0.01, 0.2])
def test_engine_matches_closed_form(eta):
    youngs, shear = _moduli(eta)
    mats = timoshenko_section(youngs, shear, RAIL["density"], RAIL["area"], RAIL["second_moment"], RAIL["kappa"])
    modes = waveguide_modes(OMEGA, *mats)
    engine = green_matrix(modes, SEPARATIONS)[:, :, 0, 0]
    closed = timoshenko_green_closed_form(OMEGA, SEPARATIONS, youngs, shear, **RAIL)
    np.testing.assert_allclose(engine, closed, rtol=1e-9, atol=0)


def test_free_rail_is_passive_and_reciprocal():
    youngs, shear = _moduli(0.01)
    mats = timoshenko_section(youngs, shear, RAIL["density"], RAIL["area"], RAIL["second_moment"], RAIL["kappa"])
    modes = waveguide_modes(OMEGA, *mats)
    assert np.all(green_matrix(modes, 0.0)[:, 0, 0, 0].imag < 0)
    g_plus = green_matrix(modes, np.array([0.45]))[:, 0]
    g_minus = green_matrix(modes, np.array([-0.45]))[:, 0]
    # reciprocity with the rotation's odd parity: g_uu(z) = g_uu(-z), g_phi_u(z) = -g_u_phi(z)
    np.testing.assert_allclose(g_plus[:, 0, 0], g_minus[:, 0, 0], rtol=1e-10)
    np.testing.assert_allclose(g_plus[:, 1, 0], -g_plus[:, 0, 1], rtol=1e-10)
    np.testing.assert_allclose(g_plus[:, 1, 0], -g_minus[:, 1, 0], rtol=1e-10)


def test_low_frequency_limit_is_the_euler_bernoulli_free_beam():
    # far below the shear cut-on the Timoshenko free-rail point receptance tends to EB's -(1+i)/(4 EI k^3)
    youngs, shear = _moduli(0.0)
    mats = timoshenko_section(youngs, shear, RAIL["density"], RAIL["area"], RAIL["second_moment"], RAIL["kappa"])
    omega = 2 * np.pi * np.array([0.5, 2.0, 10.0])
    modes = waveguide_modes(omega, *mats)
    ei = 2.1e11 * RAIL["second_moment"]
    k = (RAIL["density"] * RAIL["area"] * omega**2 / ei) ** 0.25
    euler_bernoulli = -(1 + 1j) / (4 * ei * k**3)
    error = np.abs(green_matrix(modes, 0.0)[:, 0, 0, 0] / euler_bernoulli - 1)
    assert error[0] < 5e-4
    assert error[0] < error[1] < error[2] < 1e-2  # shear and rotary inertia grow with frequency


def test_wavenumbers_solve_the_quadratic_eigenproblem():
    youngs, shear = _moduli(0.01)
    mass, d2, d1, stiff = timoshenko_section(youngs, shear, RAIL["density"], RAIL["area"], RAIL["second_moment"],
                                             RAIL["kappa"])
    k = wavenumbers(OMEGA, mass, d2, d1, stiff)
    assert k.shape == (OMEGA.size, 2)
    assert np.all(k.imag <= 1e-12)
    for f in (10, 200, 399):
        for kk in k[f]:
            matrix = -(kk**2) * d2 - 1j * kk * d1 + OMEGA[f] ** 2 * mass - stiff  # eq. (2.12)
            assert abs(np.linalg.det(matrix)) < 1e-8 * np.linalg.norm(matrix) ** 2


def test_timoshenko_cuton_is_the_shear_rotation_frequency():
    mass, _, _, stiff = timoshenko_section(2.1e11, 0.77e11, **{"density": 7850.0, "area": 7.69e-3,
                                                               "second_moment": 30.55e-6, "kappa": 0.4})
    expected = np.sqrt(0.77e11 * 7.69e-3 * 0.4 / (7850.0 * 30.55e-6)) / (2 * np.pi)
    cut = cuton_frequencies(mass, stiff)
    assert cut[0] == 0.0
    assert cut[1] == pytest.approx(expected, rel=1e-10)


def _rail_matrices(experiment: str, omega):
    import railfw
    from railfw.api import resolved_config
    from railfw.assembly.track import build_track

    plain = resolved_config(railfw.compose([f"+experiment={experiment}"]))
    return build_track(plain["rail"], plain["track"], "midspan").rail.matrices(omega)


@pytest.mark.parametrize(("experiment", "odd"), [
    ("thesis/ch5_uniform", [False, True]),  # w, psi
    ("thesis/fig2_12", [False, True, False, True]),  # head w, psi; foot w, psi
    ("thesis/fig3_12", [False, True, False, False, True, False]),  # multiple beam: slopes odd
])
def test_half_size_eigenproblem_gives_the_same_waves(experiment, odd):
    """The n x n problem in lambda^2 (mirror classes) and the 2n state-space problem agree: to 1e-8
    relative for the smallest wavenumbers (a few 1e-10 seen: mu = lambda^2 spans a squared range),
    the Green's function to 1e-8 of its largest entry."""
    from railfw.kernels.waveguide import parity_classes

    omega = 2 * np.pi * np.geomspace(5.0, 8000.0, 400)
    m = _rail_matrices(experiment, omega)
    assert parity_classes(m.mass, m.d2, m.d1, m.stiffness).tolist() == odd
    full = waveguide_modes(omega, m.mass, m.d2, m.d1, m.stiffness, half_size=False)
    half = waveguide_modes(omega, m.mass, m.d2, m.d1, m.stiffness)
    for a, b in ((full.exponents_right, half.exponents_right), (full.exponents_left, half.exponents_left)):
        np.testing.assert_allclose(np.sort_complex(b), np.sort_complex(a), rtol=1e-8, atol=1e-12)
    z = np.array([0.0, 0.25, 1.7, 6.0, -0.4, -3.0])
    g_full, g_half = green_matrix(full, z), green_matrix(half, z)
    scale = np.abs(g_full).max(axis=(1, 2, 3), keepdims=True)
    assert (np.abs(g_half - g_full) / scale).max() < 1e-8  # per frequency


def test_a_coupling_against_the_mirror_classes_falls_back_to_the_state_space_problem():
    from railfw.kernels.waveguide import parity_classes

    d2, d1 = np.diag([2.0, 3.0]), np.array([[0.0, -1.0], [1.0, 0.0]])
    mass, stiffness = np.eye(2), np.array([[5.0, 0.5], [0.5, 4.0]])  # K couples w with psi: no mirror classes
    assert parity_classes(mass, d2, d1, stiffness) is None
    assert parity_classes(mass, d2, np.diag([1.0, 0.0]), np.diag([5.0, 4.0])) is None  # G on the diagonal
    omega = np.array([1.0, 3.0])
    modes = waveguide_modes(omega, mass, d2, d1, stiffness)  # the 2n problem: still a valid solution
    lam, q = modes.exponents_right, modes.shapes_right
    residual = (d2[None, None] * lam[:, :, None, None] ** 2 + d1[None, None] * lam[:, :, None, None]
                + omega[:, None, None, None] ** 2 * mass - stiffness) @ np.moveaxis(q, -1, 1)[..., None]
    assert np.abs(residual).max() < 1e-12
