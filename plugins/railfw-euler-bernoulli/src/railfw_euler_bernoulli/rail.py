"""Euler-Bernoulli rail for vertical vibration with its closed-form Green's function.

With harmonic time dependence exp(+i omega t) the rail displacement u(z) on an optional
continuous foundation of per-length dynamic stiffness Z (N/m^2) obeys

    EI u'''' - m omega^2 u + Z u = F delta(z),        m = rho A,  EI = E (1 + i eta) I.

Fourier transforming with u(z) = (1/2pi) int U(xi) exp(-i xi z) d xi gives
U = F / (EI (xi^4 - k^4)) with

    k^4 = (m omega^2 - Z) / EI,

and closing the contour (partial fractions 1/(xi^4 - k^4) = [1/(xi^2 - k^2) - 1/(xi^2 + k^2)] / (2k^2),
(1/2pi) int exp(-i xi z) / (xi^2 + a^2) d xi = exp(-a|z|) / (2a) for Re a > 0) yields

    g(z) = -(1 / (4 EI k^3)) (i exp(-i k |z|) + exp(-k |z|))      (m/N),

valid for the fourth root k with Re k > 0 and Im k < 0, i.e. arg k in (-pi/2, 0): then the
travelling part exp(i (omega t - k|z|)) is outgoing and decays, and exp(-k|z|) is the near field.
The limits are kept: for an undamped free rail (k^4 > 0) k is real and positive (pure outgoing
wave); for an undamped rail below the foundation cut-on (k^4 < 0) arg k = -pi/4. Exactly one
fourth root lies in that quarter, found by taking arg(k^4) in (-2pi, 0] and dividing by 4.
Passivity: for the undamped free rail g(0) = -(1 + i) / (4 EI k^3), so Im g(0) < 0 as required
by the e^{+i omega t} convention.

Generalised coordinates q = (u, u') with the work-conjugate generalised forces (F, M): a force on
u and a moment on the slope u'. A unit moment is the force dipole -delta'(z), so its deflection is
-g'(z), and the full 2 x 2 Green's function matrix is, with s = sign(z) (s = +1 at z = 0),

    g_uF  = -(i e_p + e_n) / (4 EI k^3),        g_u'F = -s (e_p - e_n) / (4 EI k^2),
    g_uM  = +s (e_p - e_n) / (4 EI k^2),        g_u'M = (-i e_p + e_n) / (4 EI k),

e_p = exp(-ik|z|), e_n = exp(-k|z|). Its waves (``free_waves``) are the propagating pair
lambda = -+ik and the near fields lambda = -+k, 2 per direction, with shapes (1, lambda) and modal
amplitudes per unit (F, M), written in the residue form of the waveguide engine
g(z > 0) = -Phi_R exp(lambda_R z) P_R, g(z < 0) = +Phi_L exp(lambda_L z) P_L:

    z > 0: lambda_R = (-ik, -k),   P_R = [[ i/(4 EI k^3), -1/(4 EI k^2)],
                                          [ 1/(4 EI k^3),  1/(4 EI k^2)]],
    z < 0: lambda_L = (+ik, +k),   P_L = -P_R with the moment column's sign flipped
                                       = [[-i/(4 EI k^3), -1/(4 EI k^2)],
                                          [-1/(4 EI k^3),  1/(4 EI k^2)]].

=========  ==================  ==========================================
symbol     variable            meaning, unit
=========  ==================  ==========================================
E          ``youngs``          Young's modulus, Pa
eta        ``loss_factor``     rail loss factor (complex modulus E(1+i eta)), -
rho        ``density``         density, kg/m^3
A          ``area``            cross-sectional area, m^2
I          ``second_moment``   area moment of inertia, m^4
Z          ``foundation``      per-length foundation dynamic stiffness, N/m^2
k          ``wavenumber``      bending wavenumber with arg k in (-pi/2, 0], 1/m
=========  ==================  ==========================================
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railfw import params as p
from railfw.interfaces import GreenFunction, Output, RailModel, SupportPort
from railfw.kernels.waveguide import WaveguideModes

__all__ = ["EulerBernoulliRail", "bending_wavenumber", "euler_bernoulli_green", "euler_bernoulli_waves"]

logger = logging.getLogger(__name__)


def bending_wavenumber(k4: ArrayLike) -> NDArray[np.complex128]:
    """The fourth root k of ``k4`` with arg k in (-pi/2, 0] (Re k > 0, Im k <= 0).

    ``arg(k4)`` is taken in (-2 pi, 0] so that dividing it by four lands in that quarter; real
    positive ``k4`` gives a real positive k, real negative ``k4`` gives arg k = -pi/4.
    """
    k4 = np.asarray(k4, dtype=complex)
    theta = np.angle(k4)
    theta = np.where(theta > 0.0, theta - 2.0 * np.pi, theta)
    return np.abs(k4) ** 0.25 * np.exp(0.25j * theta)


def euler_bernoulli_green(
    omega: ArrayLike, separation: ArrayLike, bending_stiffness: complex, mass_per_length: float,
    foundation: ArrayLike | None = None,
) -> NDArray[np.complex128]:
    """Receptance g(z) (m/N) of an infinite Euler-Bernoulli beam, shape (F, P).

    Parameters
    ----------
    omega : (F,) angular frequency, rad/s.
    separation : (P,) z - z' in m.
    bending_stiffness : EI, complex with the loss factor, N m^2.
    mass_per_length : m = rho A, kg/m.
    foundation : optional (F,) per-length dynamic stiffness Z (N/m^2); 0 if None.
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    stiffness = np.zeros(w.shape, dtype=complex) if foundation is None else np.asarray(foundation, dtype=complex)
    k = bending_wavenumber((mass_per_length * w**2 - stiffness) / bending_stiffness)
    return _green_of_wavenumber(k, separation, bending_stiffness)


