"""Wheel, contact and roughness-excitation kernels (thesis 5.4, 6.2.3, 8.3; docs/theory/wheels.md).

Pure functions of arrays, vectorised over frequency. Sign convention: e^{+i omega t}; a receptance
is displacement / force at the wheel/rail contact, along the contact normal (vertical for the
vertical rail models). The contact force F acts on the rail in its positive displacement direction
and on the wheel in the opposite one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "HERTZ_REFERENCE_STIFFNESS", "HERTZ_REFERENCE_LOAD", "simple_wheel_receptance", "rigid_wheel_receptance",
    "modal_wheel_receptance", "hertz_stiffness", "wheel_dynamic_stiffness", "roughness_contact_force",
]

#: linearised Hertz contact stiffness of the thesis's wheel and rail at its reference load, N/m (6.2.3)
HERTZ_REFERENCE_STIFFNESS = 1.14e9
#: the static wheel/rail load of that stiffness, N
HERTZ_REFERENCE_LOAD = 50e3


def rigid_wheel_receptance(omega: ArrayLike, mass: float) -> NDArray[np.complex128]:
    """alpha_W = -1 / (M_w omega^2): the unsprung mass alone (rigid wheel).

    Parameters
    ----------
    omega : array_like
        Angular frequency (rad/s, > 0).
    mass : float
        M_w (kg).

    Returns
    -------
    ndarray, shape of ``omega``, complex
        alpha_W (m/N).
    """
    w = np.asarray(omega, dtype=float)
    return (-1.0 / (mass * w**2)).astype(complex)


def simple_wheel_receptance(omega: ArrayLike, mass: float, modal_stiffness: float) -> NDArray[np.complex128]:
    """alpha_W = 1/K_M - 1/(M_w omega^2) (eq. 6.9): mass M_w on the modal spring K_M.

    Zero at omega = sqrt(K_M / M_w) (430 Hz for 600 kg and 4.39e9 N/m).

    Parameters
    ----------
    omega, mass : array_like, float
        omega (rad/s, > 0) and M_w (kg) as in :func:`rigid_wheel_receptance`.
    modal_stiffness : float
        K_M (N/m).

    Returns
    -------
    ndarray, shape of ``omega``, complex
        alpha_W (m/N).
    """
    return 1.0 / modal_stiffness + rigid_wheel_receptance(omega, mass)


def modal_wheel_receptance(
    omega: ArrayLike, natural_frequency: ArrayLike, modal_mass: ArrayLike, loss_factor: ArrayLike
) -> NDArray[np.complex128]:
    """alpha_W = sum_n 1 / (m_n (omega_n^2 - omega^2 + i eta_n omega_n^2)) (eq. 6.8, radial point receptance).

    Parameters
    ----------
    omega : array_like
        Angular frequency (rad/s).
    natural_frequency : array_like, shape (M,)
        omega_n (rad/s); 0 is a rigid-body mode: -1/(m_n omega^2).
    modal_mass : array_like, shape (M,)
        m_n (kg), mode shapes normalised to 1 at the contact.
    loss_factor : array_like, shape (M,)
        eta_n (-).

    Returns
    -------
    ndarray, shape of ``omega``, complex
        alpha_W (m/N).
    """
    w = np.asarray(omega, dtype=float)[..., None]
    wn = np.asarray(natural_frequency, dtype=float)
    mn = np.asarray(modal_mass, dtype=float)
    eta = np.asarray(loss_factor, dtype=float)
    return np.sum(1.0 / (mn * (wn**2 * (1.0 + 1j * eta) - w**2)), axis=-1)


def hertz_stiffness(
    load: ArrayLike, reference_stiffness: float = HERTZ_REFERENCE_STIFFNESS,
    reference_load: float = HERTZ_REFERENCE_LOAD,
) -> NDArray[np.float64]:
    """Linearised Hertz contact stiffness K_H = K_ref (P / P_ref)^(1/3) (ch. 6.2.3).

    The Hertz law delta ~ P^(2/3) gives the tangent stiffness dP/d delta ~ P^(1/3).

    Parameters
    ----------
    load : array_like
        Static wheel load P (N, > 0).
    reference_stiffness : float, optional
        K_ref (N/m); default 1.14e9 N/m.
    reference_load : float, optional
        P_ref (N); default 50 kN.

    Returns
    -------
    ndarray, shape of ``load``
        K_H (N/m).
    """
    return reference_stiffness * np.cbrt(np.asarray(load, dtype=float) / reference_load)


def wheel_dynamic_stiffness(wheel_receptance: ArrayLike, contact_receptance: ArrayLike) -> NDArray[np.complex128]:
    """Z_w = 1 / (alpha_W + alpha_C) (eq. 6.25): the wheel with its contact spring, seen from the rail.

    At the anti-resonance alpha_W + alpha_C = 0 (195.5 Hz for the thesis wheel) Z_w is infinite: the
    wheel pins the rail.

    Parameters
    ----------
    wheel_receptance : array_like, complex
        alpha_W (m/N), e.g. (F, 1).
    contact_receptance : array_like
        alpha_C = 1/K_H (m/N), e.g. (W,); broadcasts against ``wheel_receptance``.

    Returns
    -------
    ndarray, broadcast shape (e.g. (F, W)), complex
        Z_w (N/m); inf where the sum vanishes.
    """
    total = np.asarray(wheel_receptance, dtype=complex) + np.asarray(contact_receptance, dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 / total


def roughness_contact_force(
    wheel_receptance: ArrayLike, contact_receptance: ArrayLike, rail_receptance: ArrayLike
) -> NDArray[np.complex128]:
    """Contact force per unit roughness F / r = -1 / (alpha_W + alpha_C + alpha_R) (eq. 5.7, 6.1, 8.6).

    With it the rail moves alpha_R F, the wheel -alpha_W F and the contact spring compresses
    alpha_C F, so that u_W - u_R - alpha_C F = r (docs/theory/wheels.md#roughness-excitation).

    Parameters
    ----------
    wheel_receptance, contact_receptance : array_like, complex
        alpha_W, alpha_C (m/N), broadcastable.
    rail_receptance : array_like, complex
        alpha_R (m/N), the rail's point receptance at the contact, of the track with every other
        wheel standing on it.

    Returns
    -------
    ndarray, broadcast shape, complex
        F / r (N/m).
    """
    total = (np.asarray(wheel_receptance, dtype=complex) + np.asarray(contact_receptance, dtype=complex)
             + np.asarray(rail_receptance, dtype=complex))
    return -1.0 / total
