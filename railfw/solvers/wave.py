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

Uniform periodic track
----------------------
With a periodic far field and identical, uniformly spaced supports the track is one infinite
periodic track whatever N. The chain then holds only the lattice points from the one at or left
of the leftmost evaluation point (or the excitation) to the one at or right of the rightmost,
plus one far-field image per end; the periodic far field is the rest. The port displacements of
the supports beyond the chain follow by marching one periodic cell outwards,
a_j = M a_j-1 with M = (I + g_b Z Y) E_b (every such support sees the far-field reflection
outside it), applied by doubling. Cost is independent of N but for filling the (F, N, p) port
displacements; equal to the full periodic sweep to round-off (tests).

Cost
----
The Python loop runs once per support pair (both halves stacked), each step a few stacked
small-matrix operations over all frequencies of the chunk: g_b Z and g_f Z are tabulated once
per distinct support (uniform tracks: one). Wave amplitudes that have decayed below 1e-250 of
their value at the excitation are set to zero, which keeps long tracks out of subnormal
arithmetic (about 100 times slower). The free rail's waves are remembered per process for the
same rail and frequencies (several layouts of one rail decompose each frequency once).

Arrays inside this module keep the frequency axis last, (..., F), so that the many tiny matrix
products vectorise over frequency; the public interface uses (F, ...) as elsewhere in railfw.
"""

from __future__ import annotations

import os
import pickle
from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from railfw.errors import ModelDomainError
from railfw.interfaces import RailModel, SupportValues
from railfw.solvers.base import TrackProblem, TrackResponse, TrackSolver

__all__ = ["WaveScatteringSolver", "RailWaves", "rail_waves", "clear_wave_cache"]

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


#: free-rail waves of recent solves in this process, newest last: key -> RailWaves (see _cached_waves)
_WAVES_CACHE: dict[bytes, RailWaves] = {}
#: at most this many bytes of cached waves per process
_WAVES_CACHE_BYTES = 128 * 2**20


def _cached_waves(rail: RailModel, omega: NDArray, ports: NDArray, force: NDArray, outputs: NDArray) -> RailWaves:
    """:func:`rail_waves`, remembered per process for the same rail and arrays.

    The free rail's waves do not depend on the supports or the excitation position, so studies
    that solve one rail for several layouts (``excitation_comparison``: mid-span, above a
    sleeper) pay the eigen-decompositions once per frequency chunk. The key is the pickled rail
    and the exact input arrays; rails that cannot be pickled are not cached.
    """
    try:
        key = pickle.dumps((rail, omega, ports, force, outputs), protocol=pickle.HIGHEST_PROTOCOL)
    except (pickle.PicklingError, TypeError, AttributeError):  # an unpicklable plugin rail: no caching
        return rail_waves(rail, omega, ports, force, outputs)
    waves = _WAVES_CACHE.pop(key, None)
    if waves is None:
        waves = rail_waves(rail, omega, ports, force, outputs)
    _WAVES_CACHE[key] = waves
    while len(_WAVES_CACHE) > 1 and sum(_nbytes(w) for w in _WAVES_CACHE.values()) > _WAVES_CACHE_BYTES:
        _WAVES_CACHE.pop(next(iter(_WAVES_CACHE)))
    return waves


def clear_wave_cache() -> int:
    """Forget the remembered free-rail waves of this process (benchmarks time cold solves); returns the pid."""
    _WAVES_CACHE.clear()
    return os.getpid()


def _nbytes(waves: RailWaves) -> int:
    return sum(np.asarray(getattr(waves, f.name)).nbytes for f in fields(waves))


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


def _cross(sweep: _SweepWaves, gains: tuple[NDArray, NDArray], rho: NDArray) -> tuple[NDArray, NDArray]:
    """Pass a support with ``rho`` (2, n, n, F) outside it.

    ``gains`` = (g_b Z, g_f Z), each (2, n, p, F): the support's port stiffness Z (N/m) times the
    signed gains. Returns Y = (I - w g_b Z)^-1 w (2, p, n, F), the port displacement per incident
    backward amplitude (m), and rho on the support's inner side, rho + (g_f Z + rho g_b Z) Y, where
    w = v_b + v_f rho.
    """
    backward, forward = gains
    w = sweep.shape_backward + _mm(sweep.shape_forward, rho)
    displacement = _solve(_identity(backward.shape[-2]) - _mm(w, backward), w)
    rho_inner = rho + _mm(forward + _mm(rho, backward), displacement)
    return displacement, rho_inner


def _gain_tables(sweep: _SweepWaves, stiffness: NDArray) -> tuple[NDArray, NDArray]:
    """g_b Z and g_f Z of every distinct support row on both sides, each (U + 1, 2, n, p, F)."""
    rows = stiffness[:, None]  # (U + 1, 1, p, p, F)
    return _mm(sweep.gain_backward[None], rows), _mm(sweep.gain_forward[None], rows)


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


def _distinct_values(values: SupportValues) -> tuple[SupportValues, NDArray[np.intp]]:
    """The distinct support values (U of them) and each support's index into them."""
    names = [field.name for field in fields(SupportValues)]
    columns = np.stack(
        [np.broadcast_to(np.asarray(getattr(values, name), dtype=float), (values.count,)) for name in names], axis=1
    )
    if columns.shape[0] and np.all(columns == columns[:1]):  # uniform track: skip the row sort
        distinct, index = columns[:1], np.zeros(columns.shape[0], dtype=np.intp)
    else:
        distinct, index = np.unique(columns, axis=0, return_inverse=True)
    unique_values = SupportValues(**{name: np.array(col) for name, col in zip(names, distinct.T, strict=True)})
    return unique_values, index.reshape(-1).astype(np.intp)


