"""Static rail deflection on the non-linear foundation and the per-support preloads (thesis ch. 4.3-4.4, 7.2).

Pure numpy/scipy, no configuration. Positions in m along the rail (the axis of the wheel and
support positions), loads in N, deflection in m (downwards positive). See docs/theory/preload.md.

* :func:`solve_static_beam`: EI u'''' = -F(u)/d (eq. 4.5, 7.1) for any number of point loads, one
  boundary-value problem over [min(wheels) - L, max(wheels) + L] (scipy ``solve_bvp``): the span is
  cut at the loads into segments that share one mapped mesh; u, u', u'' are continuous at a load
  and u''' jumps by P/EI (a single symmetric load reproduces eq. 4.6: u'(0) = 0, u'''(0+) = P/(2EI));
  u = u' = 0 at both far ends (eq. 4.6c-d, 7.2-7.3 imposed at the finite distance L).
* :func:`tributary_preloads`: eq. 4.9, P_f = integral of F(u)/d over each support's cell (half way
  to the neighbours, i.e. Fig. 4.8's limits for regular spacing).
* :func:`winkler_deflection`, :func:`equivalent_linear_modulus`: eq. 7.4-7.6;
  :func:`equal_deflection_modulus`: eq. 4.8.
* :func:`support_preloads`: all of it, exact or equivalent linear, for a preload study or a loaded
  dynamic track (pad and ballast preloads per support, eq. 4.10).
* :func:`uniform_foundation_preload`: the loaded *continuous* foundation, made uniform at the
  preload under one wheel of the equivalent linear foundation (eq. 4.8 for one wheel, 7.4-7.6 for
  several).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railfw.errors import ConfigError, ModelDomainError
from railfw.kernels.preload_laws import SeriesFoundation, initial_preloads

__all__ = [
    "RAIL_BENDING_STIFFNESS",
    "SPAN",
    "StaticBeamSolution",
    "SupportPreloads",
    "solve_static_beam",
    "tributary_preloads",
    "winkler_deflection",
    "equivalent_linear_modulus",
    "equal_deflection_modulus",
    "support_preloads",
    "uniform_foundation_preload",
]

#: UIC 60 rail bending stiffness EI, N m^2 (ch. 4.3.2)
RAIL_BENDING_STIFFNESS = 6.4e6
#: sleeper spacing d, m
SPAN = 0.6

_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(24)


def _wheels(wheel_positions: ArrayLike, wheel_loads: ArrayLike) -> tuple[NDArray, NDArray]:
    z = np.atleast_1d(np.asarray(wheel_positions, dtype=float))
    p = np.atleast_1d(np.asarray(wheel_loads, dtype=float))
    if z.ndim != 1 or z.size == 0 or not np.all(np.isfinite(z)):
        raise ConfigError("vehicle.wheel_positions", wheel_positions, "a non-empty list of finite positions in m")
    if p.shape != z.shape:
        raise ConfigError("vehicle.wheel_loads", wheel_loads, f"{z.size} loads in N, one per wheel position")
    if not np.all(np.isfinite(p)) or np.any(p <= 0):
        raise ConfigError("vehicle.wheel_loads", wheel_loads, "static wheel loads in N, all > 0")
    order = np.argsort(z, kind="stable")
    z, p = z[order], p[order]
    if np.any(np.diff(z) <= 1e-9):
        raise ConfigError("vehicle.wheel_positions", wheel_positions, "distinct positions (one wheel per point)")
    return z, p


def _positive(name: str, value: float) -> float:
    x = float(value)
    if not np.isfinite(x) or x <= 0:
        raise ConfigError(name, value, "a finite number > 0")
    return x


def winkler_deflection(
    z: ArrayLike, wheel_positions: ArrayLike, wheel_loads: ArrayLike, modulus: float,
    bending_stiffness: float = RAIL_BENDING_STIFFNESS, derivative: int = 0,
) -> NDArray:
    """Deflection of an infinite beam on a linear foundation of modulus k under point loads (eq. 4.7 / 7.4).

    u(z) = sum_j P_j beta/(2k) exp(-beta x)(cos beta x + sin beta x), x = |z - z_j|,
    beta = (k/(4EI))^(1/4) (eq. 7.5).

    Parameters
    ----------
    z : array_like
        Positions along the rail (m).
    wheel_positions, wheel_loads : array_like, shape (W,)
        z_j (m, distinct) and P_j (N, > 0).
    modulus : float
        Foundation modulus k (N/m^2).
    bending_stiffness : float, optional
        EI (N m^2).
    derivative : {0, 1, 2, 3}, optional
        Order n of d^n u/dz^n.

    Returns
    -------
    ndarray, shape of ``z``
        u (m, downwards positive), or its n-th derivative (m^(1-n)).
    """
    zw, pw = _wheels(wheel_positions, wheel_loads)
    beta = (modulus / (4 * bending_stiffness)) ** 0.25
    r = np.asarray(z, dtype=float)[..., None] - zw
    x, sign = beta * np.abs(r), np.sign(r)
    e = np.exp(-x)
    amp = pw * beta / (2 * modulus)
    shapes = {
        0: e * (np.cos(x) + np.sin(x)),
        1: -2 * beta * sign * e * np.sin(x),
        2: -2 * beta**2 * e * (np.cos(x) - np.sin(x)),
        3: 4 * beta**3 * sign * e * np.cos(x),
    }
    return np.sum(amp * shapes[derivative], axis=-1)


@dataclass(frozen=True)
class StaticBeamSolution:
    """Deflection of the rail on the non-linear foundation (:func:`solve_static_beam`); zero outside ``domain``.

    ``deflection(z)`` (m), ``derivatives(z)`` u, u', u'', u''' and ``reaction(z)`` = F(u(z))/d, the
    foundation force per length (N/m); z in m. ``domain`` (m, m) is the solved span, ``spacing`` d
    (m), ``bending_stiffness`` EI (N m^2), ``mesh_size`` the final collocation mesh.
    """

    wheel_positions: NDArray
    wheel_loads: NDArray
    domain: tuple[float, float]
    spacing: float
    bending_stiffness: float
    foundation: SeriesFoundation
    _evaluate: Callable[[NDArray], NDArray]
    mesh_size: int

    def derivatives(self, z: ArrayLike) -> NDArray:
        """u, u', u'', u''' at ``z`` (m), shape (4, *z.shape): m, -, 1/m, 1/m^2; zero outside the domain."""
        return self._evaluate(np.asarray(z, dtype=float))

    def deflection(self, z: ArrayLike) -> NDArray:
        """Rail deflection u(z), m (downwards positive), at ``z`` (m)."""
        return self.derivatives(z)[0]

    def reaction(self, z: ArrayLike) -> NDArray:
        """Foundation reaction per length F(u(z))/d, N/m, at ``z`` (m); zero outside the domain."""
        z = np.asarray(z, dtype=float)
        inside = (z >= self.domain[0]) & (z <= self.domain[1])
        return np.where(inside, self.foundation.load(self.deflection(z)) / self.spacing, 0.0)


def solve_static_beam(
    wheel_positions: ArrayLike,
    wheel_loads: ArrayLike,
    foundation: SeriesFoundation,
    spacing: float = SPAN,
    bending_stiffness: float = RAIL_BENDING_STIFFNESS,
    domain_length: float = 8.0,
    tol: float = 1e-5,
    max_nodes: int = 20000,
) -> StaticBeamSolution:
    """Beam on the non-linear foundation under point loads, EI u'''' = -F(u)/d (eq. 4.5-4.6, 7.1-7.3).

    One boundary-value problem over [min(wheels) - L, max(wheels) + L] (scipy ``solve_bvp``): the span is
    cut at the loads into segments that share one mapped mesh; u, u', u'' are continuous at a load
    and u''' jumps by P/EI (a single symmetric load reproduces eq. 4.6: u'(0) = 0, u'''(0+) = P/(2EI));
    u = u' = 0 at both far ends (eq. 4.6c-d, 7.2-7.3 imposed at the finite distance L). The problem
    is scaled by the linear (Winkler) solution with the foundation's tangent modulus at a third of
    the largest wheel load, which is also the initial guess. docs/theory/preload.md, section 4.

    Parameters
    ----------
    wheel_positions, wheel_loads : array_like, shape (W,)
        z_j (m, distinct) and static loads P_j (N, > 0).
    foundation : SeriesFoundation
        Load-deflection law F(u) of one support (N, m).
    spacing : float, optional
        Sleeper spacing d (m).
    bending_stiffness : float, optional
        EI (N m^2).
    domain_length : float, optional
        L (m), from the outermost loads to where u = u' = 0 is imposed (the thesis used L = 4 m;
        L >= 6 m balances the load within 0.5 %, the default 8 m within 0.2 %).
    tol : float, optional
        solve_bvp's relative collocation tolerance on the scaled problem (-): 1e-5 puts the support
        loads within 1e-3 N of a 1e-8 solution.
    max_nodes : int, optional
        solve_bvp's mesh limit.

    Returns
    -------
    StaticBeamSolution

    Raises
    ------
    ModelDomainError
        If the solver does not converge.
    """
    zw, pw = _wheels(wheel_positions, wheel_loads)
    d = _positive("track.preload.spacing", spacing)
    ei = _positive("rail.bending_stiffness", bending_stiffness)
    length = _positive("track.preload.domain_length", domain_length)
    ends = np.concatenate([[zw[0] - length], zw, [zw[-1] + length]])
    h = np.diff(ends)  # segment lengths, (m + 1,)
    nseg = h.size

    # scales from a linear foundation whose modulus is the tangent one at ~P/3 per support
    k_lin = float(foundation.tangent_stiffness_at_load(pw.max() / 3)) / d
    beta = (k_lin / (4 * ei)) ** 0.25
    ell = 1 / beta
    u_scale = float(np.max(np.abs(winkler_deflection(zw, zw, pw, k_lin, ei))))
    scale = np.array([u_scale, u_scale / ell, u_scale / ell**2, u_scale / ell**3])
    coef = ell**4 / (d * ei * u_scale)  # y4' = -coef F(U y0) in units of ell
    jumps = pw * ell**3 / (ei * u_scale)

    def fun(t, y):
        out = np.empty_like(y)
        ys = y.reshape(nseg, 4, -1)
        o = out.reshape(nseg, 4, -1)
        lengths = (h / ell)[:, None]
        o[:, 0:3] = lengths[:, None] * ys[:, 1:4]
        o[:, 3] = -lengths * coef * foundation.load(u_scale * ys[:, 0])
        return out

    def fun_jac(t, y):
        n = y.shape[0]
        jac = np.zeros((n, n, y.shape[1]))
        ys = y.reshape(nseg, 4, -1)
        kt = foundation.tangent_stiffness(u_scale * ys[:, 0])  # (nseg, m)
        for s in range(nseg):
            b = 4 * s
            for i in range(3):
                jac[b + i, b + i + 1] = h[s] / ell
            jac[b + 3, b] = -(h[s] / ell) * coef * u_scale * kt[s]
        return jac

    def bc(ya, yb):
        a = ya.reshape(nseg, 4)
        b = yb.reshape(nseg, 4)
        res = [a[0, 0], a[0, 1], b[-1, 0], b[-1, 1]]
        for j in range(nseg - 1):
            res += [b[j, 0] - a[j + 1, 0], b[j, 1] - a[j + 1, 1], b[j, 2] - a[j + 1, 2],
                    a[j + 1, 3] - b[j, 3] - jumps[j]]
        return np.array(res)

    t0 = np.linspace(0.0, 1.0, 41)
    z0 = ends[:-1, None] + h[:, None] * t0  # (nseg, 41)
    # initial guess: Winkler solution with a tiny offset off the wheels so u''' takes each side
    eps = 1e-9 * np.array([1.0] + [0.0] * 39 + [-1.0])
    guess = np.stack([winkler_deflection(z0 + eps, zw, pw, k_lin, ei, n) / scale[n] for n in range(4)], axis=1)
    from scipy.integrate import solve_bvp  # lazy: unloaded runs never import it

    sol = solve_bvp(fun, bc, t0, guess.reshape(4 * nseg, -1), fun_jac=fun_jac, tol=tol, max_nodes=max_nodes)
    if not sol.success:
        raise ModelDomainError(f"static beam on the non-linear foundation did not converge: {sol.message}")

    def evaluate(z: NDArray) -> NDArray:
        seg = np.clip(np.searchsorted(ends, z, side="right") - 1, 0, nseg - 1)
        t = np.clip((z - ends[seg]) / h[seg], 0.0, 1.0)
        y = sol.sol(t.ravel()).reshape(nseg, 4, -1)  # (nseg, 4, n)
        picked = y[seg.ravel(), :, np.arange(seg.size)].T  # (4, n)
        inside = ((z >= ends[0]) & (z <= ends[-1])).ravel()
        return (picked * scale[:, None] * inside).reshape((4, *z.shape))

    return StaticBeamSolution(zw, pw, (float(ends[0]), float(ends[-1])), d, ei, foundation, evaluate, sol.x.size)


def _cells(support_positions: ArrayLike, spacing: float) -> tuple[NDArray, NDArray, NDArray]:
    zs = np.atleast_1d(np.asarray(support_positions, dtype=float))
    if zs.ndim != 1 or zs.size == 0 or not np.all(np.isfinite(zs)):
        raise ConfigError("track.support_positions", support_positions, "a non-empty list of finite positions in m")
    order = np.argsort(zs)
    s = zs[order]
    if np.any(np.diff(s) <= 0):
        raise ConfigError("track.support_positions", support_positions, "distinct support positions")
    mid = 0.5 * (s[1:] + s[:-1])
    lo = np.concatenate([[s[0] - spacing / 2], mid])
    hi = np.concatenate([mid, [s[-1] + spacing / 2]])
    return order, lo, hi


def tributary_preloads(
    reaction: Callable[[NDArray], NDArray], support_positions: ArrayLike, spacing: float = SPAN,
    breakpoints: ArrayLike = (),
) -> NDArray:
    """Wheel-induced load per support P_f = integral over its cell of the reaction per length (eq. 4.9).

    Each support takes the rail from half way to its left neighbour to half way to its right one
    (the outermost ones d/2 beyond), which for spacing d is Fig. 4.8: above a sleeper, support 0
    takes [-d/2, d/2]; at mid-span, support n takes [(n-1)d, nd]. Cells are split at
    ``breakpoints`` for 24-point Gauss quadrature.

    Parameters
    ----------
    reaction : callable
        Reaction per length F(u(z))/d (N/m) of positions z (m), vectorised.
    support_positions : array_like, shape (N,)
        Distinct support positions (m), any order.
    spacing : float, optional
        d (m), for the outer cells.
    breakpoints : array_like, optional
        Positions where the reaction has kinks (m): the wheel positions, where u''' jumps.

    Returns
    -------
    ndarray, shape (N,)
        P_f (N), in the order of ``support_positions``.
    """
    order, lo, hi = _cells(support_positions, spacing)
    cuts = np.sort(np.asarray(breakpoints, dtype=float))
    # sub-interval edges per cell: the cell limits plus the cuts that fall inside (vectorised)
    edges = np.concatenate([np.broadcast_to(lo[:, None], (lo.size, 1)),
                            np.clip(np.broadcast_to(cuts, (lo.size, cuts.size)), lo[:, None], hi[:, None]),
                            hi[:, None]], axis=1)
    a, b = edges[:, :-1], edges[:, 1:]
    half = 0.5 * (b - a)
    nodes = (0.5 * (a + b))[..., None] + half[..., None] * _GAUSS_T
    pf = np.sum(half * np.sum(_GAUSS_W * reaction(nodes), axis=-1), axis=-1)
    out = np.empty_like(pf)
    out[order] = pf
    return out


def equal_deflection_modulus(
    load: float, deflection: float, bending_stiffness: float = RAIL_BENDING_STIFFNESS,
) -> float:
    """Modulus k whose single-load Winkler deflection u(0) = P beta/(2k) equals ``deflection`` (eq. 4.8).

    Parameters
    ----------
    load : float
        P (N, > 0).
    deflection : float
        u(0) (m, > 0), e.g. of the exact non-linear solution.
    bending_stiffness : float, optional
        EI (N m^2).

    Returns
    -------
    float
        k (N/m^2).
    """
    p = _positive("load", load)
    u0 = _positive("deflection", deflection)
    return float((p / (2 * u0 * (4 * bending_stiffness) ** 0.25)) ** (4 / 3))


def equivalent_linear_modulus(
    wheel_positions: ArrayLike,
    wheel_loads: ArrayLike,
    foundation: SeriesFoundation,
    spacing: float = SPAN,
    bending_stiffness: float = RAIL_BENDING_STIFFNESS,
    fit_half_length: float | None = None,
    points: int = 2801,
) -> float:
    """Modulus k minimising integral_{c-L}^{c+L} (k u - F_nl(u)/d)^2 dz, u from eq. 7.4 (eq. 7.6).

    c is the centre of the wheel group. Bounded scalar search in log k over 1e5..1e10 N/m^2.

    Parameters
    ----------
    wheel_positions, wheel_loads : array_like, shape (W,)
        z_j (m) and P_j (N).
    foundation : SeriesFoundation
        Non-linear law F_nl(u) of one support (N, m).
    spacing : float, optional
        d (m).
    bending_stiffness : float, optional
        EI (N m^2).
    fit_half_length : float, optional
        L (m); must reach past the outer wheels. Default max(7 m, 3.4 m beyond the outer wheels):
        the thesis's 7 m for its four wheels at +-1.8 and +-3.6 m.
    points : int, optional
        Trapezoidal points of the integral.

    Returns
    -------
    float
        k (N/m^2).
    """
    zw, pw = _wheels(wheel_positions, wheel_loads)
    d = _positive("track.preload.spacing", spacing)
    c = 0.5 * (zw[0] + zw[-1])
    if fit_half_length is None:
        fit_half_length = max(7.0, zw[-1] - c + 3.4)
    half = _positive("track.preload.fit_half_length", fit_half_length)
    if half <= zw[-1] - c:
        expected = f"more than half the wheel group's extent ({zw[-1] - c:g} m)"
        raise ConfigError("track.preload.fit_half_length", fit_half_length, expected)
    z = np.linspace(c - half, c + half, points)
    w = np.full(points, z[1] - z[0])
    w[[0, -1]] *= 0.5

    def objective(logk: float) -> float:
        k = np.exp(logk)
        u = winkler_deflection(z, zw, pw, k, bending_stiffness)
        return float(np.sum(w * (k * u - foundation.load(u) / d) ** 2))

    from scipy.optimize import minimize_scalar

    res = minimize_scalar(objective, bounds=(np.log(1e5), np.log(1e10)), method="bounded", options={"xatol": 1e-7})
    return float(np.exp(res.x))


def _symmetrised(values: NDArray, supports: NDArray, wheels: NDArray, loads: NDArray) -> NDArray:
    """Average mirror-image supports when the wheels are symmetric about their centre.

    The exact static solution then is symmetric; this removes the round-off asymmetry of the
    numerical one, so a symmetric loaded track stays exactly symmetric (solvers fold such tracks).
    """
    c = 0.5 * (wheels[0] + wheels[-1])
    if not (np.allclose(wheels - c, -(wheels - c)[::-1], rtol=0, atol=1e-9) and np.array_equal(loads, loads[::-1])):
        return values
    keys = np.round((supports - c) / 1e-9).astype(np.int64)
    lookup = {key: i for i, key in enumerate(keys)}
    mirror = np.array([lookup.get(-key, i) for i, key in enumerate(keys)])
    return 0.5 * (values + values[mirror])


@dataclass(frozen=True)
class SupportPreloads:
    """Static state of the loaded track (:func:`support_preloads`, :func:`uniform_foundation_preload`).

    Per support (order of ``support_positions``, m): ``foundation_load`` P_f, ``pad_preload`` and
    ``ballast_preload`` (N, eq. 4.10). On ``positions`` (m): ``deflection`` (m) and ``reaction``
    (N/m). ``equivalent_modulus`` (N/m^2): the eq. 7.6 fit (``method`` "uniform", the loaded
    continuous foundation: the modulus it used, eq. 4.8 or 7.6). ``load_balance`` (-): sum of P_f over
    the supports / sum of wheel loads (uniform: integral of the reaction / sum of wheel loads).
    """

    method: str
    support_positions: NDArray
    foundation_load: NDArray
    pad_preload: NDArray
    ballast_preload: NDArray
    positions: NDArray
    deflection: NDArray
    reaction: NDArray
    equivalent_modulus: float
    load_balance: float


def support_preloads(
    wheel_positions: ArrayLike,
    wheel_loads: ArrayLike,
    support_positions: ArrayLike,
    foundation: SeriesFoundation,
    spacing: float = SPAN,
    method: Literal["exact", "equivalent_linear"] = "exact",
    domain_length: float = 8.0,
    bending_stiffness: float = RAIL_BENDING_STIFFNESS,
    fit_half_length: float | None = None,
    grid_step: float = 0.01,
) -> SupportPreloads:
    """Pad and ballast preloads at every support under static wheel loads (eq. 4.5-4.10, 7.4-7.6).

    ``method="exact"``: the beam on the non-linear foundation (:func:`solve_static_beam`, far ends
    ``domain_length`` beyond the outer wheels). ``"equivalent_linear"``: the deflection of the
    eq. 7.6 equivalent linear foundation, with the reaction from the non-linear law at that
    deflection (it carries only about 96 % of the loads). Either way P_f by eq. 4.9. The dynamic
    stiffnesses follow from the pad and ballast laws at these preloads.

    Parameters
    ----------
    wheel_positions, wheel_loads : array_like, shape (W,)
        z_j (m) and P_j (N); wheels must stand on the modelled track (within d/2 of its outer
        supports).
    support_positions : array_like, shape (N,)
        Support positions (m).
    foundation : SeriesFoundation
        Law of one support.
    spacing : float, optional
        d (m).
    method : {"exact", "equivalent_linear"}, optional
    domain_length : float, optional
        L (m), see :func:`solve_static_beam`.
    bending_stiffness : float, optional
        EI (N m^2).
    fit_half_length : float, optional
        L of the eq. 7.6 fit (m), see :func:`equivalent_linear_modulus`.
    grid_step : float, optional
        Step of the output grid ``positions`` (m).

    Returns
    -------
    SupportPreloads
    """
    zw, pw = _wheels(wheel_positions, wheel_loads)
    d = _positive("track.preload.spacing", spacing)
    _positive("track.preload.domain_length", domain_length)
    if method not in ("exact", "equivalent_linear"):
        raise ConfigError("track.preload.method", method, "'exact' or 'equivalent_linear'")
    zs = np.atleast_1d(np.asarray(support_positions, dtype=float))
    if zs.size and np.all(np.isfinite(zs)) and (zw[0] < zs.min() - d / 2 or zw[-1] > zs.max() + d / 2):
        expected = f"positions on the modelled track, {zs.min() - d / 2:g} to {zs.max() + d / 2:g} m"
        raise ConfigError("vehicle.wheel_positions", list(zw), expected)
    modulus = equivalent_linear_modulus(zw, pw, foundation, d, bending_stiffness, fit_half_length)
    if method == "exact":
        solution = solve_static_beam(zw, pw, foundation, d, bending_stiffness, domain_length)
        lo, hi = solution.domain
        reaction = solution.reaction
        deflection = solution.deflection
    else:
        lo, hi = zw[0] - domain_length, zw[-1] + domain_length

        def deflection(z):
            return winkler_deflection(z, zw, pw, modulus, bending_stiffness)

        def reaction(z):
            return foundation.load(deflection(z)) / d
    pf = _symmetrised(tributary_preloads(reaction, zs, d, breakpoints=zw), zs, zw, pw)
    pad, ballast = initial_preloads(pf, foundation.clip_load, foundation.rail_weight, foundation.sleeper_weight)
    grid = np.arange(lo, hi + 0.5 * grid_step, grid_step)
    return SupportPreloads(
        method, zs, pf, pad, ballast, grid, deflection(grid), reaction(grid), modulus, float(pf.sum() / pw.sum()),
    )


def uniform_foundation_preload(
    wheel_positions: ArrayLike,
    wheel_loads: ArrayLike,
    foundation: SeriesFoundation,
    spacing: float = SPAN,
    at: float = 0.0,
    domain_length: float = 8.0,
    bending_stiffness: float = RAIL_BENDING_STIFFNESS,
    fit_half_length: float | None = None,
    grid_step: float = 0.01,
) -> SupportPreloads:
    """Preload of a loaded continuous foundation made uniform (eq. 4.7-4.8, 7.4-7.6, 4.10).

    The rail rests on the equivalent linear foundation of modulus k: for one wheel the
    equal-deflection modulus of eq. 4.8 (u(0) from the exact non-linear solution,
    :func:`solve_static_beam` with ``domain_length``), for several the eq. 7.6 fit. The wheel
    nearest ``at`` defines the uniform foundation: its support load is the non-linear law at the
    linear deflection there, P_f = F(u(z_w)) (as the thesis's equivalent-linear method takes its
    reactions), and the pad and ballast preloads follow by eq. 4.10.

    Parameters
    ----------
    wheel_positions, wheel_loads : array_like, shape (W,)
        z_j (m) and P_j (N).
    foundation : SeriesFoundation
        Law of one support.
    spacing : float, optional
        d (m).
    at : float, optional
        The excitation point (m).
    domain_length : float, optional
        L (m): exact solve for one wheel, and the grid's reach beyond the outer wheels.
    bending_stiffness : float, optional
        EI (N m^2).
    fit_half_length : float, optional
        L of the eq. 7.6 fit (m).
    grid_step : float, optional
        Step of the output grid (m).

    Returns
    -------
    SupportPreloads
        One "support", at z_w; ``deflection`` / ``reaction`` are the linear deflection (m) and
        F(u)/d (N/m) on the grid, ``equivalent_modulus`` is k (N/m^2) and ``load_balance`` the
        integral of F(u)/d over the grid / sum of the loads (-).
    """
    zw, pw = _wheels(wheel_positions, wheel_loads)
    d = _positive("track.preload.spacing", spacing)
    length = _positive("track.preload.domain_length", domain_length)
    if zw.size == 1:
        exact = solve_static_beam(zw, pw, foundation, d, bending_stiffness, length)
        modulus = equal_deflection_modulus(float(pw[0]), float(exact.deflection(zw[0])), bending_stiffness)
    else:
        modulus = equivalent_linear_modulus(zw, pw, foundation, d, bending_stiffness, fit_half_length)
    wheel = float(zw[int(np.argmin(np.abs(zw - at)))])
    pf = foundation.load(winkler_deflection(np.array([wheel]), zw, pw, modulus, bending_stiffness))
    pad, ballast = initial_preloads(pf, foundation.clip_load, foundation.rail_weight, foundation.sleeper_weight)
    grid = np.arange(zw[0] - length, zw[-1] + length + 0.5 * grid_step, grid_step)
    u = winkler_deflection(grid, zw, pw, modulus, bending_stiffness)
    reaction = foundation.load(u) / d
    weights = np.full(grid.size, grid_step)
    weights[[0, -1]] *= 0.5
    balance = float(np.sum(weights * reaction) / pw.sum())
    return SupportPreloads("uniform", np.array([wheel]), pf, pad, ballast, grid, u, reaction, modulus, balance)
