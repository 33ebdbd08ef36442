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

__all__ = ["EulerBernoulliRail", "bending_wavenumber", "euler_bernoulli_green"]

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


class EulerBernoulliRail(RailModel):
    """Vertical bending of one Euler-Bernoulli beam, q = (u,), with a closed-form Green's function.

    Parameters (``rail.*``): ``E`` (Pa), ``density`` (kg/m^3), ``area`` (m^2), ``second_moment``
    (m^4), ``loss_factor`` (eta_r, applied to E). The Timoshenko keys ``G`` and
    ``shear_coefficient`` are accepted and ignored. Shear deformation and rotary inertia are
    neglected: for a UIC60-type rail (kappa = 0.4) the free-rail point receptance is within 0.1 dB
    of the Timoshenko rail below 300 Hz (0.8 dB at 1 kHz, 2.5-4 dB at 2-3 kHz); on a stiff
    track the missing shear deflection alone makes it 0.6-0.8 dB too stiff even quasi-statically.
    """

    name: ClassVar[str] = "euler_bernoulli"
    description: ClassVar[str] = "single Euler-Bernoulli beam, vertical, closed-form Green's function"
    reference: ClassVar[str] = "classical beam Green's function; e.g. Thompson, Railway Noise and Vibration, ch. 3"
    dof_names: ClassVar[tuple[str, ...]] = ("u",)
    parameter_names: ClassVar[tuple[str, ...]] = ("E", "density", "area", "second_moment", "loss_factor")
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

    def green_function(self, omega: NDArray, foundation: NDArray | None = None) -> GreenFunction:
        """Closed-form Green's function; ``foundation`` (F, 1, 1) per-length stiffness at the port, N/m^2."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if foundation is None:
            stiffness = None
        else:
            foundation = np.asarray(foundation, dtype=complex)
            if foundation.ndim != 3 or foundation.shape[1:] != (1, 1):
                raise ValueError(f"foundation of shape {foundation.shape} does not fit ({w.size}, 1, 1)")
            stiffness = np.broadcast_to(foundation[:, 0, 0], w.shape)
        bending_stiffness = self.bending_stiffness()
        k4 = self.mass_per_length() * w**2 / bending_stiffness
        if stiffness is not None:
            k4 = k4 - stiffness / bending_stiffness
        wavenumber = bending_wavenumber(k4)  # (F,), once per frequency chunk

        def green(separation: ArrayLike, outputs: ArrayLike | None = None, inputs: ArrayLike | None = None) -> NDArray:
            c = np.ones((1, 1)) if outputs is None else np.asarray(outputs)
            b = np.ones((1, 1)) if inputs is None else np.asarray(inputs)
            if c.shape[0] != 1 or b.shape[0] != 1:
                raise ValueError(f"outputs {c.shape} and inputs {b.shape} must have one row (q = (u,))")
            scalar = _green_of_wavenumber(wavenumber, separation, bending_stiffness)  # (F, P)
            return scalar[:, :, None, None] * (c[0][:, None] * b[0][None, :])[None, None]

        return green

    def excitation(self) -> NDArray:
        return np.array([1.0])

    def outputs(self) -> tuple[Output, ...]:
        return (Output("receptance", np.array([1.0]), "vertical point receptance of the rail"),)

    def support_ports(self) -> tuple[SupportPort, ...]:
        return (SupportPort("vertical", np.array([1.0])),)
