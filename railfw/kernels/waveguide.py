"""Generic waveguide engine for beam-type rail models (thesis eq. 2.11-2.17, 2.26-2.34, 3.13).

Every rail model is written as D q'' + G q' + (omega^2 M - K(omega)) q = -f delta(z - z')
(eq. 2.11, 2.25), q the n generalised coordinates, f a generalised force. The waves are the
eigenpairs of the state matrix A of X' = A X, X = (q, q'), lambda = -ik (eq. 2.12, 2.14-2.17),
or of the half-size pencil in lambda^2 where the coordinates split into mirror classes. The
Green's function g(z) (response q(z) per unit generalised force at z = 0) is the sum of residues
of (sI - A)^-1 at the poles that decay away from the load (eq. 2.31), taken from the right and left
eigenvectors (equivalent to the Cramer's-rule determinants of eq. 2.29-2.34, better conditioned).

Units: omega rad/s, shape (F,); M kg/m etc., D N or N m^2, G N, K N/m^2 etc., each (n, n) or
(F, n, n); lambda, k 1/m. Pure numpy, vectorised over the leading frequency axis.

Derivation, symbols and units: docs/theory/rail_models.md#waveguide-form.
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

#: largest entry of the reduced matrix over its smallest eigenvalue |mu| (mu = lambda^2, 1/m^2), -,
#: up to which the half-size eigenproblem is used; beyond it the frequency is solved in the 2n state
#: space (the small mu lose accuracy; the thesis rails' ratios: docs/theory/rail_models.md,
#: "Half-size eigenproblem")
HALF_SIZE_MAX_RATIO = 1e4
#: relative size of Re(lambda) below which a pole counts as undamped (propagating)
_UNDAMPED_TOLERANCE = 1e-9


def stack_matrix(matrix: ArrayLike, num_frequencies: int, size: int) -> NDArray[np.complex128]:
    """An (n, n) or (F, n, n) matrix as a complex (F, n, n) stack (broadcast, not copied).

    Parameters
    ----------
    matrix : array_like, shape (n, n) or (F, n, n)
        Any unit.
    num_frequencies : int
        F.
    size : int
        n.

    Returns
    -------
    ndarray, shape (F, n, n), complex
        A read-only broadcast view where ``matrix`` is (n, n).

    Raises
    ------
    ValueError
        If the shape fits neither.
    """
    array = np.asarray(matrix, dtype=complex)
    if array.shape == (size, size):
        array = np.broadcast_to(array, (num_frequencies, size, size))
    if array.shape != (num_frequencies, size, size):
        raise ValueError(f"matrix of shape {array.shape} does not fit ({num_frequencies}, {size}, {size})")
    return array


def supported_stiffness(stiffness: ArrayLike, ports: ArrayLike, foundation: ArrayLike) -> NDArray[np.complex128]:
    """K = K_R + B Z B^T of a continuously supported rail (eq. 2.23, 3.20).

    Parameters
    ----------
    stiffness : array_like, shape (n, n) or (F, n, n)
        Rail stiffness K_R (N/m^2 etc.).
    ports : array_like, shape (n, p)
        Support-port vectors B as columns (- or m).
    foundation : array_like, shape (F, p, p), complex
        Per-length port dynamic stiffness Z (N/m^2).

    Returns
    -------
    ndarray, shape (F, n, n), complex
        K (N/m^2 etc.).
    """
    b = np.asarray(ports, dtype=float)
    z = np.asarray(foundation, dtype=complex)
    return np.asarray(stiffness, dtype=complex) + np.einsum("ia,fab,jb->fij", b, z, b)


def state_matrix(omega: ArrayLike, mass: ArrayLike, d2: ArrayLike, d1: ArrayLike, stiffness: ArrayLike) -> NDArray:
    """State matrix A of X' = A X, X = (q, q'), eq. (2.15): A = [[0, I], [-D^-1 (omega^2 M - K), -D^-1 G]].

    Parameters
    ----------
    omega : array_like, shape (F,)
        Angular frequency (rad/s).
    mass, d2, d1, stiffness : array_like, shape (n, n) or (F, n, n)
        M (kg/m etc.), D (N, N m^2), G (N), K (N/m^2 etc.) of eq. (2.11).

    Returns
    -------
    ndarray, shape (F, 2n, 2n), complex
        A, with X' = A X for X = (q, q').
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
    """Waves of a uniform waveguide at each frequency, split by direction of decay (eq. 2.17, 2.31).

    Attributes
    ----------
    exponents_right : ndarray, shape (F, n), complex
        Exponents lambda of the waves present for z > 0 (Re lambda < 0, or Re lambda = 0 and
        Im lambda < 0: outgoing, eq. 2.31), 1/m.
    shapes_right : ndarray, shape (F, n, n), complex
        Displacement parts of their eigenvectors (columns).
    amplitudes_right : ndarray, shape (F, n, n), complex
        Rows: modal amplitude per unit generalised force, such that
        g(z > 0) = -shapes_right @ diag(exp(lambda z)) @ amplitudes_right (m/N for displacements).
    exponents_left, shapes_left, amplitudes_left : ndarray
        The same for z < 0 with g(z < 0) = +shapes_left @ diag(exp(lambda z)) @ amplitudes_left.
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
    and D, M, K only coordinates of one kind (docs/theory/rail_models.md#half-size-eigenproblem).
    Found by two-colouring the coupling graph of the matrices' nonzero pattern.

    Parameters
    ----------
    mass, d2, d1, stiffness : array_like, shape (n, n) or (F, n, n)
        M, D, G, K of eq. (2.11); only their nonzero patterns are used.

    Returns
    -------
    ndarray of bool, shape (n,), or None
        True for the odd coordinates; None where no colouring fits (then the 2n state-space
        problem is solved as it is).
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
    """Eigen-decomposition of A (eq. 2.17) sorted into right- and left-going waves (eq. 2.31).

    The residue of (sI - A)^-1 at lambda_j is v_j w_j^T with V = [v_j], W = V^-1 (rows w_j);
    the source term is P = (0, -D^-1 f) (eq. 2.27a), so only the q' columns of W are kept.

    Parameters
    ----------
    omega, mass, d2, d1, stiffness : array_like
        omega (F,) and M, D, G, K (n, n) or (F, n, n) as in :func:`state_matrix` (rad/s, kg/m etc., N and
        N m^2, N, N/m^2 etc.).
    half_size : bool, optional
        Solve the n x n problem in lambda^2 where the coordinates split into mirror classes
        (:func:`parity_classes`; timings: docs/performance.md, "Half-size eigenproblem"), else A
        itself. With the mirror classes the left-going waves are the mirror images of the
        right-going ones (index j of both sets is one pair), else the eigenvectors' own left-going
        set (docs/theory/rail_models.md#mirror-image-waves).

    Returns
    -------
    WaveguideModes
        Exponents (1/m), shapes and amplitudes per unit generalised force.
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
    modes : WaveguideModes
        Waves from :func:`waveguide_modes` for F frequencies.
    separation : array_like, shape (P,) or scalar
        z - z' (m), response minus force position.
    outputs : array_like, shape (n, a), optional
        Observation vectors C; the result is C^T g.
    inputs : array_like, shape (n, b), optional
        Generalised-force vectors B; the result is g B.

    Returns
    -------
    ndarray, shape (F, P, a, b), complex
        a = b = n without projections; entry [..., i, j] is the response of observable i to a unit
        generalised force j (m/N for displacement per force). At z = 0 the right-hand limit is
        used; the displacement coordinates are continuous there.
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
    """Wavenumbers k = i lambda of the waves travelling or decaying towards +z.

    These are the n roots of eq. (2.12) with Im k <= 0 (and Re k >= 0 when undamped), one per wave.

    Parameters
    ----------
    omega, mass, d2, d1, stiffness : array_like
        omega (F,) and M, D, G, K (n, n) or (F, n, n) as in :func:`state_matrix` (rad/s, kg/m etc., N and
        N m^2, N, N/m^2 etc.).

    Returns
    -------
    ndarray, shape (F, n), complex
        k (1/m), in eigenvalue order (branch tracking: :mod:`railfw.kernels.dispersion`).
    """
    modes = waveguide_modes(omega, mass, d2, d1, stiffness)
    return 1j * modes.exponents_right


def cuton_frequencies(mass: ArrayLike, stiffness_rail: ArrayLike) -> NDArray[np.float64]:
    """Cut-on frequencies from the k = 0 problem (omega^2 M - K_R) Q = 0, eq. (2.13).

    Parameters
    ----------
    mass : array_like, shape (n, n)
        M (kg/m etc.); its real part is used.
    stiffness_rail : array_like, shape (n, n)
        K_R of the free rail (N/m^2 etc.); its real part is used.

    Returns
    -------
    ndarray, shape (n,)
        Cut-on frequencies (Hz), ascending; zero eigenvalues (rigid-body waves) are returned as 0.
    """
    mass_ = np.asarray(mass, dtype=complex).real
    stiff_ = np.asarray(stiffness_rail, dtype=complex).real
    from scipy.linalg import eigh  # local import keeps module import cheap

    omega_sq = eigh(stiff_, mass_, eigvals_only=True)
    omega_sq = np.where(np.abs(omega_sq) < 1e-9 * np.max(np.abs(omega_sq)), 0.0, omega_sq)
    return np.sort(np.sqrt(np.clip(omega_sq, 0.0, None)) / (2 * np.pi))
