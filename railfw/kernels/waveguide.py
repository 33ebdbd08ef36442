"""Generic waveguide engine for beam-type rail models (thesis eq. 2.11-2.17, 2.26-2.34, 3.13).

Every rail model is written as

    D q'' + G q' + (omega^2 M - K(omega)) q = -f delta(z - z')                 (eq. 2.11, 2.25)

with ``q`` the vector of generalised coordinates (n of them), ``f`` a generalised force.
With q = Q exp(-ikz) this is the quadratic eigenvalue problem (eq. 2.12)

    [-k^2 D - ik G + omega^2 M - K] Q = 0,

solved through the state-space form X' = A X, X = (q, q'),
A = [[0, I], [-D^-1 (omega^2 M - K), -D^-1 G]], lambda = -ik (eq. 2.14-2.17).

The Green's function matrix g(z) -- the response q(z) to a unit generalised force at z = 0 --
is the sum of residues of (sI - A)^-1 at the poles that decay away from the load (eq. 2.31);
the residues are taken from the right and left eigenvectors of A, which is equivalent to the
thesis's Cramer's-rule determinants (eq. 2.29-2.34) and better conditioned.

Symbols and units
-----------------
=========  ==============  ====================================================
symbol     variable        meaning
=========  ==============  ====================================================
omega      ``omega``       angular frequency, rad/s, shape (F,)
M          ``mass``        mass matrix per unit length, (F, n, n) or (n, n), kg/m etc.
D          ``d2``          coefficient of q'' (e.g. GA kappa, EI), N or N m^2
G          ``d1``          coefficient of q' (e.g. +-GA kappa), N
K          ``stiffness``   stiffness per unit length incl. foundation, N/m^2 etc.
lambda     ``exponents``   spatial exponents exp(lambda z), 1/m, lambda = -ik
k          wavenumber      1/m; decay rate 8.686 |Im k| dB/m (eq. 2.24)
=========  ==============  ====================================================

All functions are pure numpy, vectorised over the leading frequency axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "WaveguideModes",
    "stack_matrix",
    "supported_stiffness",
    "state_matrix",
    "waveguide_modes",
    "parity_classes",
    "green_matrix",
    "cuton_frequencies",
    "wavenumbers",
]

#: largest entry of the reduced matrix over its smallest eigenvalue |mu| (mu = lambda^2) up to which
#: the half-size eigenproblem is used: the small mu carry errors of order 1e-16 of the entries,
#: magnified by the matrix's non-normality, so beyond this ratio the frequency is solved in the 2n
#: state space (thesis rails: 40-2000 for Timoshenko, 1600-16 000 double, 8500 at 50 Hz multiple
#: beam, growing towards low frequency; a near shear-rigid section reaches 1e7)
HALF_SIZE_MAX_RATIO = 1e4
#: relative size of Re(lambda) below which a pole counts as undamped (propagating)
_UNDAMPED_TOLERANCE = 1e-9


def stack_matrix(matrix: ArrayLike, num_frequencies: int, size: int) -> NDArray[np.complex128]:
    """An (n, n) or (F, n, n) matrix as a complex (F, n, n) stack (broadcast, not copied)."""
    array = np.asarray(matrix, dtype=complex)
    if array.shape == (size, size):
        array = np.broadcast_to(array, (num_frequencies, size, size))
    if array.shape != (num_frequencies, size, size):
        raise ValueError(f"matrix of shape {array.shape} does not fit ({num_frequencies}, {size}, {size})")
    return array


def supported_stiffness(stiffness: ArrayLike, ports: ArrayLike, foundation: ArrayLike) -> NDArray[np.complex128]:
    """K = K_R + B Z B^T of a continuously supported rail, (F, n, n) (eq. 2.23, 3.20).

    ``stiffness`` (n, n) or (F, n, n) rail K_R; ``ports`` (n, p) support-port vectors as columns;
    ``foundation`` (F, p, p) per-length port dynamic stiffness (N/m^2).
    """
    b = np.asarray(ports, dtype=float)
    z = np.asarray(foundation, dtype=complex)
    return np.asarray(stiffness, dtype=complex) + np.einsum("ia,fab,jb->fij", b, z, b)


def state_matrix(omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike) -> NDArray:
    """State matrix A of eq. (2.15), shape (F, 2n, 2n).

    Parameters
    ----------
    omega : (F,) angular frequency, rad/s.
    mass, d2, d1, stiffness : (n, n) or (F, n, n) matrices M, D, G, K of eq. (2.11).
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    num = omega.size
    size = np.shape(d2)[-1]
    mass_ = stack_matrix(mass, num, size)
    d2_ = stack_matrix(d2, num, size)
    d1_ = stack_matrix(d1, num, size)
    stiffness_ = stack_matrix(stiffness, num, size)
    dynamic = omega[:, None, None] ** 2 * mass_ - stiffness_
    d2_inv_dynamic = np.linalg.solve(d2_, dynamic)
    d2_inv_d1 = np.linalg.solve(d2_, d1_)
    a = np.zeros((num, 2 * size, 2 * size), dtype=complex)
    a[:, :size, size:] = np.eye(size)
    a[:, size:, :size] = -d2_inv_dynamic
    a[:, size:, size:] = -d2_inv_d1
    return a


