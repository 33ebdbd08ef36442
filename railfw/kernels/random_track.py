"""Random track: the thesis's support-variable distribution, its samplers and the random layouts (ch. 5).

Pure functions of arrays (docs/theory/random_track.md):

- the density p(x) = 2 sin^2(pi x) on [0, 1] (eq. 5.1), scaled to [lo, hi]; CDF
  P(x) = x - sin(2 pi x) / (2 pi); mean (lo + hi) / 2, standard deviation
  (hi - lo) sqrt(1/12 - 1/(2 pi^2)) = 0.1808 (hi - lo);
- exact inverse-CDF sampling (default) and the thesis's table method (sec. 5.2): a table of M
  values x_i = P^-1((i - 1/2) / M), drawn by uniformly distributed random indices;
- one random stream per sample and variable, ``SeedSequence(seed, spawn_key=(k, j))``, so sample
  k is the same whatever the sample count, chunking or number of processes;
- the layout of one random track: spacings cumulated outwards from the excitation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "SIN2_STD_FACTOR", "sin2_pdf", "sin2_cdf", "sin2_ppf", "Sin2", "table", "draw", "sample_stream",
    "random_positions", "VARIABLES",
]

#: standard deviation of the 2 sin^2(pi x) distribution on [lo, hi], per unit width: sqrt(1/12 - 1/(2 pi^2))
SIN2_STD_FACTOR = float(np.sqrt(1.0 / 12.0 - 1.0 / (2.0 * np.pi**2)))
#: the random variables of a track, in the order of their streams (spawn_key (k, j))
VARIABLES: tuple[str, ...] = ("spacing", "ballast_factor", "pad_factor", "mass_factor")


def sin2_pdf(x: ArrayLike) -> NDArray[np.float64]:
    """Density p(x) = 2 sin^2(pi x) on [0, 1], 0 outside (eq. 5.1).

    Parameters
    ----------
    x : array_like
        Normalised variable (-).

    Returns
    -------
    ndarray, shape of ``x``
        p(x) (-).
    """
    x = np.asarray(x, dtype=float)
    return np.where((x >= 0) & (x <= 1), 2.0 * np.sin(np.pi * x) ** 2, 0.0)


def sin2_cdf(x: ArrayLike) -> NDArray[np.float64]:
    """Distribution function P(x) = x - sin(2 pi x) / (2 pi) (in [0, 1], shape of ``x``) of the normalised
    variable ``x`` (-, array_like) on [0, 1]; 0 below, 1 above."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return x - np.sin(2.0 * np.pi * x) / (2.0 * np.pi)


def sin2_ppf(u: ArrayLike) -> NDArray[np.float64]:
    """The exact inverse of :func:`sin2_cdf`: x in [0, 1] with P(x) = u.

    P is strictly increasing, so bisection on [0, 1] converges to the double-precision grid
    (60 halvings, vectorised over ``u``); P(sin2_ppf(u)) = u to about 1e-16.

    Parameters
    ----------
    u : array_like
        Probabilities in [0, 1].

    Returns
    -------
    ndarray, shape of ``u``
        x in [0, 1] (-).
    """
    u = np.asarray(u, dtype=float)
    low, high = np.zeros_like(u), np.ones_like(u)
    for _ in range(60):
        mid = 0.5 * (low + high)
        below = sin2_cdf(mid) < u
        low, high = np.where(below, mid, low), np.where(below, high, mid)
    return 0.5 * (low + high)


@dataclass(frozen=True)
class Sin2:
    """The 2 sin^2 distribution on [lo, hi] (same units as lo, hi); zero width gives the constant lo.

    Parameters
    ----------
    lo, hi : float
        Bounds of the variable (its own unit, e.g. m for a spacing, - for a factor).
    """

    lo: float
    hi: float

    def ppf(self, u: ArrayLike) -> NDArray[np.float64]:
        """Inverse CDF: values in [lo, hi] (unit of lo and hi) at probabilities ``u`` in [0, 1] (array_like)."""
        return self.lo + (self.hi - self.lo) * sin2_ppf(u)

    def mean(self) -> float:
        """(lo + hi) / 2."""
        return 0.5 * (self.lo + self.hi)

    def std(self) -> float:
        """0.1808 (hi - lo)."""
        return SIN2_STD_FACTOR * (self.hi - self.lo)

    def support(self) -> tuple[float, float]:
        """(lo, hi)."""
        return self.lo, self.hi