def _distinct_stiffness(omega: NDArray, problem: TrackProblem) -> tuple[NDArray, NDArray[np.intp]]:
    """Port dynamic stiffness of the distinct supports, (U + 1, p, p, F) N/m, and each support's index.

    Supports are independent (SupportLaw contract), so identical values give identical Z; the
    support law is evaluated once per distinct set of values. Entry U is zero (no support).
    """
    unique_values, index = _distinct_values(problem.values)
    stiffness = problem.support_law.dynamic_stiffness(omega, unique_values, problem.rail.support_ports())
    stiffness = np.moveaxis(stiffness, 0, -1)  # (U, p, p, F)
    zero = np.zeros((1, *stiffness.shape[1:]), dtype=complex)
    return np.ascontiguousarray(np.concatenate([stiffness, zero])), index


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

    def wants(self, nodes: NDArray[np.intp]) -> NDArray[np.bool_]:
        """Whether each of ``nodes`` (-1: none) is kept."""
        return (nodes >= 0) & (self.slot[np.clip(nodes, 0, None)] >= 0)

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


#: relative deviation from the mean spacing below which supports count as uniformly spaced
_LATTICE_TOLERANCE = 1e-10


@dataclass(frozen=True)
class _Lattice:
    """Uniform track with a periodic far field: the supports the chain needs, and all others' place.

    Every support has the same values and the supports lie on the lattice z_0 + j d. The chain
    holds the lattice points ``z`` (L,), m, from the one at or left of the leftmost evaluation
    point (or the excitation) to the one at or right of the rightmost; the periodic far field is
    the rest of the infinite track. ``offset`` (N,): each problem support's lattice index relative
    to z[0]. The chain adds one far-field image at each end (:func:`_with_images`), so chain
    support c sits at lattice offset c - 1.
    """

    z: NDArray
    offset: NDArray[np.intp]
    spacing: float

    @classmethod
    def of(cls, positions: NDArray, cover: tuple[float, float]) -> _Lattice | None:
        """The lattice of ``positions`` (N,), m, or None where they are not uniformly spaced."""
        if positions.size < 2:
            return None
        z = np.sort(positions)
        spacing = float(z[-1] - z[0]) / (z.size - 1)
        if not spacing > 0 or np.max(np.abs(np.diff(z) - spacing)) > _LATTICE_TOLERANCE * spacing:
            return None
        first = int(np.floor((cover[0] - z[0]) / spacing + _LATTICE_TOLERANCE))
        last = int(np.ceil((cover[1] - z[0]) / spacing - _LATTICE_TOLERANCE))
        index = np.rint((positions - z[0]) / spacing).astype(np.intp)
        return cls(z[0] + spacing * np.arange(first, last + 1), index - first, spacing)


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
    uniform_fast_path : periodic far field on a uniform track (identical support values, uniform
        spacing): the track is one infinite periodic track whatever N, so the chain holds only the
        supports spanning the evaluation points and the excitation, and the port displacements of
        the other supports follow by marching the periodic cell outwards; cost independent of N
        (but for filling the (F, N, p) port displacements). False: sweep every support (the same
        result to round-off).
    outer_ports : fast path only: march the port displacements of the supports beyond the
        chain (default; O(N F) work, the size of the output). False: those entries are NaN, and
        only the chain's supports (those within the span of the evaluation points and the
        excitation, e.g. the one nearest the excitation) are computed, at a cost independent of N.

    The rail must provide its free waves (:meth:`~railfw.interfaces.RailModel.free_waves`: from
    waveguide matrices, or in closed form); a rail with only its own Green's function raises
    :class:`~railfw.errors.ModelDomainError` (use DiscreteGreenSolver). With a
    periodic far field, ``port_displacement`` covers the problem's supports only.
    """

    def __init__(
        self,
        far_field: FarField = "free",
        tolerance: float = 1e-14,
        max_doublings: int = 64,
        uniform_fast_path: bool = True,
        outer_ports: bool = True,
    ) -> None:
        if far_field not in ("free", "periodic"):
            raise ValueError(f"far_field={far_field!r}: expected 'free' or 'periodic'")
        self.far_field = far_field
        self.tolerance = tolerance
        self.max_doublings = max_doublings
        self.uniform_fast_path = uniform_fast_path
        self.outer_ports = outer_ports

    def solve(self, omega: NDArray, problem: TrackProblem, positions: NDArray) -> TrackResponse:
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        positions = np.atleast_1d(np.asarray(positions, dtype=float))
        rail = problem.rail
        force = np.asarray(rail.excitation(), dtype=float)
        waves = _cached_waves(rail, omega, problem.port_matrix(), force, problem.output_matrix())
        stiffness, index = _distinct_stiffness(omega, problem)
        z = np.atleast_1d(np.asarray(problem.positions, dtype=float))
        cover = (min(0.0, float(positions.min(initial=0.0))), max(0.0, float(positions.max(initial=0.0))))
        lattice = self._lattice(z, index, cover)
        if lattice is None:
            chain = _Chain.build(z, cover, self.far_field, problem.spacing)
            distinct = np.append(index[chain.support], stiffness.shape[0] - 1)  # chain support -> Z row; -1: none
        else:
            chain = _Chain.build(lattice.z, cover, "periodic", lattice.spacing)
            distinct = np.append(np.zeros(chain.z.size, dtype=np.intp), stiffness.shape[0] - 1)

        sweep = _SweepWaves.of(waves)
        gains = _gain_tables(sweep, stiffness)
        rho = self._outer_reflection(waves, chain, stiffness, distinct)
        point, transfer = _Probes.locate(chain.nodes, np.zeros(1)), _Probes.locate(chain.nodes, positions)
        right, left, port, leaving = _field(waves, sweep, chain, gains, distinct, rho, (point, transfer))
        point_values = _evaluate(waves.output_right, waves.output_left, waves, chain.nodes, right, left, point)
        first_right, first_left = waves.output_right[:1], waves.output_left[:1]
        transfer_values = _evaluate(first_right, first_left, waves, chain.nodes, right, left, transfer)
        if lattice is None:
            port_displacement = np.empty((z.size, waves.ports, omega.size), dtype=complex)
            port_displacement[chain.support[chain.real]] = port[chain.real]
        else:
            row = (gains[0][0, [0, 1]], gains[1][0, [0, 1]])
            port_displacement = _lattice_ports(waves, sweep, row, rho, leaving, port, lattice, self.outer_ports)
        return TrackResponse(point_values[:, 0], transfer_values[..., 0], np.moveaxis(port_displacement, -1, 0))

    def bytes_per_frequency(self, problem: TrackProblem, num_positions: int) -> float:
        """Working memory per frequency, bytes: the sweep's stored Y (K p n per support) dominates."""
        n, p, o, rows = _sizes(problem)
        k = self._chain_size(problem, rows)
        stored = k * p * (n + 2) + 4 * rows * n * p + 2 * p * p * rows  # Y, ports per step, gain tables, Z
        outputs = 2 * problem.positions.size * p + 6 * num_positions * (o + 1) * n  # port outputs, evaluation
        modes = 40 * n * n + 8 * (n * n + 4 * n * p + 2 * o * n)  # eig, inverse, waves, far-field doubling
        return 16.0 * (stored + outputs + modes)

    def estimated_seconds(self, problem: TrackProblem, positions: NDArray, num_frequencies: int) -> float:
        """Estimated run time of one solve on one core, s: per chain support a fixed cost (the stacked
        operations' overhead) plus n^2 (n + p) per frequency; per frequency one eigen-decomposition."""
        n, p, _, rows = _sizes(problem)
        per_support = _WAVE_STEP_OVERHEAD * (n + 1) + num_frequencies * _WAVE_STEP_COST * (n * n * (n + p) + 5)
        chain = self._chain_size(problem, rows, np.asarray(positions, dtype=float))
        marching = num_frequencies * _WAVE_MARCH_COST * problem.positions.size * n * (n + p)  # all port outputs
        return chain * per_support + marching + num_frequencies * _WAVE_MODES_COST * (2 * n) ** 3

    def _chain_size(self, problem: TrackProblem, rows: int, positions: NDArray | None = None) -> int:
        """Supports the sweeps pass (an upper bound without ``positions``), far-field images included."""
        z = np.atleast_1d(np.asarray(problem.positions, dtype=float))
        if positions is not None and rows == 2 and self.far_field == "periodic" and self.uniform_fast_path:
            cover = (min(0.0, float(positions.min(initial=0.0))), max(0.0, float(positions.max(initial=0.0))))
            lattice = _Lattice.of(z, cover)
            if lattice is not None:
                return int(lattice.z.size) + 2
        return int(z.size) + 2

    def _lattice(self, z: NDArray, index: NDArray[np.intp], cover: tuple[float, float]) -> _Lattice | None:
        """The uniform-track lattice where the fast path applies, else None."""
        if self.far_field != "periodic" or not self.uniform_fast_path or np.any(index != index[:1]):
            return None
        return _Lattice.of(z, cover)

    def _outer_reflection(
        self, waves: RailWaves, chain: _Chain, stiffness: NDArray, distinct: NDArray[np.intp]
    ) -> NDArray:
        """rho (2, n, n, F) outside the outermost chain support of each side: zero for a free rail."""
        if self.far_field == "free":
            return np.zeros((2, waves.size, waves.size, waves.exponents_right.shape[-1]), dtype=complex)
        outermost = stiffness[distinct[[0, chain.z.size - 1]]]
        return _periodic_reflection(waves, outermost, chain.outer_spacings(), self.tolerance, self.max_doublings)


