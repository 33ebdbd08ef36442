"""Single Timoshenko beam: section matrices and the closed-form Green's function.

=========  =================  ======================================
symbol     variable           meaning, unit
=========  =================  ======================================
E          ``youngs``         Young's modulus (complex with loss), Pa
G          ``shear``          shear modulus (complex with loss), Pa
rho        ``density``        density, kg/m^3
A          ``area``           cross-sectional area, m^2
I          ``second_moment``  area moment of inertia, m^4
kappa      ``kappa``          shear coefficient, -
=========  =================  ======================================

References
----------
Thesis eq. (4.11)-(4.13) (after Heckl and Thompson), eq. (2.1)-(2.8) for one beam.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["timoshenko_section", "timoshenko_green_closed_form"]


def timoshenko_section(
    youngs: complex, shear: complex, density: float, area: float, second_moment: float, kappa: float
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """M, D, G, K_R of one Timoshenko beam, q = (u, Phi) (eq. 2.4-2.7 restricted to one beam).

    Parameters
    ----------
    youngs, shear : complex
        E, G (Pa), complex with the loss factor.
    density : float
        rho (kg/m^3).
    area : float
        A (m^2).
    second_moment : float
        I (m^4).
    kappa : float
        Shear coefficient (-).

    Returns
    -------
    mass, d2, d1, stiffness : ndarray, shape (2, 2), complex
        M = diag(rho A, rho I) (kg/m, kg m), D = diag(G A kappa, E I) (N, N m^2),
        G = [[0, -G A kappa], [G A kappa, 0]] (N), K_R = diag(0, G A kappa) (N).
    """
    shear_stiffness = shear * area * kappa
    mass = np.diag([density * area, density * second_moment]).astype(complex)
    d2 = np.diag([shear_stiffness, youngs * second_moment]).astype(complex)
    d1 = np.array([[0.0, -shear_stiffness], [shear_stiffness, 0.0]], dtype=complex)
    stiffness = np.diag([0.0, shear_stiffness]).astype(complex)
    return mass, d2, d1, stiffness


def timoshenko_green_closed_form(
    omega: ArrayLike, separation: ArrayLike, youngs: complex, shear: complex, density: float,
    area: float, second_moment: float, kappa: float,
) -> NDArray[np.complex128]:
    """Receptance g(z, z') of a free infinite Timoshenko beam in closed form, eq. (4.11)-(4.13).

    A propagating wave e^{-i k1 |z|} plus a near-field wave e^{-k2 |z|}; eq. 4.13 corrected as in
    docs/theory/rail_models.md#single-timoshenko-beam. The e^{i omega t} factor is omitted.

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s, > 0).
    separation : array_like, shape (P,)
        z - z' (m).
    youngs, shear, density, area, second_moment, kappa : complex or float
        The beam section as in :func:`timoshenko_section` (Pa, Pa, kg/m^3, m^2, m^4, -).

    Returns
    -------
    ndarray, shape (F, P), complex
        Displacement per unit force (m/N).
    """
    w = np.asarray(omega, dtype=float)[:, None]
    z = np.abs(np.asarray(separation, dtype=float))[None, :]
    e, g, rho, a, i, k = youngs, shear, density, area, second_moment, kappa
    sum_ = rho / e + rho / (g * k)
    root = np.sqrt((rho / e - rho / (g * k)) ** 2 + 4 * rho * a / (e * i * w**2) + 0j)
    k1 = w / np.sqrt(2) * np.sqrt(sum_ + root)  # eq. (4.12a)
    k2 = w / np.sqrt(2) * np.sqrt(-sum_ + root + 0j)  # eq. (4.12b)
    # principal roots: choose Im k1 <= 0 (outgoing/decaying e^{-i k1 |z|}) and Re k2 >= 0
    k1 = np.where(k1.imag > 0, -k1, k1)
    k2 = np.where(k2.real < 0, -k2, k2)
    shear_stiffness = g * a * k
    scale = shear_stiffness * e * i * (k1**2 + k2**2)
    # eq. (4.13) as printed lacks I in the prefactor and has -EI k2^2 in u2; the partial-fraction
    # inversion of -(rho I w^2 - G A kappa - EI k^2) / det(k) gives the forms below
    u1 = 1j * (rho * i * w**2 - shear_stiffness - e * i * k1**2) / (2 * k1 * scale)  # eq. (4.13a)
    u2 = (rho * i * w**2 - shear_stiffness + e * i * k2**2) / (2 * k2 * scale)  # eq. (4.13b)
    return u1 * np.exp(-1j * k1 * z) + u2 * np.exp(-k2 * z)  # eq. (4.11)
