"""Rail on discrete supports by wave scattering: O(N) work per frequency (thesis ch. 2.5, 4.5).

The physical model is that of :class:`~railfw.solvers.discrete.DiscreteGreenSolver`: an infinite
uniform rail whose support n at z_n pushes on it with the port force -Z_n y_n, y_n = B^T q(z_n)
(eq. 2.36, 4.14-4.15). Instead of superposing Green's functions in one dense system
(eq. 2.42-2.43, 4.16-4.18) the supports are treated as point scatterers of the rail's free waves;
no symmetry is needed (the folding of eq. 2.41-2.47 has no counterpart here).

Free waves
----------
Between supports the rail is free: q(z) is a sum of n right-going waves (exponents lambda_R,
Re < 0, shapes Phi_R) and n left-going waves (lambda_L, Phi_L) of the waveguide (eq. 2.14-2.17).
In every span the right-going amplitudes are referenced at the span's left end and the left-going
ones at its right end, so every propagation factor exp(lambda_R L), exp(-lambda_L L) has modulus
<= 1: growing exponentials are never formed.

Point scatterer
---------------
An applied generalised force s at z_s makes q' jump by -D^-1 s (eq. 2.25, 2.27a). Projected on
the waves (the residues of eq. 2.31) the amplitudes leaving z_s are

    a_out^R = a_in^R - P_R s,        a_out^L = a_in^L + P_L s,

with P_R, P_L the modal amplitudes per unit generalised force of
:func:`~railfw.kernels.waveguide.waveguide_modes`. The excitation applies s = f (eq. 2.27b), a
support s = -B Z y with y = B^T q(z_s). With u = P B (wave amplitude per port force) and
v = B^T Phi (port displacement per wave amplitude) everything below is in p x p or n x n blocks.

Sweeps
------
Seen from the excitation, each half of the track is swept from its outer end inwards. Call the
waves travelling towards the excitation *forward* (right-going on the left half) and the others
*backward*; rho maps backward to forward amplitudes at one point (the reflection of everything
further out). At a support, with w = v_b + v_f rho (port displacement per backward amplitude) and
the signed gains g_f = (u_R, -u_L), g_b = (-u_L, u_R) for the (left, right) half,

    y = (I - w g_b Z)^-1 w a_b,           rho <- rho + (g_f + rho g_b) Z (I - w g_b Z)^-1 w,

and across a span of length L, rho <- E_f rho E_b with the decaying factors E = diag exp(...).
(On the left half g_b = -u_L, so y = (I + w u_L Z)^-1 w a_L.)
Both halves are swept together, stacked on a leading "side" axis. At z = 0 the excitation gives
(I - rho sigma) a^R = (rho P_L - P_R) f, a^L = sigma a^R + P_L f (rho, sigma: left and right
half), and the stored sweep quantities give, outwards, every port displacement and the wave
amplitudes of every span, from which the field follows anywhere. Each support costs a p x p
solve and a few n x n products: O(N (n^3 + p^3)) per frequency against O((N p)^3) for the dense
solve. This is the Riccati (Redheffer star-product) form of the transfer-matrix method, stable for
any N because only the bounded reflection matrices are propagated.

Far field
---------
``far_field="free"``: no waves come in from beyond the outermost supports -- exactly the finite
layout of the Green's function superposition. ``far_field="periodic"``: the layout continues
beyond each end with infinitely many supports at the outer spacing carrying the outermost
support's values (no truncation). The reflection matrix of such a semi-infinite periodic track is
the fixed point of the one-cell recursion, found by doubling the cell's scattering matrix (star
product with itself: 2, 4, 8, ... cells) until the transmission through the chain has died out,
which damping guarantees.

Arrays inside this module keep the frequency axis last, (..., F), so that the many tiny matrix
products vectorise over frequency; the public interface uses (F, ...) as elsewhere in railfw.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ModelDomainError
from railfw.interfaces import RailModel, SupportValues
from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["WaveScatteringSolver", "RailWaves", "rail_waves"]

FarField = Literal["free", "periodic"]


# --------------------------------------------------------------------------------------------
# stacked small-matrix algebra, frequency axis last
# --------------------------------------------------------------------------------------------


def _mm(a: NDArray, b: NDArray) -> NDArray:
    """Stacked product a @ b of (..., i, k, F) and (..., k, j, F) arrays -> (..., i, j, F)."""
    out = a[..., :, 0, None, :] * b[..., None, 0, :, :]
    for k in range(1, a.shape[-2]):
        out += a[..., :, k, None, :] * b[..., None, k, :, :]
    return out


def _mv(a: NDArray, x: NDArray) -> NDArray:
    """Stacked product a @ x of (..., i, k, F) and (..., k, F) arrays -> (..., i, F)."""
    out = a[..., :, 0, :] * x[..., None, 0, :]
    for k in range(1, a.shape[-2]):
        out += a[..., :, k, :] * x[..., None, k, :]
    return out


def _identity(size: int) -> NDArray:
    """Identity (size, size, 1), broadcasting over leading axes and frequency."""
    return np.eye(size)[:, :, None]


def _solve(m: NDArray, rhs: NDArray) -> NDArray:
    """Solve m x = rhs for stacked (..., p, p, F) m and (..., p, k, F) rhs.

    p = 1 and p = 2 use closed forms (Cramer's rule is forward stable for 2 x 2); larger p go
    through LAPACK.
    """
    size = m.shape[-2]
    if size == 1:
        return rhs / m[..., :1, :1, :]
    if size == 2:
        det = m[..., 0, 0, :] * m[..., 1, 1, :] - m[..., 0, 1, :] * m[..., 1, 0, :]
        first = (m[..., 1, 1, None, :] * rhs[..., 0, :, :] - m[..., 0, 1, None, :] * rhs[..., 1, :, :])
        second = (m[..., 0, 0, None, :] * rhs[..., 1, :, :] - m[..., 1, 0, None, :] * rhs[..., 0, :, :])
        return np.stack([first, second], axis=-3) / det[..., None, None, :]
    x = np.linalg.solve(np.moveaxis(m, -1, -3), np.moveaxis(rhs, -1, -3))
    return np.moveaxis(x, -3, -1)


# --------------------------------------------------------------------------------------------
# waves of the free rail
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RailWaves:
    """Waves of the free rail at F frequencies, projected on ports, excitation and outputs.

    Frequency axis last; n waves per direction, p ports, o outputs.

    Attributes
    ----------
    exponents_right, exponents_left : (n, F) lambda_R (Re < 0) and lambda_L (Re > 0), 1/m.
    port_right, port_left : (n, p, F) u = P B, wave amplitude per unit applied port force (1/N).
    shape_right, shape_left : (p, n, F) v = B^T Phi, port displacement per unit amplitude (m).
    source_right, source_left : (n, F) P f, wave amplitudes per unit excitation (1/N).
    output_right, output_left : (o, n, F) C^T Phi, observables per unit wave amplitude (m).
    """

    exponents_right: NDArray
    exponents_left: NDArray
    port_right: NDArray
    port_left: NDArray
    shape_right: NDArray
    shape_left: NDArray
    source_right: NDArray
    source_left: NDArray
    output_right: NDArray
    output_left: NDArray

    @property
    def size(self) -> int:
        """Number of waves per direction n (= generalised coordinates)."""
        return self.exponents_right.shape[0]

    @property
    def ports(self) -> int:
        """Number of support ports p."""
        return self.port_right.shape[1]

    def propagation(self, lengths: NDArray) -> NDArray:
        """Decaying factors over ``lengths`` L >= 0 (m): (2, len(L), n, F), [exp(lambda_R L), exp(-lambda_L L)]."""
        lengths = np.asarray(lengths, dtype=float)[:, None, None]
        return np.stack([np.exp(self.exponents_right[None] * lengths), np.exp(-self.exponents_left[None] * lengths)])


def rail_waves(rail: RailModel, omega: NDArray, ports: NDArray, force: NDArray, outputs: NDArray) -> RailWaves:
    """Free-rail waves of :meth:`~railfw.interfaces.RailModel.free_waves`, projected (eq. 2.14-2.17, 2.31).

    Parameters
    ----------
    rail : rail model with waves (waveguide matrices, or its own closed-form free waves).
    omega : (F,) angular frequencies, rad/s.
    ports : (n, p) support-port vectors B.
    force : (n,) generalised force f of the unit excitation.
    outputs : (n, o) observables C.

    Raises :class:`~railfw.errors.ModelDomainError` for rails without waves.
    """
    try:
        modes = rail.free_waves(omega)
    except ModelDomainError as exc:
        raise ModelDomainError(
            f"the wave scattering solver needs the rail's free waves, which rail model {rail.name!r} does not "
            f"provide ({exc}); use DiscreteGreenSolver for this rail"
        ) from exc

    def last(array: NDArray) -> NDArray:
        return np.ascontiguousarray(np.moveaxis(array, 0, -1))

    return RailWaves(
        exponents_right=last(modes.exponents_right),
        exponents_left=last(modes.exponents_left),
        port_right=last(modes.amplitudes_right @ ports),
        port_left=last(modes.amplitudes_left @ ports),
        shape_right=last(ports.T @ modes.shapes_right),
        shape_left=last(ports.T @ modes.shapes_left),
        source_right=last(modes.amplitudes_right @ force),
        source_left=last(modes.amplitudes_left @ force),
        output_right=last(outputs.T @ modes.shapes_right),
        output_left=last(outputs.T @ modes.shapes_left),
    )


@dataclass(frozen=True)
class _SweepWaves:
    """The waves as the two sweeps see them, stacked on a side axis (0: left half, 1: right half).

    *Forward* waves travel towards the excitation (right-going on the left half, left-going on
    the right half), *backward* waves away from it. ``gain_*`` (2, n, p, F): change of the
    leaving amplitudes per unit port force Z y taken up by a support (g_f = (u_R, -u_L),
    g_b = (-u_L, u_R)); ``shape_*`` (2, p, n, F): port displacement per amplitude.
    """

    gain_forward: NDArray
    gain_backward: NDArray
    shape_forward: NDArray
    shape_backward: NDArray

    @classmethod
    def of(cls, waves: RailWaves) -> _SweepWaves:
        return cls(
            gain_forward=np.stack([waves.port_right, -waves.port_left]),
            gain_backward=np.stack([-waves.port_left, waves.port_right]),
            shape_forward=np.stack([waves.shape_right, waves.shape_left]),
            shape_backward=np.stack([waves.shape_left, waves.shape_right]),
        )


def _forward_backward(factors: NDArray, gaps: NDArray) -> tuple[NDArray, NDArray]:
    """Propagation of forward and backward waves on both sides, each (2, n, F).

    ``factors`` (2, U, n, F) from :meth:`RailWaves.propagation`; ``gaps`` (2,) span index per side.
    Forward is right-going on side 0 and left-going on side 1, backward the opposite.
    """
    return factors[[0, 1], gaps], factors[[1, 0], gaps]


# --------------------------------------------------------------------------------------------
# one support crossed by the sweeps
# --------------------------------------------------------------------------------------------


def _cross(sweep: _SweepWaves, stiffness: NDArray, rho: NDArray) -> tuple[NDArray, NDArray]:
    """Pass a support of port stiffness ``stiffness`` (2, p, p, F), N/m, with ``rho`` (2, n, n, F) outside it.

    Returns Y = (I - w g_b Z)^-1 w (2, p, n, F), the port displacement per incident backward
    amplitude (m), and rho on the support's inner side, rho + (g_f + rho g_b) Z Y, where
    w = v_b + v_f rho.
    """
    w = sweep.shape_backward + _mm(sweep.shape_forward, rho)
    system = _identity(stiffness.shape[-2]) - _mm(w, _mm(sweep.gain_backward, stiffness))
    displacement = _solve(system, w)
    rho_inner = rho + _mm(sweep.gain_forward + _mm(rho, sweep.gain_backward), _mm(stiffness, displacement))
    return displacement, rho_inner


# --------------------------------------------------------------------------------------------
# periodic far field: scattering matrices and star products
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Scattering:
    """Scattering matrix of a rail section, oriented from its outer end towards the excitation.

    Blocks (2, n, n, F) map incident to leaving wave amplitudes: ``forward`` (forward in at the
    outer end -> forward out at the inner end), ``reflect_inner`` (backward in at the inner end
    -> forward out there), ``reflect_outer`` (forward in at the outer end -> backward out there),
    ``backward`` (backward in at the inner end -> backward out at the outer end).
    """

    forward: NDArray
    reflect_inner: NDArray
    reflect_outer: NDArray
    backward: NDArray

    def star(self, inner: _Scattering) -> _Scattering:
        """Redheffer star product: this section on the outside, ``inner`` next to it inwards."""
        eye = _identity(self.forward.shape[-2])
        into_inner = _solve(eye - _mm(self.reflect_inner, inner.reflect_outer), self.forward)
        into_outer = _solve(eye - _mm(inner.reflect_outer, self.reflect_inner), inner.backward)
        return _Scattering(
            forward=_mm(inner.forward, into_inner),
            reflect_inner=inner.reflect_inner + _mm(inner.forward, _mm(self.reflect_inner, into_outer)),
            reflect_outer=self.reflect_outer + _mm(self.backward, _mm(inner.reflect_outer, into_inner)),
            backward=_mm(self.backward, into_outer),
        )

    def transmission(self) -> NDArray:
        """(2, F): product of the Frobenius norms of the two transmission blocks."""
        forward = np.sqrt((np.abs(self.forward) ** 2).sum(axis=(-3, -2)))
        backward = np.sqrt((np.abs(self.backward) ** 2).sum(axis=(-3, -2)))
        return forward * backward


def _support_scattering(sweep: _SweepWaves, stiffness: NDArray) -> _Scattering:
    """Scattering matrix of one support, Z (2, p, p, F) in N/m.

    With waves incident from both sides the port displacement is y = (I + H0 Z)^-1 v_inc, where
    H0 = -v_b g_b = B^T g(0) B is the free rail's port receptance (eq. 2.43 with one support);
    the support takes up the force T v_inc, T = Z (I + H0 Z)^-1 = (I + Z H0)^-1 Z.
    """
    eye = _identity(sweep.gain_forward.shape[-3])
    receptance = -_mm(sweep.shape_backward, sweep.gain_backward)
    t = _solve(_identity(stiffness.shape[-2]) + _mm(stiffness, receptance), stiffness)
    t_forward = _mm(t, sweep.shape_forward)
    t_backward = _mm(t, sweep.shape_backward)
    return _Scattering(
        forward=eye + _mm(sweep.gain_forward, t_forward),
        reflect_inner=_mm(sweep.gain_forward, t_backward),
        reflect_outer=_mm(sweep.gain_backward, t_forward),
        backward=eye + _mm(sweep.gain_backward, t_backward),
    )


def _span_scattering(waves: RailWaves, lengths: tuple[float, float]) -> _Scattering:
    """Scattering matrix of free-rail spans of ``lengths`` (m) on the two sides (pure propagation)."""
    factors = waves.propagation(np.asarray(lengths))  # (2, 2 lengths, n, F)
    forward, backward = _forward_backward(factors, np.array([0, 1]))
    eye = _identity(waves.size)
    zero = np.zeros((2, waves.size, waves.size, forward.shape[-1]), dtype=complex)
    return _Scattering(eye * forward[:, None], zero, zero, eye * backward[:, None])


def _periodic_reflection(
    waves: RailWaves, stiffness: NDArray, spacings: tuple[float, float], tolerance: float, max_doublings: int
) -> NDArray:
    """Reflection rho (2, n, n, F) seen outwards from the outermost support of each side.

    Beyond it the track repeats that support (Z ``stiffness`` (2, p, p, F), N/m) every
    ``spacings`` m for ever: rho is the fixed point of the one-cell recursion, the inner
    reflection of 2^m cells (support, then span inwards) once their transmission has died out.
    """
    sweep = _SweepWaves.of(waves)
    chain = _support_scattering(sweep, stiffness).star(_span_scattering(waves, spacings))
    for _ in range(max_doublings):
        if np.max(chain.transmission()) <= tolerance:
            return chain.reflect_inner
        chain = chain.star(chain)
    if np.max(chain.transmission()) <= tolerance:
        return chain.reflect_inner
    raise ModelDomainError(
        f"periodic far field did not converge within 2^{max_doublings} cells (transmission "
        f"{np.max(chain.transmission()):.3g} > tolerance {tolerance:g}): waves that propagate without decay need "
        "damping (loss factors > 0) for a semi-infinite periodic track; use far_field='free'"
    )


# --------------------------------------------------------------------------------------------
# layout: supports in order, the excitation node, far-field images, the sweep schedule
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Chain:
    """The supports the sweeps pass, ascending in z, and the excitation node at z = 0.

    ``z`` (K,): chain support positions, m; ``support`` (K,): index of the problem's support
    whose values each carries (far-field images repeat the outermost one); ``real`` (K,) bool:
    a support of the problem rather than an image; ``split``: number of chain supports with
    z <= 0 (the left half). ``nodes`` (K + 1,): z with 0 inserted at ``split``; ``gap`` (K,):
    index into ``lengths`` of the span between node k and node k + 1 (distinct lengths once);
    the last entry of ``lengths`` is 0.
    """

    z: NDArray
    support: NDArray[np.intp]
    real: NDArray[np.bool_]
    split: int
    nodes: NDArray
    lengths: NDArray
    gap: NDArray[np.intp]

    @classmethod
    def build(cls, positions: NDArray, cover: tuple[float, float], far_field: FarField, spacing: float) -> _Chain:
        """Chain for support ``positions`` (N,), m; a periodic far field adds images covering ``cover``."""
        order = np.argsort(positions, kind="stable")
        z, support, real = positions[order], order, np.ones(positions.size, dtype=bool)
        if far_field == "periodic":
            z, support, real = _with_images(z, order, cover, spacing)
        split = int(np.searchsorted(z, 0.0, side="right"))
        nodes = np.concatenate([z[:split], [0.0], z[split:]])
        lengths, gap = np.unique(np.diff(nodes), return_inverse=True)
        return cls(z, support, real, split, nodes, np.append(lengths, 0.0), gap.astype(np.intp))

    def outer_spacings(self) -> tuple[float, float]:
        """Spacing of the outermost two supports at the left and at the right end, m."""
        return float(self.z[1] - self.z[0]), float(self.z[-1] - self.z[-2])

    def schedule(self) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Chain support and span index of each sweep step, each (S, 2), outermost step first.

        Side 0 passes supports 0 .. split-1, side 1 supports K-1 .. split; the shorter side is
        padded at its outer end with -1 (no support) over a span of length 0, which changes nothing.
        """
        left = np.arange(self.split)
        right = np.arange(self.z.size - 1, self.split - 1, -1)
        steps = max(left.size, right.size)
        chain = np.full((steps, 2), -1, dtype=np.intp)
        chain[steps - left.size :, 0] = left
        chain[steps - right.size :, 1] = right
        gap = np.where(chain >= 0, self.gap[np.clip(chain, 0, None)], self.lengths.size - 1)
        return chain, gap


def _with_images(
    z: NDArray, order: NDArray, cover: tuple[float, float], spacing: float
) -> tuple[NDArray, NDArray, NDArray]:
    """Add far-field images at the outer spacings (at least one per end) until ``cover`` lies inside."""
    if z.size == 0:
        raise ModelDomainError("a periodic far field needs at least one support")
    left = float(z[1] - z[0]) if z.size > 1 else float(spacing)
    right = float(z[-1] - z[-2]) if z.size > 1 else float(spacing)
    if not (left > 0 and right > 0):
        raise ModelDomainError(f"periodic far field: outer support spacings {left:g} m, {right:g} m must be positive")
    count_left = int(np.ceil(max(z[0] - cover[0], 0.0) / left)) + 1
    count_right = int(np.ceil(max(cover[1] - z[-1], 0.0) / right)) + 1
    images_left = z[0] - left * np.arange(count_left, 0, -1)
    images_right = z[-1] + right * np.arange(1, count_right + 1)
    z_all = np.concatenate([images_left, z, images_right])
    support = np.concatenate([np.full(count_left, order[0]), order, np.full(count_right, order[-1])])
    real = np.concatenate([np.zeros(count_left, bool), np.ones(z.size, bool), np.zeros(count_right, bool)])
    return z_all, support, real


def _distinct_stiffness(omega: NDArray, problem: TrackProblem) -> tuple[NDArray, NDArray[np.intp]]:
    """Port dynamic stiffness of the distinct supports, (U + 1, p, p, F) N/m, and each support's index.

    Supports are independent (SupportLaw contract), so identical values give identical Z; the
    support law is evaluated once per distinct set of values. Entry U is zero (no support).
    """
    values, names = problem.values, [field.name for field in fields(SupportValues)]
    columns = [np.broadcast_to(np.asarray(getattr(values, name), dtype=float), (values.count,)) for name in names]
    distinct, index = np.unique(np.stack(columns, axis=1), axis=0, return_inverse=True)
    unique_values = SupportValues(**{name: np.array(col) for name, col in zip(names, distinct.T, strict=True)})
    stiffness = problem.support_law.dynamic_stiffness(omega, unique_values, problem.rail.support_ports())
    stiffness = np.moveaxis(stiffness, 0, -1)  # (U, p, p, F)
    zero = np.zeros((1, *stiffness.shape[1:]), dtype=complex)
    return np.ascontiguousarray(np.concatenate([stiffness, zero])), index.reshape(-1).astype(np.intp)


# --------------------------------------------------------------------------------------------
# the solver
# --------------------------------------------------------------------------------------------


class _NodeAmplitudes:
    """Wave amplitudes leaving selected nodes of the chain, (n, F) each, addressed by node index.

    Only the nodes next to an evaluation point are kept, so the memory does not grow with N.
    """

    def __init__(self, wanted: NDArray[np.intp], num_nodes: int, shape: tuple[int, int]) -> None:
        wanted = np.unique(wanted[(wanted >= 0) & (wanted < num_nodes)])
        self.slot = np.full(num_nodes, -1, dtype=np.intp)
        self.slot[wanted] = np.arange(wanted.size)
        self.values = np.zeros((wanted.size, *shape), dtype=complex)

    def wants(self, node: int) -> bool:
        """Whether ``node``'s amplitudes are kept."""
        return bool(self.slot[node] >= 0)

    def __setitem__(self, node: int, value: NDArray) -> None:
        if self.slot[node] >= 0:
            self.values[self.slot[node]] = value

    def __getitem__(self, nodes: NDArray[np.intp]) -> NDArray:
        return self.values[self.slot[nodes]]


@dataclass(frozen=True)
class _Probes:
    """Evaluation points ``at`` (P,), m, and the chain nodes bounding each.

    ``left`` (P,): the node at or left of each point (-1: none); ``right``: the node right of it
    (K + 1: none), for K chain supports (K + 1 nodes).
    """

    at: NDArray
    left: NDArray[np.intp]
    right: NDArray[np.intp]

    @classmethod
    def locate(cls, nodes: NDArray, at: NDArray) -> _Probes:
        left = np.searchsorted(nodes, at, side="right") - 1
        return cls(at, left, left + 1)


class WaveScatteringSolver(TrackSolver):
    """Discretely supported rail by wave scattering, O(N) per frequency; drop-in for DiscreteGreenSolver.

    Parameters
    ----------
    far_field : "free" -- the rail is free beyond the outermost supports (the same finite layout
        as the Green's function superposition, same results); "periodic" -- the layout continues
        beyond each end with infinitely many supports at the outer spacing carrying the outermost
        support's values (truncation-free; needs damping).
    tolerance : periodic far field: doubling stops when the product of the norms of the chain's
        two transmission matrices is below this at every frequency.
    max_doublings : at most 2^max_doublings far-field cells, then ModelDomainError.

    The rail must provide waveguide matrices (:meth:`~railfw.interfaces.RailModel.matrices`);
    other rails raise :class:`~railfw.errors.ModelDomainError` (use DiscreteGreenSolver). With a
    periodic far field, ``port_displacement`` covers the problem's supports only.
    """

    def __init__(self, far_field: FarField = "free", tolerance: float = 1e-14, max_doublings: int = 64) -> None:
        if far_field not in ("free", "periodic"):
            raise ValueError(f"far_field={far_field!r}: expected 'free' or 'periodic'")
        self.far_field = far_field
        self.tolerance = tolerance
        self.max_doublings = max_doublings

    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        positions = np.atleast_1d(np.asarray(positions, dtype=float))
        rail = problem.rail
        force = np.asarray(rail.excitation(), dtype=float)
        waves = rail_waves(rail, omega, problem.port_matrix(), force, problem.output_matrix())
        stiffness, index = _distinct_stiffness(omega, problem)
        z = np.atleast_1d(np.asarray(problem.positions, dtype=float))
        cover = (min(0.0, float(positions.min(initial=0.0))), max(0.0, float(positions.max(initial=0.0))))
        chain = _Chain.build(z, cover, self.far_field, problem.spacing)
        distinct = np.append(index[chain.support], stiffness.shape[0] - 1)  # chain support -> Z row; -1: none

        point, transfer = _Probes.locate(chain.nodes, np.zeros(1)), _Probes.locate(chain.nodes, positions)
        right, left, port = self._field(waves, chain, stiffness, distinct, (point, transfer))
        point_values = _evaluate(waves.output_right, waves.output_left, waves, chain.nodes, right, left, point)
        first_right, first_left = waves.output_right[:1], waves.output_left[:1]
        transfer_values = _evaluate(first_right, first_left, waves, chain.nodes, right, left, transfer)
        port_displacement = np.empty((z.size, waves.ports, omega.size), dtype=complex)
        port_displacement[chain.support[chain.real]] = port[chain.real]
        return TrackResponse(point_values[:, 0], transfer_values[..., 0], np.moveaxis(port_displacement, -1, 0))

    def _outer_reflection(
        self, waves: RailWaves, chain: _Chain, stiffness: NDArray, distinct: NDArray[np.intp]
    ) -> NDArray:
        """rho (2, n, n, F) outside the outermost chain support of each side: zero for a free rail."""
        if self.far_field == "free":
            return np.zeros((2, waves.size, waves.size, waves.exponents_right.shape[-1]), dtype=complex)
        outermost = stiffness[distinct[[0, chain.z.size - 1]]]
        return _periodic_reflection(waves, outermost, chain.outer_spacings(), self.tolerance, self.max_doublings)

    def _field(
        self,
        waves: RailWaves,
        chain: _Chain,
        stiffness: NDArray,
        distinct: NDArray[np.intp],
        probes: tuple[_Probes, ...],
    ) -> tuple[_NodeAmplitudes, _NodeAmplitudes, NDArray]:
        """Sweep both halves inwards, solve at the excitation, back-substitute outwards.

        ``stiffness`` (U + 1, p, p, F): the distinct supports' Z, N/m; ``distinct`` (K + 1,): row of
        each chain support (last entry: the zero row). Returns the right- and left-going amplitudes
        leaving the nodes the ``probes`` need, and the port displacements (K, p, F), m/N.
        """
        num_nodes, shape = chain.nodes.size, waves.exponents_right.shape
        right = _NodeAmplitudes(np.concatenate([p.left for p in probes]), num_nodes, shape)
        left = _NodeAmplitudes(np.concatenate([p.right for p in probes]), num_nodes, shape)
        outgoing = ((left, right), (right, left))  # per side: (backward, forward) amplitudes
        sweep = _SweepWaves.of(waves)
        factors = waves.propagation(chain.lengths)
        steps, gaps = chain.schedule()

        rho = self._outer_reflection(waves, chain, stiffness, distinct)
        records: list[_Record] = []
        for step, gap in zip(steps, gaps, strict=True):
            keep = any(k >= 0 and outgoing[side][1].wants(k + side) for side, k in enumerate(step))
            outside, rows = rho, distinct[step]
            displacement, rho = _cross(sweep, stiffness[rows], rho)
            records.append(_Record(step, gap, rows, displacement, outside if keep else None))
            forward, backward = _forward_backward(factors, gap)
            rho = forward[:, :, None, :] * rho * backward[:, None, :, :]

        right[chain.split], left[chain.split] = at_force = _excitation(waves, rho)
        port = np.empty((chain.z.size, waves.ports, shape[-1]), dtype=complex)
        leaving = np.stack(at_force[::-1])  # backward amplitudes leaving the excitation: (left-, right-going)
        for record in reversed(records):
            incident = _forward_backward(factors, record.gap)[1] * leaving
            displacement = _mv(record.displacement, incident)
            force = _mv(stiffness[record.rows], displacement)
            leaving = incident + _mv(sweep.gain_backward, force)
            for side, support in enumerate(record.step):
                if support < 0:
                    continue
                port[support] = displacement[side]
                backward, forward = outgoing[side]
                node = support + side  # side 0: support k is node k; side 1: node k + 1
                backward[node] = leaving[side]
                if forward.wants(node):
                    gain = _mv(sweep.gain_forward[side], force[side])
                    forward[node] = _mv(record.reflection[side], leaving[side]) + gain
        return right, left, port


@dataclass(frozen=True)
class _Record:
    """One sweep step kept for the back-substitution (both sides stacked).

    ``step``, ``gap``, ``rows`` (2,): chain support (-1: none), span index and row of the support's
    Z per side; ``displacement`` (2, p, n, F): Y of :func:`_cross`, m; ``reflection``
    (2, n, n, F): rho outside the support, kept only where a probe needs the forward amplitudes.
    """

    step: NDArray[np.intp]
    gap: NDArray[np.intp]
    rows: NDArray[np.intp]
    displacement: NDArray
    reflection: NDArray | None


def _excitation(waves: RailWaves, rho: NDArray) -> tuple[NDArray, NDArray]:
    """Amplitudes (n, F) leaving the excitation at z = 0, right-going and left-going.

    With rho[0] (left half) and rho[1] (right half) seen from z = 0, a_R = rho_l a_L - P_R f and
    a_L = rho_r a_R + P_L f, so (I - rho_l rho_r) a_R = (rho_l P_L - P_R) f.
    """
    system = _identity(waves.size) - _mm(rho[0], rho[1])
    rhs = _mv(rho[0], waves.source_left) - waves.source_right
    right = _solve(system, rhs[:, None, :])[:, 0]
    return right, _mv(rho[1], right) + waves.source_left


def _evaluate(
    out_right: NDArray,
    out_left: NDArray,
    waves: RailWaves,
    nodes: NDArray,
    right: _NodeAmplitudes,
    left: _NodeAmplitudes,
    probes: _Probes,
) -> NDArray:
    """Observables at the probe positions: shape (F, P, o).

    Between nodes i and i + 1 the field is C^T Phi_R exp(lambda_R (x - z_i)) a_R,i +
    C^T Phi_L exp(lambda_L (x - z_i+1)) a_L,i+1; outside the chain no waves come in.
    ``out_right``, ``out_left`` (o, n, F): C^T Phi of the observables.
    """
    last = nodes.size - 1
    has_left, has_right = probes.left >= 0, probes.right <= last
    node_left, node_right = np.clip(probes.left, 0, None), np.clip(probes.right, None, last)
    shift_right = np.where(has_left, probes.at - nodes[node_left], 0.0)[:, None, None]
    shift_left = np.where(has_right, probes.at - nodes[node_right], 0.0)[:, None, None]
    amp_right = right[node_left] * (has_left[:, None, None] * np.exp(waves.exponents_right[None] * shift_right))
    amp_left = left[node_right] * (has_right[:, None, None] * np.exp(waves.exponents_left[None] * shift_left))
    values = (out_right[None] * amp_right[:, None]).sum(axis=2) + (out_left[None] * amp_left[:, None]).sum(axis=2)
    return np.moveaxis(values, -1, 0)