#: cost constants of :meth:`WaveScatteringSolver.estimated_seconds`, s (calibrated on one thread:
#: chapter 5, double Timoshenko and multiple beam tracks, N = 200 and 2000, 32 and 1451 frequencies)
_WAVE_STEP_OVERHEAD = 1.0e-5
_WAVE_STEP_COST = 8.0e-9
_WAVE_MODES_COST = 1.2e-7
_WAVE_MARCH_COST = 1.0e-8


def _sizes(problem: TrackProblem) -> tuple[int, int, int, int]:
    """(n coordinates, p ports, outputs, distinct support rows + 1) of a problem."""
    n = int(problem.port_matrix().shape[0])
    rows = int(_distinct_values(problem.values)[0].count) + 1 if problem.values.count else 1
    return n, len(problem.rail.support_ports()), len(problem.rail.outputs()), rows


#: relative size below which decayed wave amplitudes are set to zero (far below round-off, far above
#: the subnormal range, whose arithmetic is ~100 times slower): a 5000 dB decay
_NEGLIGIBLE = 1e-250
#: back-substitution steps between two such flushes
_FLUSH_EVERY = 8


def _field(
    waves: RailWaves,
    sweep: _SweepWaves,
    chain: _Chain,
    gains: tuple[NDArray, NDArray],
    distinct: NDArray[np.intp],
    rho: NDArray,
    probes: tuple[_Probes, ...],
) -> tuple[_NodeAmplitudes, _NodeAmplitudes, NDArray, NDArray]:
    """Sweep both halves inwards from ``rho`` (2, n, n, F), solve at the excitation, back-substitute outwards.

    ``gains`` (U + 1, 2, n, p, F) each: g_b Z and g_f Z of the distinct supports
    (:func:`_gain_tables`); ``distinct`` (K + 1,): row of each chain support (last entry: the
    zero row). Returns the right- and left-going amplitudes leaving the nodes the ``probes`` need,
    the port displacements (K, p, F), m/N, and the backward amplitudes (2, n, F) leaving the
    outermost chain support of each side outwards.

    Each step is a few stacked small-matrix operations over all frequencies and both sides; the
    Python loop runs once per support pair, never per frequency.
    """
    num_nodes, shape = chain.nodes.size, waves.exponents_right.shape
    right = _NodeAmplitudes(np.concatenate([p.left for p in probes]), num_nodes, shape)
    left = _NodeAmplitudes(np.concatenate([p.right for p in probes]), num_nodes, shape)
    factors = waves.propagation(chain.lengths)  # (2, G, n, F): right-going, left-going
    steps, gaps = chain.schedule()
    sides = np.array([0, 1])
    nodes = np.where(steps >= 0, steps + sides, -1)  # side 0: support k is node k; side 1: node k + 1
    want_backward = np.stack([left.wants(nodes[:, 0]), right.wants(nodes[:, 1])], axis=1)
    want_forward = np.stack([right.wants(nodes[:, 0]), left.wants(nodes[:, 1])], axis=1)
    keep = want_forward.any(axis=1)
    rows = distinct[steps]  # (S, 2); -1 -> the zero row
    backward_gain, forward_gain = gains

    count, ports = steps.shape[0], waves.ports
    displacements = np.empty((count, 2, ports, waves.size, shape[-1]), dtype=complex)
    reflections: dict[int, NDArray] = {}
    for i in range(count):
        if keep[i]:
            reflections[i] = rho
        step_gains = (backward_gain[rows[i], sides], forward_gain[rows[i], sides])
        displacements[i], rho = _cross(sweep, step_gains, rho)
        forward, backward = factors[sides, gaps[i]], factors[1 - sides, gaps[i]]
        rho = forward[:, :, None, :] * rho * backward[:, None, :, :]

    at_force = _excitation(waves, rho)
    right[chain.split], left[chain.split] = at_force
    leaving = np.stack(at_force[::-1])  # backward amplitudes leaving the excitation: (left-, right-going)
    port_steps = np.empty((count, 2, ports, shape[-1]), dtype=complex)
    stores = ((left, right), (right, left))  # per side: (backward, forward)
    floor = _NEGLIGIBLE * np.abs(leaving).max(axis=(0, 1))  # (F,)
    for i in range(count - 1, -1, -1):
        if i % _FLUSH_EVERY == 0:  # amplitudes decayed below floor are zero: no subnormal arithmetic
            leaving = np.where(np.abs(leaving) < floor, 0.0, leaving)
        incident = factors[1 - sides, gaps[i]] * leaving
        displacement = _mv(displacements[i], incident)
        leaving = incident + _mv(backward_gain[rows[i], sides], displacement)
        port_steps[i] = displacement
        for side in np.flatnonzero(want_backward[i] | want_forward[i]):
            backward, forward = stores[side]
            backward[nodes[i, side]] = leaving[side]
            if want_forward[i, side]:
                gain = _mv(forward_gain[rows[i, side], side], displacement[side])
                forward[nodes[i, side]] = _mv(reflections[i][side], leaving[side]) + gain
    port = np.empty((chain.z.size, ports, shape[-1]), dtype=complex)
    real = steps >= 0
    port[steps[real]] = port_steps[real]
    return right, left, port, leaving


