"""Multiple beam model of a rail for lateral vibration: section matrices (thesis ch. 3, App. B).

Head and foot are Timoshenko beams in lateral bending with St Venant torsion; the web is a
continuum of vertical Euler-Bernoulli beams of length h_w joining them rigidly. Coordinates
q = (v_h, psi_h, theta_h, v_f, psi_f, theta_f) (eq. 3.5, B10; m, rad, rad, m, rad, rad). The free
rail obeys eq. (3.4)/(3.13), D q'' + G q' + (omega^2 M - K_R) q = 0, with

    M = M_hf + T^T M_w T  (eq. B1, B6),    K_R = K_s + T^T K_w T  (eq. B2, B9),
    D  (eq. B7),    G  (eq. B8 completed),

T the web end coordinates w = T q (eq. 3.3). All matrices are per unit rail length, SI units
(E, G in Pa; areas m^2; second moments and torsion constants m^4; I_w m^4/m; lengths m).
Pure numpy.

Derivation, the web element, the corrections to B2 and B8, symbols and units:
docs/theory/rail_models.md#multiple-beam-lateral.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "web_element_mass",
    "web_element_stiffness",
    "web_transformation",
    "effective_torsion_constants",
    "multi_beam_section",
    "top_of_head_vector",
    "foot_underside_vector",
]


def web_element_mass(density: float, web_area: float, web_height: float) -> NDArray[np.float64]:
    """Web mass matrix M_w per unit rail length, eq. (B1): rho A_w / 420 times the cubic-element matrix.

    Coordinates (head-end displacement, head-end slope, foot-end displacement, foot-end slope).

    Parameters
    ----------
    density : float
        rho (kg/m^3).
    web_area : float
        A_w = t_w h_w, web area in the rail cross-section (m^2).
    web_height : float
        h_w, length of the web beams (m).

    Returns
    -------
    ndarray, shape (4, 4)
        M_w (kg/m, kg, kg m by entry).
    """
    h = web_height
    core = np.array(
        [
            [156.0, -22.0 * h, 54.0, 13.0 * h],
            [-22.0 * h, 4.0 * h**2, -13.0 * h, -3.0 * h**2],
            [54.0, -13.0 * h, 156.0, 22.0 * h],
            [13.0 * h, -3.0 * h**2, 22.0 * h, 4.0 * h**2],
        ]
    )
    return density * web_area / 420.0 * core


def web_element_stiffness(youngs: complex, web_second_moment: float, web_height: float) -> NDArray[np.complex128]:
    """Web stiffness matrix K_w per unit rail length, eq. (B2) with the prefactor E I_w / h_w^3.

    Parameters
    ----------
    youngs : complex
        E (Pa), complex with the rail loss factor.
    web_second_moment : float
        I_w = t_w^3 / 12, web second moment per unit rail length (m^4/m).
    web_height : float
        h_w (m).

    Returns
    -------
    ndarray, shape (4, 4), complex
        K_w (N/m^2, N/m, N by entry), coordinates as :func:`web_element_mass`.
    """
    h = web_height
    core = np.array(
        [
            [12.0, -6.0 * h, -12.0, -6.0 * h],
            [-6.0 * h, 4.0 * h**2, 6.0 * h, 2.0 * h**2],
            [-12.0, 6.0 * h, 12.0, 6.0 * h],
            [-6.0 * h, 2.0 * h**2, 6.0 * h, 4.0 * h**2],
        ]
    )
    return youngs * web_second_moment / h**3 * core.astype(complex)


def web_transformation(head_half_height: float, foot_half_height: float) -> NDArray[np.float64]:
    """T of the web end coordinates w = T q = (v_h - h_h/2 theta_h, theta_h, v_f + h_f/2 theta_f, theta_f) (eq. 3.3).

    Parameters
    ----------
    head_half_height : float
        h_h/2, head centre to head underside (m).
    foot_half_height : float
        h_f/2, foot centre to foot top (m).

    Returns
    -------
    ndarray, shape (4, 6)
        T (entries - or m).
    """
    t = np.zeros((4, 6))
    t[0, 0], t[0, 2] = 1.0, -head_half_height
    t[1, 2] = 1.0
    t[2, 3], t[2, 5] = 1.0, foot_half_height
    t[3, 5] = 1.0
    return t


def effective_torsion_constants(
    head_torsion_constant: float, foot_torsion_constant: float, web_torsion_constant: float, include_web: bool
) -> tuple[float, float]:
    """Torsion constants used in D: (J_h + J_w/3, J_f + 2 J_w/3) if ``include_web`` (ch. 3.2.4), else as given.

    Parameters
    ----------
    head_torsion_constant, foot_torsion_constant, web_torsion_constant : float
        J_h, J_f, J_w (m^4).
    include_web : bool
        Add the web's share (multiple beam I/II); False for the tuned set of App. C.

    Returns
    -------
    (float, float)
        Head and foot torsion constants (m^4).
    """
    if include_web:
        head = head_torsion_constant + web_torsion_constant / 3.0
        return head, foot_torsion_constant + 2.0 * web_torsion_constant / 3.0
    return head_torsion_constant, foot_torsion_constant


def multi_beam_section(
    youngs: complex,
    shear: complex,
    density: float,
    head_area: float,
    head_second_moment: float,
    head_polar_moment: float,
    head_torsion_constant: float,
    foot_area: float,
    foot_second_moment: float,
    foot_polar_moment: float,
    foot_torsion_constant: float,
    head_shear_coefficient: float,
    foot_shear_coefficient: float,
    web_area: float,
    web_second_moment: float,
    web_height: float,
    head_half_height: float,
    foot_half_height: float,
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """M, D, G, K_R of the multiple beam model, per unit rail length (eq. 3.4/3.13, B1-B12).

    Parameters
    ----------
    youngs, shear : complex
        E, G (Pa); may be complex (rail loss factor).
    density : float
        rho (kg/m^3).
    head_area, foot_area, web_area : float
        A_h, A_f, A_w (m^2).
    head_second_moment, foot_second_moment : float
        I_h, I_f for lateral bending (m^4).
    head_polar_moment, foot_polar_moment : float
        I_ph, I_pf (m^4).
    head_torsion_constant, foot_torsion_constant : float
        J_h, J_f as used in D (m^4); apply :func:`effective_torsion_constants` first for multiple
        beam I/II.
    head_shear_coefficient, foot_shear_coefficient : float
        kappa_h, kappa_f (-).
    web_second_moment : float
        I_w (m^4/m).
    web_height, head_half_height, foot_half_height : float
        h_w, h_h/2, h_f/2 (m).

    Returns
    -------
    mass, d2, d1, stiffness : ndarray, shape (6, 6), complex
        M (kg/m, kg m), D (N, N m^2), G (N), K_R (N/m^2, N) for
        q = (v_h, psi_h, theta_h, v_f, psi_f, theta_f).
    """
    shear_h = shear * head_area * head_shear_coefficient
    shear_f = shear * foot_area * foot_shear_coefficient
    mass_hf = density * np.diag(
        [head_area, head_second_moment, head_polar_moment, foot_area, foot_second_moment, foot_polar_moment]
    )
    d2 = np.diag(
        [shear_h, youngs * head_second_moment, shear * head_torsion_constant,
         shear_f, youngs * foot_second_moment, shear * foot_torsion_constant]
    ).astype(complex)
    d1 = np.zeros((6, 6), dtype=complex)
    d1[0, 1], d1[1, 0] = -shear_h, shear_h
    d1[3, 4], d1[4, 3] = -shear_f, shear_f
    stiffness_s = np.diag([0.0, shear_h, 0.0, 0.0, shear_f, 0.0]).astype(complex)
    t = web_transformation(head_half_height, foot_half_height)
    mass = (mass_hf + t.T @ web_element_mass(density, web_area, web_height) @ t).astype(complex)
    stiffness = stiffness_s + t.T @ web_element_stiffness(youngs, web_second_moment, web_height) @ t
    return mass, d2, d1, stiffness


def top_of_head_vector(head_half_height: float) -> NDArray[np.float64]:
    """(1, 0, h_h/2, 0, 0, 0): lateral displacement at the top of the head, and the force there (eq. 3.26, B17).

    Observation / force vector in q space, shape (6,) (entries - and m), for ``head_half_height`` h_h/2 (m).
    """
    return np.array([1.0, 0.0, head_half_height, 0.0, 0.0, 0.0])


def foot_underside_vector(foot_half_height: float) -> NDArray[np.float64]:
    """(0, 0, 0, 1, 0, -h_f/2): lateral displacement at the foot underside, where the pad acts (eq. 3.6, B18).

    Support-port vector in q space, shape (6,) (entries - and m), for ``foot_half_height`` h_f/2 (m).
    """
    return np.array([0.0, 0.0, 0.0, 1.0, 0.0, -foot_half_height])
