"""Multiple beam model of a rail for lateral vibration: section matrices (thesis ch. 3, App. B).

The rail head and foot are Timoshenko beams in lateral bending with St Venant torsion; the web is
a continuum of short vertical Euler-Bernoulli beams (length h_w, bending laterally) that join the
underside of the head to the top of the foot. Generalised coordinates (eq. 3.5, B10)

    q = (v_h, psi_h, theta_h, v_f, psi_f, theta_f)

v lateral displacement of the head/foot centre (m), psi the bending rotation of the section about
the vertical axis (rad), theta the rotation about the rail axis (rad). Sign convention of the
thesis (Fig. 3.2, eq. 3.3, 3.6, 3.26): a point at height y above the centre of the head (foot)
moves laterally by v + y theta. Hence

    top of the head        v_h + (h_h/2) theta_h       (force point, eq. 3.26, B17)
    underside of the head  v_h - (h_h/2) theta_h       (web top, eq. 3.3)
    top of the foot        v_f + (h_f/2) theta_f       (web bottom, eq. 3.3)
    underside of the foot  v_f - (h_f/2) theta_f       (pad, eq. 3.6, 3.27)

Web end coordinates w = (v_h - (h_h/2) theta_h, theta_h, v_f + (h_f/2) theta_f, theta_f) = T q
(the web end slopes equal the head/foot rotations: the joints are rigid). The equations of motion
(3.1)-(3.3) combine to (3.4)/(3.13)

    D q'' + G q' + (omega^2 M - K_R) q = 0,   M = M_hf + T^T M_w T,   K_R = K_s + T^T K_w T.

This T^T (.) T form is exactly the thesis's elimination of the web forces V_h, M_h, V_f, M_f
(eq. B5, B11, B12): the web force -V_h acts on the head at h_h/2 below its centre and so adds the
moment +V_h h_h/2 to the head torsion equation (3.1c); -V_f acts h_f/2 above the foot centre and
adds -V_f h_f/2 to (3.2c).

Web element (eq. B1-B2, after Przemieniecki). Cubic Euler-Bernoulli element of length h_w with
end coordinates ordered (head end displacement, head end slope, foot end displacement, foot end
slope), slope = dv/dy with y upwards (so it equals theta):

    M_w = rho A_w / 420 * [[ 156,    -22h,    54,     13h  ],
                           [ -22h,   4h^2,   -13h,   -3h^2 ],
                           [  54,    -13h,    156,    22h  ],
                           [  13h,  -3h^2,    22h,   4h^2  ]]

    K_w = E I_w / h^3  * [[  12,    -6h,    -12,    -6h  ],
                           [ -6h,    4h^2,    6h,    2h^2 ],
                           [ -12,     6h,     12,     6h  ],
                           [ -6h,    2h^2,    6h,    4h^2 ]]

with h = h_w. "Per unit length of rail": a strip of web of unit length along the rail is a beam of
cross-section t_w x 1 m and length h_w, so its mass factor is rho t_w h_w / 420 = rho A_w / 420
(A_w = t_w h_w is the web's area in the rail cross-section, as B1 prints) and its bending stiffness
is E t_w^3 / 12 = E I_w with I_w the web's second moment per unit rail length (m^4/m; UIC 60
simplified: t_w = 19 mm, I_w = 0.5716e-6). B1 and the signs of B2 are these standard matrices with
the nodes ordered head end first; the prefactor of B2 is garbled in the thesis text ("EI_w/h_w") and
must be E I_w / h_w^3 -- with it the k = 0 problem gives the web-bending cut-ons of Table 3.1
(1299 / 3632 Hz for I_w = 0.630e-6, 1237 / 3460 Hz for 0.5716e-6).

Head and foot (eq. B6, B7, B9, and B8 completed):

    M_hf = diag(rho A_h, rho I_h, rho I_ph, rho A_f, rho I_f, rho I_pf)
    D    = diag(G A_h kappa_h, E I_h, G J_h, G A_f kappa_f, E I_f, G J_f)
    K_s  = diag(0, G A_h kappa_h, 0, 0, G A_f kappa_f, 0)
    G    : G[0,1] = -G A_h kappa_h, G[1,0] = +G A_h kappa_h,
           G[3,4] = -G A_f kappa_f, G[4,3] = +G A_f kappa_f   (B8 as printed lost G[3,4]).

J_h, J_f here are the torsion constants actually used. Multiple beam I/II (ch. 3.2.4) add the web's
torsion constant, J_h + J_w/3 and J_f + 2 J_w/3, because the web beams carry no twisting stiffness;
the tuned set of App. C (Table C1) gives the totals directly (see :func:`effective_torsion_constants`).

Symbols and units
-----------------
===========  =================================================================  ==========
symbol       meaning                                                            unit
===========  =================================================================  ==========
E, G         Young's and shear modulus (complex with (1 + i eta_r))              Pa
rho          density                                                            kg/m^3
A_h, A_f     head, foot cross-sectional area                                    m^2
I_h, I_f     head, foot second moment for lateral bending (vertical axis)       m^4
I_ph, I_pf   head, foot polar moment of area (rotary inertia in torsion)        m^4
J_h, J_f     head, foot torsion constant (as used)                              m^4
kappa_h/_f   shear coefficients                                                 -
A_w          web cross-sectional area (t_w h_w)                                 m^2
I_w          web second moment per unit rail length (t_w^3 / 12)                m^4/m
h_w          web height (length of the web beams)                               m
h_h/2        distance head centre - head underside (web top) = head top         m
h_f/2        distance foot centre - foot top (web bottom) = foot underside      m
===========  =================================================================  ==========

All functions are pure numpy.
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
    """Web mass matrix M_w (4x4, per unit rail length) of eq. (B1), kg/m, kg, kg m.

    Coordinates (head-end displacement, head-end slope, foot-end displacement, foot-end slope).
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
    """Web stiffness matrix K_w (4x4, per unit rail length) of eq. (B2) with prefactor E I_w / h_w^3."""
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
    """T (4x6): web end coordinates w = T q = (v_h - h_h/2 theta_h, theta_h, v_f + h_f/2 theta_f, theta_f)."""
    t = np.zeros((4, 6))
    t[0, 0], t[0, 2] = 1.0, -head_half_height
    t[1, 2] = 1.0
    t[2, 3], t[2, 5] = 1.0, foot_half_height
    t[3, 5] = 1.0
    return t


def effective_torsion_constants(
    head_torsion_constant: float, foot_torsion_constant: float, web_torsion_constant: float, include_web: bool
) -> tuple[float, float]:
    """Torsion constants used in D: (J_h + J_w/3, J_f + 2 J_w/3) if ``include_web`` (ch. 3.2.4), else as given."""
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
    """M, D, G, K_R (each 6x6 complex, per unit rail length) of the multiple beam model.

    ``head_torsion_constant`` and ``foot_torsion_constant`` are the values used in D (apply
    :func:`effective_torsion_constants` first for multiple beam I/II). ``youngs`` and ``shear``
    may be complex (rail loss factor).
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
    """(1, 0, h_h/2, 0, 0, 0): lateral displacement at the top of the head / force there (eq. 3.26, B17)."""
    return np.array([1.0, 0.0, head_half_height, 0.0, 0.0, 0.0])


def foot_underside_vector(foot_half_height: float) -> NDArray[np.float64]:
    """(0, 0, 0, 1, 0, -h_f/2): lateral displacement at the foot underside, where the pad acts (eq. 3.6, B18)."""
    return np.array([0.0, 0.0, 0.0, 1.0, 0.0, -foot_half_height])