def _lattice_ports(
    waves: RailWaves,
    sweep: _SweepWaves,
    gains: tuple[NDArray, NDArray],
    rho: NDArray,
    leaving: NDArray,
    port: NDArray,
    lattice: _Lattice,
    outer: bool = True,
) -> NDArray:
    """Port displacements (N, p, F), m/N, of every support of a uniform periodic track.

    Chain supports (lattice offsets -1 .. L, chain support c = offset + 1) come from the sweep.
    Beyond the chain every support has the far field's reflection ``rho`` outside it, so one cell
    maps the backward amplitudes leaving a support outwards to those leaving the next:
    a_j = M a_j-1 with M = (I + g_b Z Y) E_b and y_j = Y E_b a_j-1 (Y of :func:`_cross` at
    ``rho``, E_b the backward propagation over one spacing); ``leaving`` (2, n, F) is a_0 at the
    chain's outermost supports and the powers of M are applied by doubling (O(log N) products).
    ``outer=False``: the supports beyond the chain are left NaN.
    """
    chain_size = port.shape[0]
    response, _ = _cross(sweep, gains, rho)  # (2, p, n, F)
    factors = waves.propagation(np.array([lattice.spacing]))[:, 0]  # (2, n, F)
    backward = factors[[1, 0]]  # side 0: left-going, side 1: right-going
    cell = (_identity(waves.size) + _mm(gains[0], response)) * backward[:, None]
    observe = response * backward[:, None]
    inside = (lattice.offset >= -1) & (lattice.offset <= chain_size - 2)
    if not outer:
        out = np.full((lattice.offset.size, *port.shape[1:]), np.nan, dtype=complex)
        out[inside] = port[lattice.offset[inside] + 1]
        return out
    out = np.empty((lattice.offset.size, *port.shape[1:]), dtype=complex)
    out[inside] = port[lattice.offset[inside] + 1]
    for side, beyond in ((0, -1 - lattice.offset), (1, lattice.offset - (chain_size - 2))):
        outside = beyond >= 1
        if np.any(outside):
            marched = _march(observe[side], cell[side], leaving[side], int(beyond[outside].max()))
            out[outside] = marched[beyond[outside] - 1]
    return out