@dataclass(frozen=True)
class WaveguideModes:
    """Waves of a uniform waveguide at each frequency, split by direction of decay.

    Attributes
    ----------
    exponents_right : (F, n) exponents lambda of the waves present for z > 0 (Re lambda < 0, or
        Re lambda = 0 and Im lambda < 0: outgoing, eq. 2.31), 1/m.
    shapes_right : (F, n, n) displacement parts of their eigenvectors (columns).
    amplitudes_right : (F, n, n) rows: modal amplitude per unit generalised force, such that
        g(z > 0) = -shapes_right @ diag(exp(lambda z)) @ amplitudes_right.
    exponents_left, shapes_left, amplitudes_left : the same for z < 0 with
        g(z < 0) = +shapes_left @ diag(exp(lambda z)) @ amplitudes_left.
    """

    exponents_right: NDArray[np.complex128]
    shapes_right: NDArray[np.complex128]
    amplitudes_right: NDArray[np.complex128]
    exponents_left: NDArray[np.complex128]
    shapes_left: NDArray[np.complex128]
    amplitudes_left: NDArray[np.complex128]

    @property
    def size(self) -> int:
        """Number of generalised coordinates n."""
        return self.shapes_right.shape[-1]


def _direction_key(exponents: NDArray[np.complex128]) -> NDArray[np.float64]:
    """Negative for waves that belong to z > 0 (decaying, or outgoing if undamped)."""
    real = exponents.real
    undamped = np.abs(real) <= _UNDAMPED_TOLERANCE * np.maximum(np.abs(exponents), 1e-300)
    return np.where(undamped, np.sign(exponents.imag) * 1e-300, real)


def parity_classes(mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike) -> NDArray[np.bool_] | None:
    """The coordinates that change sign under the mirror z -> -z (slope-type), or None.

    A uniform rail is mirror-symmetric: each generalised coordinate is even (displacements,
    torsion) or odd (bending rotations) under z -> -z, so G couples only even with odd coordinates
    and D, M, K only coordinates of one kind (docs/theory/rail_models.md, "Half-size eigenproblem").
    Found by two-colouring the coupling graph of the matrices' nonzero pattern; None where no
    colouring fits (then the 2n state-space problem is solved as it is).
    """
    same = sum(np.abs(np.asarray(x, dtype=complex)).reshape(-1, *np.shape(x)[-2:]).sum(axis=0)
               for x in (mass, d2, stiffness)) > 0
    differ = np.abs(np.asarray(d1, dtype=complex)).reshape(-1, *np.shape(d1)[-2:]).sum(axis=0) > 0
    same, differ = same | same.T, differ | differ.T
    if np.any(np.diag(differ)) or np.any(same & differ):
        return None
    size = same.shape[0]
    colour = np.full(size, -1)
    for seed in range(size):
        if colour[seed] >= 0:
            continue
        colour[seed], stack = 0, [seed]
        while stack:
            i = stack.pop()
            for j in np.flatnonzero(same[i] | differ[i]):
                want = colour[i] if same[i, j] else 1 - colour[i]
                if colour[j] < 0:
                    colour[j] = want
                    stack.append(j)
                elif colour[j] != want:
                    return None
    return colour == 1