def table(ppf: Callable[[NDArray], NDArray], size: int) -> NDArray[np.float64]:
    """The thesis's sampling table (sec. 5.2): ``size`` values ppf((i - 1/2) / size), i = 1 .. size.

    Dividing the range of P into ``size`` equal steps and taking the x of each step's middle keeps
    the endpoints (density zero) out of the table.

    Parameters
    ----------
    ppf : callable
        Inverse CDF, probabilities -> values.
    size : int
        Table length M.

    Returns
    -------
    ndarray, shape (size,)
        Table values, unit of the variable.
    """
    return np.asarray(ppf((np.arange(size) + 0.5) / size), dtype=float)


def draw(
    ppf: Callable[[NDArray], NDArray], rng: np.random.Generator, count: int, method: str = "inverse_cdf",
    table_size: int = 100,
) -> NDArray[np.float64]:
    """``count`` draws of the distribution with inverse CDF ``ppf``.

    Parameters
    ----------
    ppf : callable
        Inverse CDF, probabilities -> values.
    rng : numpy.random.Generator
        The variable's stream (:func:`sample_stream`).
    count : int
        Number of draws.
    method : {"inverse_cdf", "table"}, optional
        ``inverse_cdf``: ppf(U), U uniform on [0, 1) (exact); ``table``: uniformly random entries of
        :func:`table` (the thesis's method, sec. 5.2; its distribution is the table's).
    table_size : int, optional
        M for ``table``.

    Returns
    -------
    ndarray, shape (count,)
        Draws, unit of the variable.
    """
    if method == "inverse_cdf":
        return np.asarray(ppf(rng.random(count)), dtype=float)
    if method == "table":
        return table(ppf, table_size)[rng.integers(0, table_size, size=count)]
    raise ValueError(f"method={method!r}: expected 'inverse_cdf' or 'table'")


def sample_stream(seed: int, sample: int, variable: str) -> np.random.Generator:
    """The random generator of ``variable`` in sample ``sample``.

    ``SeedSequence(seed, spawn_key=(sample, j))``, j the index of ``variable`` in :data:`VARIABLES`:
    the j-th child of the k-th child of ``SeedSequence(seed)``, independent of how many samples are
    drawn or where (docs/theory/random_track.md).

    Parameters
    ----------
    seed : int
        The study's seed.
    sample : int
        Sample index k.
    variable : str
        One of :data:`VARIABLES`.

    Returns
    -------
    numpy.random.Generator
        PCG64 generator.
    """
    key = (int(sample), VARIABLES.index(variable))
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(int(seed), spawn_key=key)))


def random_positions(spacings: ArrayLike, excitation: str) -> NDArray[np.float64]:
    """Ascending support positions from N - 1 spacings, cumulated outwards from the excitation (ch. 5).

    ``midspan`` (N even): the middle spacing s_c straddles the excitation, supports at -s_c/2 and
    s_c/2, and the spacings before / after it are cumulated outwards to the left / right.
    ``sleeper`` (N odd): a support at 0 and the first / second half of the spacings cumulated to
    the left / right. Uniform spacings d give the uniform layouts of
    :func:`railfw.assembly.track.support_positions` (to round-off).

    Parameters
    ----------
    spacings : array_like, shape (N - 1,)
        Spacings (m), in layout order.
    excitation : {"midspan", "sleeper"}
        Where z = 0 lies.

    Returns
    -------
    ndarray, shape (N,)
        Support positions (m from the excitation), ascending.
    """
    s = np.asarray(spacings, dtype=float)
    if excitation == "midspan":
        if s.size % 2 == 0:
            raise ValueError("midspan layout needs an odd number of spacings (even N)")
        half = s.size // 2
        centre = 0.5 * s[half]
        right = centre + np.concatenate([[0.0], np.cumsum(s[half + 1:])])
        left = -centre - np.concatenate([[0.0], np.cumsum(s[:half][::-1])])
    elif excitation == "sleeper":
        if s.size % 2:
            raise ValueError("sleeper layout needs an even number of spacings (odd N)")
        half = s.size // 2
        right = np.concatenate([[0.0], np.cumsum(s[half:])])
        left = -np.cumsum(s[:half][::-1])
    else:
        raise ValueError(f"excitation={excitation!r}: expected 'midspan' or 'sleeper'")
    return np.concatenate([left[::-1], right])