def _march(observe: NDArray, cell: NDArray, start: NDArray, count: int) -> NDArray:
    """observe M^j a for j = 0 .. count - 1: (count, p, F) from observe (p, n, F), M (n, n, F), a (n, F).

    Doubling: the block of amplitudes j = L .. 2L - 1 is M^L times the block 0 .. L - 1, written
    in place; O(log count) stacked operations, O(count n^2 F) work.
    """
    size = start.shape[0]
    amplitudes = np.empty((count, *start.shape), dtype=complex)
    amplitudes[0] = start
    filled, power = 1, cell
    while filled < count:
        step = min(filled, count - filled)
        block = amplitudes[filled : filled + step]
        np.multiply(power[:, 0], amplitudes[:step, None, 0], out=block)
        for k in range(1, size):
            block += power[:, k] * amplitudes[:step, None, k]
        filled += step
        if filled < count:
            power = _mm(power, power)
            # where M^2L has decayed below _NEGLIGIBLE the rest is exactly zero: no subnormal arithmetic
            power = np.where(np.abs(power).max(axis=(0, 1)) < _NEGLIGIBLE, 0.0, power)
    out = observe[:, 0] * amplitudes[:, None, 0]
    for k in range(1, size):
        out += observe[:, k] * amplitudes[:, None, k]
    return out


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