def _state_eigen(omega: NDArray, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike,
                 odd: NDArray[np.bool_] | None) -> tuple[NDArray, NDArray]:
    """Eigenvalues (F, 2n) and eigenvectors (F, 2n, 2n) of the state matrix A of eq. (2.15).

    With the coordinates' mirror classes ``odd`` the 2n problem reduces to n: scaling the odd
    rows of P(lambda) = D lambda^2 + G lambda + (omega^2 M - K) by 1/lambda and its odd columns by
    lambda gives the pencil mu A + B in mu = lambda^2, A = D + G[even, odd], B = omega^2 M - K +
    G[odd, even]; each eigenpair (mu, x) gives the two waves lambda = +-sqrt(mu) with
    q = x (odd entries times lambda) and state vector (q, lambda q). Frequencies beyond
    :data:`HALF_SIZE_MAX_RATIO` are solved in the state space instead.
    """
    num, size = omega.size, np.shape(d2)[-1]
    if odd is None:
        return np.linalg.eig(state_matrix(omega, mass, d2, d1, stiffness))
    d2_, d1_ = stack_matrix(d2, num, size), stack_matrix(d1, num, size)
    even = ~odd
    upper = even[:, None] & odd[None, :]  # G[even, odd] joins A, G[odd, even] joins B
    lead = d2_ + np.where(upper, d1_, 0.0)
    rest = omega[:, None, None] ** 2 * stack_matrix(mass, num, size) - stack_matrix(stiffness, num, size)
    rest = rest + np.where(upper.T, d1_, 0.0)
    reduced = -np.linalg.solve(lead, rest)
    mu, x = np.linalg.eig(reduced)
    root = np.sqrt(mu)  # (F, n)
    exponents = np.concatenate([root, -root], axis=-1)  # (F, 2n)
    q = np.concatenate([x, x], axis=-1)  # (F, n, 2n)
    q = np.where(odd[None, :, None], q * exponents[:, None, :], q)
    vectors = np.concatenate([q, q * exponents[:, None, :]], axis=-2)  # (F, 2n, 2n): (q, lambda q)
    scale = np.abs(reduced).max(axis=(-2, -1))
    wide = scale > HALF_SIZE_MAX_RATIO * np.abs(mu).min(axis=-1)
    if np.any(wide):  # the small mu may lose relative accuracy: the 2n problem at these frequencies
        subset = [stack_matrix(x_, num, size)[wide] for x_ in (mass, d2, d1, stiffness)]
        exponents[wide], vectors[wide] = np.linalg.eig(state_matrix(omega[wide], *subset))
    return exponents, vectors


