"""Passive wheels on the rail in closed form (thesis ch. 6): an independent check for the solvers' tests.

Not part of railfw: the solvers couple wheels through their own assembled equations
(docs/theory/solvers.md, "Point attachments"); the tests in this folder compare them against these
closed forms of the thesis. The wheel's dynamic stiffness Z_w = 1/(alpha_W + alpha_C) (eq. 6.25)
is :func:`railfw.kernels.wheels.wheel_dynamic_stiffness`.

A passive wheel at z = a takes up the force -Z_w u(a) from the rail, so it pushes on the rail with
the interaction force P = -Z_w u(a), counted positive in the direction of the external force F at
z = 0 (eq. 6.3). Everything here is expressed by receptances of the *bare* track (no wheels):
alpha(x, s), the rail displacement at x per unit force at s (m/N), complex arrays over frequency
(F,) or (F, ...). The wheel enters through Z_w (N/m, complex, (F,)); the forms are written with Z_w
in the numerator (P/F = -Z_w alpha / (1 + Z_w alpha_P)), equal to the thesis's
-alpha / (alpha_W + alpha_C + alpha_P) but finite where Z_w = 0.

See docs/theory/wheels.md#passive-wheels-on-the-track-closed-forms.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "one_wheel_force",
    "one_wheel_receptance",
    "two_wheel_force",
    "two_wheel_receptance",
    "wheel_forces",
    "receptance_with_wheels",
]


def one_wheel_force(transfer_to_wheel: ArrayLike, wheel_point: ArrayLike, z_w: ArrayLike) -> NDArray[np.complex128]:
    """Interaction force P/F of one passive wheel (eq. 6.4, 6.10), positive along F.

    P/F = -alpha_F^RT(a) / (alpha_W + alpha_C + alpha_P^R), written with Z_w in the numerator.

    Parameters
    ----------
    transfer_to_wheel : array_like, shape (F, ...), complex
        alpha_F^RT(a): the bare rail at the wheel per unit force at z = 0 (m/N).
    wheel_point : array_like, complex
        alpha_P^R: the bare point receptance at the wheel (m/N).
    z_w : array_like, complex
        Z_w (N/m).

    Returns
    -------
    ndarray, broadcast shape, complex
        P/F (-).
    """
    z = np.asarray(z_w, dtype=complex)
    return -z * np.asarray(transfer_to_wheel) / (1.0 + z * np.asarray(wheel_point))


def one_wheel_receptance(
    direct: ArrayLike, transfer_to_wheel: ArrayLike, from_wheel: ArrayLike, wheel_point: ArrayLike, z_w: ArrayLike
) -> NDArray[np.complex128]:
    """Rail receptance at x with one passive wheel at a (eq. 6.5-6.7, 6.11-6.12).

    alpha_w(x) = alpha(x, 0) + (P/F) alpha(x, a); at x = 0, with reciprocity alpha(0, a) = alpha(a, 0),
    this is eq. 6.7: alpha^R - alpha^RT(a)^2 / (alpha_W + alpha_C + alpha^R).

    Parameters
    ----------
    direct : array_like, complex
        alpha(x, 0) of the bare track (m/N).
    transfer_to_wheel, wheel_point, z_w : array_like, complex
        As for :func:`one_wheel_force` (m/N, m/N, N/m).
    from_wheel : array_like, complex
        alpha(x, a): the bare rail at x per unit force at the wheel (m/N).

    Returns
    -------
    ndarray, broadcast shape, complex
        alpha_w(x) (m/N).
    """
    force = one_wheel_force(transfer_to_wheel, wheel_point, z_w)
    return np.asarray(direct) + force * np.asarray(from_wheel)


def two_wheel_force(
    transfer_to_wheel: ArrayLike, wheel_point: ArrayLike, between_wheels: ArrayLike, z_w: ArrayLike
) -> NDArray[np.complex128]:
    """Force P/F on each of two equal wheels at z = -a and +a (eq. 6.19).

    Valid where the bare track is symmetric about z = 0 (continuous track; discrete with the force
    and both wheels at mid-span or above sleepers):
    P/F = -alpha^RT(a) / (alpha_W + alpha_C + alpha^R + alpha^RT(2a)).

    Parameters
    ----------
    transfer_to_wheel : array_like, complex
        alpha^RT(a) (m/N).
    wheel_point : array_like, complex
        alpha^R at a wheel (m/N).
    between_wheels : array_like, complex
        alpha^RT(2a): the bare rail at one wheel per unit force at the other (m/N).
    z_w : array_like, complex
        Z_w (N/m).

    Returns
    -------
    ndarray, broadcast shape, complex
        P/F (-).
    """
    z = np.asarray(z_w, dtype=complex)
    return -z * np.asarray(transfer_to_wheel) / (1.0 + z * (np.asarray(wheel_point) + np.asarray(between_wheels)))


def two_wheel_receptance(
    direct: ArrayLike, from_left: ArrayLike, from_right: ArrayLike, transfer_to_wheel: ArrayLike,
    wheel_point: ArrayLike, between_wheels: ArrayLike, z_w: ArrayLike,
) -> NDArray[np.complex128]:
    """Rail receptance at x with two wheels at -a and +a (eq. 6.20-6.21).

    At x = 0: alpha^R + 2 (P/F) alpha^RT(a) (eq. 6.21).

    Parameters
    ----------
    direct : array_like, complex
        alpha(x, 0) (m/N).
    from_left, from_right : array_like, complex
        alpha(x, -a), alpha(x, a) of the bare track (alpha^RT(x + a), alpha^RT(x - a) on a uniform
        track), m/N.
    transfer_to_wheel, wheel_point, between_wheels, z_w : array_like, complex
        As for :func:`two_wheel_force`.

    Returns
    -------
    ndarray, broadcast shape, complex
        alpha_w(x) (m/N).
    """
    force = two_wheel_force(transfer_to_wheel, wheel_point, between_wheels, z_w)
    return np.asarray(direct) + force * (np.asarray(from_left) + np.asarray(from_right))


def wheel_forces(receptances: ArrayLike, excitation: ArrayLike, z_w: ArrayLike) -> NDArray[np.complex128]:
    """Interaction forces P_n/F of M passive wheels (eq. 6.23-6.26, 6.30-6.34).

    Solves u_m + sum_n alpha(z_m, z_n) Z_n u_n = alpha(z_m, 0) for the wheel displacements u and
    returns P_n/F = -Z_n u_n. One stacked solve over frequency.

    Parameters
    ----------
    receptances : array_like, shape (F, M, M), complex
        alpha(z_m, z_n) of the bare track between the wheel positions (point receptances on the
        diagonal), m/N.
    excitation : array_like, shape (F, M), complex
        alpha(z_m, 0): the bare rail at each wheel per unit force at z = 0 (m/N).
    z_w : array_like, shape (F, M) or broadcastable, complex
        Each wheel's Z_w (N/m).

    Returns
    -------
    ndarray, shape (F, M), complex
        P_n/F (-).
    """
    alpha = np.asarray(receptances, dtype=complex)
    rhs = np.asarray(excitation, dtype=complex)
    z = np.broadcast_to(np.asarray(z_w, dtype=complex), rhs.shape)
    system = alpha * z[:, None, :]
    count = alpha.shape[-1]
    system[:, np.arange(count), np.arange(count)] += 1.0
    displacement = np.linalg.solve(system, rhs[..., None])[..., 0]
    return -z * displacement


def receptance_with_wheels(direct: ArrayLike, from_wheels: ArrayLike, forces: ArrayLike) -> NDArray[np.complex128]:
    """Rail receptance at P points with M wheels on the track (eq. 6.27-6.29, 6.35).

    alpha_w(x) = alpha(x, 0) + sum_n (P_n/F) alpha(x, z_n).

    Parameters
    ----------
    direct : array_like, shape (F, P), complex
        alpha(x, 0) of the bare track (m/N).
    from_wheels : array_like, shape (F, P, M), complex
        alpha(x, z_n) (m/N).
    forces : array_like, shape (F, M), complex
        P_n/F from :func:`wheel_forces` (-).

    Returns
    -------
    ndarray, shape (F, P), complex
        alpha_w(x) (m/N).
    """
    return np.asarray(direct) + np.einsum("fpm,fm->fp", np.asarray(from_wheels), np.asarray(forces))
