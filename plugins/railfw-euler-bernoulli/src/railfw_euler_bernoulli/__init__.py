"""Euler-Bernoulli rail for railfw: a third-party rail plugin with closed-form waves and Green's function.

Installing the distribution registers :class:`~railfw_euler_bernoulli.rail.EulerBernoulliRail`
as ``euler_bernoulli`` in the ``railfw.rails`` entry-point group; select it with
``rail.model=euler_bernoulli``.
"""

from __future__ import annotations

__version__ = "0.3.0"

from railfw_euler_bernoulli.rail import EulerBernoulliRail  # noqa: E402

__all__ = ["__version__", "EulerBernoulliRail"]