def _green_of_wavenumber(k: NDArray, separation: ArrayLike, bending_stiffness: complex) -> NDArray[np.complex128]:
    """-(i exp(-ik|z|) + exp(-k|z|)) / (4 EI k^3) for k (F,) and separations (P,): shape (F, P)."""
    z = np.abs(np.atleast_1d(np.asarray(separation, dtype=float)))[None, :]
    k = k[:, None]
    return -(1j * np.exp(-1j * k * z) + np.exp(-k * z)) / (4.0 * bending_stiffness * k**3)


def _green_matrix_of_wavenumber(k: NDArray, separation: ArrayLike, bending_stiffness: complex) -> NDArray:
    """The 2 x 2 Green's function matrix of q = (u, u') per unit (F, M), shape (F, P, 2, 2) (module docstring)."""
    z = np.atleast_1d(np.asarray(separation, dtype=float))[None, :]
    sign = np.where(z < 0.0, -1.0, 1.0)
    k = k[:, None]
    propagating, near = np.exp(-1j * k * np.abs(z)), np.exp(-k * np.abs(z))
    scale = 1.0 / (4.0 * bending_stiffness * k)
    out = np.empty((k.shape[0], z.shape[1], 2, 2), dtype=complex)
    out[..., 0, 0] = -(1j * propagating + near) * scale / k**2
    out[..., 1, 0] = -sign * (propagating - near) * scale / k
    out[..., 0, 1] = -out[..., 1, 0]
    out[..., 1, 1] = (-1j * propagating + near) * scale
    return out


def euler_bernoulli_waves(k: ArrayLike, bending_stiffness: complex) -> WaveguideModes:
    """Waves of the Euler-Bernoulli beam for wavenumbers k (F,), arg k in (-pi/2, 0] (module docstring).

    q = (u, u'), generalised forces (F, M); exponents in 1/m, amplitudes in 1/N (force) and
    1/(N m) (moment) per unit wave shape (1, lambda).
    """
    k = np.atleast_1d(np.asarray(k, dtype=complex))
    exponents_right = np.stack([-1j * k, -k], axis=-1)  # (F, 2)
    exponents_left = -exponents_right
    force = np.stack([1j * np.ones_like(k), np.ones_like(k)], axis=-1) / (4.0 * bending_stiffness * k[:, None] ** 3)
    moment = np.stack([-np.ones_like(k), np.ones_like(k)], axis=-1) / (4.0 * bending_stiffness * k[:, None] ** 2)
    amplitudes_right = np.stack([force, moment], axis=-1)  # (F, wave, generalised force)
    amplitudes_left = np.stack([-force, moment], axis=-1)

    def shapes(exponents: NDArray) -> NDArray:
        return np.stack([np.ones_like(exponents), exponents], axis=-2)  # (F, q, wave): columns (1, lambda)

    return WaveguideModes(
        exponents_right, shapes(exponents_right), amplitudes_right,
        exponents_left, shapes(exponents_left), amplitudes_left,
    )