def waveguide_modes(
    omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike,
    half_size: bool = True,
) -> WaveguideModes:
    """Eigen-decomposition of A (eq. 2.17) sorted into right- and left-going waves.

    The residue of (sI - A)^-1 at lambda_j is v_j w_j^T with V = [v_j], W = V^-1 (rows w_j);
    the source term is P = (0, -D^-1 f) (eq. 2.27a), so only the q' columns of W are kept.
    ``half_size``: solve the n x n problem in lambda^2 where the coordinates split into mirror
    classes (:func:`parity_classes`; about 5x cheaper than the 2n x 2n one), else A itself; the
    left-going waves are then the mirror images of the right-going ones (index j of both sets is
    one pair), else the eigenvectors' own left-going set.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    size = np.shape(d2)[-1]
    odd = parity_classes(mass, d2, d1, stiffness) if half_size else None
    exponents, vectors = _state_eigen(omega, mass, d2, d1, stiffness, odd)
    inverse = np.linalg.inv(vectors)
    d2_ = stack_matrix(d2, omega.size, size)
    # rows of W restricted to the q' block, times D^-1: amplitude per unit generalised force
    projector = inverse[:, :, size:] @ np.linalg.inv(d2_)
    order = np.argsort(_direction_key(exponents), axis=-1, kind="stable")
    right, left = order[:, :size], order[:, size:]

    def pick(idx: NDArray[np.intp]) -> tuple[NDArray, NDArray, NDArray]:
        lam = np.take_along_axis(exponents, idx, axis=-1)
        shapes = np.take_along_axis(vectors[:, :size, :], idx[:, None, :], axis=-1)
        amps = np.take_along_axis(projector, idx[:, :, None], axis=-2)
        return lam, shapes, amps

    lr, sr, ar = pick(right)
    if odd is None:
        ll, sl, al = pick(left)
        return WaveguideModes(lr, sr, ar, ll, sl, al)
    # mirror-symmetric rail: the left-going waves are the mirror images of the right-going ones,
    # q(z) -> T q(-z) with T = diag(+-1) (odd coordinates change sign): exponents -lambda_R, shapes
    # T Phi_R, amplitudes -P_R T (docs/theory/rail_models.md, "Mirror-image waves"); the same
    # Green's function as the eigenvectors' own left-going set, in a basis the sweeps can share
    sign = np.where(odd, -1.0, 1.0)
    return WaveguideModes(lr, sr, ar, -lr, sign[None, :, None] * sr, -ar * sign[None, None, :])


def green_matrix(
    modes: WaveguideModes,
    separation: ArrayLike,
    outputs: ArrayLike | None = None,
    inputs: ArrayLike | None = None,
) -> NDArray[np.complex128]:
    """Green's function matrix g(z) of the infinite uniform waveguide, eq. (2.31)-(2.34).

    Parameters
    ----------
    modes : waves from :func:`waveguide_modes` for F frequencies.
    separation : (P,) or scalar, z - z' in m (response minus force position).
    outputs : optional (n, a) observation vectors C; the result is C^T g.
    inputs : optional (n, b) generalised-force vectors B; the result is g B.

    Returns
    -------
    (F, P, a, b) complex (a = b = n without projections); entry [..., i, j] is the response of
    observable i to a unit generalised force j (m/N for displacement per force). At z = 0 the
    right-hand limit is used; the displacement DOFs are continuous there.
    """
    z = np.atleast_1d(np.asarray(separation, dtype=float))
    eye = np.eye(modes.size)
    c_t = (eye if outputs is None else np.asarray(outputs)).T
    b = eye if inputs is None else np.asarray(inputs)
    num_f = modes.exponents_right.shape[0]
    out = np.empty((num_f, z.size, c_t.shape[0], b.shape[1]), dtype=complex)
    for mask, exponents, shapes, amplitudes, sign in (
        (z >= 0, modes.exponents_right, modes.shapes_right, modes.amplitudes_right, -1.0),
        (z < 0, modes.exponents_left, modes.shapes_left, modes.amplitudes_left, 1.0),
    ):
        if not mask.any():
            continue
        shapes_c = c_t @ shapes  # (F, a, n)
        amplitudes_b = sign * (amplitudes @ b)  # (F, n, b)
        phase = np.exp(exponents[:, None, :] * z[mask][None, :, None])  # (F, P, n)
        if shapes_c.shape[1] == 1 and amplitudes_b.shape[2] == 1:
            weights = shapes_c[:, 0, :] * amplitudes_b[:, :, 0]  # (F, n)
            out[:, mask, 0, 0] = np.einsum("fpm,fm->fp", phase, weights)
        else:
            out[:, mask] = np.einsum("fam,fpm,fmb->fpab", shapes_c, phase, amplitudes_b)
    return out


def wavenumbers(omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike) -> NDArray:
    """Wavenumbers k = i lambda (1/m) of the waves travelling/decaying towards +z, shape (F, n).

    These are the n roots of eq. (2.12) with Im k <= 0 (and Re k >= 0 when undamped), one per wave.
    """
    modes = waveguide_modes(omega, mass, d2, d1, stiffness)
    return 1j * modes.exponents_right


def cuton_frequencies(mass: ArrayLike, stiffness_rail: ArrayLike) -> NDArray[np.float64]:
    """Cut-on frequencies (Hz) from the k = 0 problem (omega^2 M - K_R) Q = 0, eq. (2.13).

    Zero eigenvalues (rigid-body waves) are returned as 0. Sorted ascending.
    """
    mass_ = np.asarray(mass, dtype=complex).real
    stiff_ = np.asarray(stiffness_rail, dtype=complex).real
    from scipy.linalg import eigh  # local import keeps module import cheap

    omega_sq = eigh(stiff_, mass_, eigvals_only=True)
    omega_sq = np.where(np.abs(omega_sq) < 1e-9 * np.max(np.abs(omega_sq)), 0.0, omega_sq)
    return np.sort(np.sqrt(np.clip(omega_sq, 0.0, None)) / (2 * np.pi))