class EulerBernoulliRail(RailModel):
    """Vertical bending of one Euler-Bernoulli beam, q = (u, u'), with closed-form waves and Green's function.

    The closed-form :meth:`free_waves` make every solver work (wave scattering with free or
    periodic far field, Green's function superposition); there are no waveguide matrices, so the
    dispersion study is not available.

    Parameters (``rail.*``): ``E`` (Pa), ``density`` (kg/m^3), ``area`` (m^2), ``second_moment``
    (m^4), ``loss_factor`` (eta_r, applied to E). The Timoshenko keys ``G`` and
    ``shear_coefficient`` are accepted and ignored. Shear deformation and rotary inertia are
    neglected: for a UIC60-type rail (kappa = 0.4) the free-rail point receptance is within 0.1 dB
    of the Timoshenko rail below 300 Hz (0.8 dB at 1 kHz, 2.5-4 dB at 2-3 kHz); on a stiff
    track the missing shear deflection alone makes it 0.6-0.8 dB too stiff even quasi-statically.
    """

    name: ClassVar[str] = "euler_bernoulli"
    description: ClassVar[str] = "single Euler-Bernoulli beam, vertical, closed-form waves and Green's function"
    reference: ClassVar[str] = "classical beam Green's function; e.g. Thompson, Railway Noise and Vibration, ch. 3"
    dof_names: ClassVar[tuple[str, ...]] = ("u", "slope")
    parameter_names: ClassVar[tuple[str, ...]] = ("E", "density", "area", "second_moment", "loss_factor")
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ("G", "shear_coefficient")
    valid_frequency_range: ClassVar[tuple[float, float]] = (0.0, 500.0)

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        self.youngs = p.positive(params, "E", "rail", 1e9, 1e13, "Pa")
        self.density = p.positive(params, "density", "rail", 100.0, 30000.0, "kg/m^3")
        self.area = p.positive(params, "area", "rail", 1e-5, 1.0, "m^2")
        self.second_moment = p.positive(params, "second_moment", "rail", 1e-10, 1e-1, "m^4")
        self.loss_factor = p.fraction(params, "loss_factor", "rail")
        # e.g. G and shear_coefficient of a Timoshenko preset under rail.model=euler_bernoulli
        ignored = sorted(str(key) for key in params if key not in self.parameter_names and key != "model")
        if ignored:
            logger.info(
                "rail model %r ignores %s (it has no shear deformation or rotary inertia)",
                self.name, ", ".join(f"rail.{key}" for key in ignored),
            )

    def bending_stiffness(self) -> complex:
        """EI (1 + i eta_r), N m^2."""
        return self.youngs * self.second_moment * (1 + 1j * self.loss_factor)

    def mass_per_length(self) -> float:
        """rho A, kg/m."""
        return self.density * self.area

    def wavenumber(self, omega: NDArray, foundation: NDArray | None = None) -> NDArray[np.complex128]:
        """Bending wavenumber k (F,), arg k in (-pi/2, 0], of k^4 = (m omega^2 - Z) / EI (1/m)."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        bending_stiffness = self.bending_stiffness()
        k4 = self.mass_per_length() * w**2 / bending_stiffness
        if foundation is not None:
            foundation = np.asarray(foundation, dtype=complex)
            if foundation.ndim != 3 or foundation.shape[1:] != (1, 1):
                raise ValueError(f"foundation of shape {foundation.shape} does not fit ({w.size}, 1, 1)")
            k4 = k4 - np.broadcast_to(foundation[:, 0, 0], w.shape) / bending_stiffness
        return bending_wavenumber(k4)

    def free_waves(self, omega: NDArray) -> WaveguideModes:
        """Closed-form waves of the free rail: lambda = -+ik, -+k (module docstring)."""
        return euler_bernoulli_waves(self.wavenumber(omega), self.bending_stiffness())

    def green_function(self, omega: NDArray, foundation: NDArray | None = None) -> GreenFunction:
        """Closed-form Green's function; ``foundation`` (F, 1, 1) per-length stiffness at the port, N/m^2."""
        wavenumber = self.wavenumber(omega, foundation)  # (F,), once per frequency chunk
        bending_stiffness = self.bending_stiffness()

        def green(separation: ArrayLike, outputs: ArrayLike | None = None, inputs: ArrayLike | None = None) -> NDArray:
            c = np.eye(2) if outputs is None else np.asarray(outputs)
            b = np.eye(2) if inputs is None else np.asarray(inputs)
            if c.shape[0] != 2 or b.shape[0] != 2:
                raise ValueError(f"outputs {c.shape} and inputs {b.shape} must have two rows (q = (u, u'))")
            if not c[1].any() and not b[1].any():  # deflection per force only: the scalar closed form
                scalar = _green_of_wavenumber(wavenumber, separation, bending_stiffness)  # (F, P)
                return scalar[:, :, None, None] * (c[0][:, None] * b[0][None, :])[None, None]
            matrix = _green_matrix_of_wavenumber(wavenumber, separation, bending_stiffness)
            return np.einsum("ia,fpij,jb->fpab", c, matrix, b)

        return green

    def excitation(self) -> NDArray:
        return np.array([1.0, 0.0])

    def outputs(self) -> tuple[Output, ...]:
        return (Output("receptance", np.array([1.0, 0.0]), "vertical point receptance of the rail"),)

    def support_ports(self) -> tuple[SupportPort, ...]:
        return (SupportPort("vertical", np.array([1.0, 0.0])),)
