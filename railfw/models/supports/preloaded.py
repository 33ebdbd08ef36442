"""Preload-dependent pad-sleeper-ballast support law (thesis ch. 4.2-4.4, 7.2; eq. 4.1-4.10, 4.14).

The dynamics are those of the linear pad-sleeper-ballast support (eq. 4.14), unchanged; what the
static wheel loads change is each support's pad and ballast stiffness. This law turns per-support
preloads into :class:`~railfw.interfaces.SupportValues` for the existing solvers:

* pad: dynamic stiffness = ratio x PCHIP static stiffness at the pad preload (Table 4.1, 3.6);
* ballast: dynamic Hertz law a_dyn P_b^(1/3), a_dyn = 1.3 x 210e6 / 11000^(1/3);
* the preloads from the static beam on the non-linear foundation
  (:func:`railfw.kernels.static_beam.support_preloads`), whose static ballast law is the soft /
  medium / stiff one.

Far from the wheels this gives the unloaded support, 68.8 MN/m and 151.0 MN/m. See
docs/theory/preload.md.
"""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar, Literal

import numpy as np
from numpy.typing import ArrayLike

from railfw.errors import ConfigError
from railfw.interfaces import SupportValues
from railfw.kernels.preload_laws import (
    CLIP_LOAD,
    RAIL_WEIGHT,
    SLEEPER_WEIGHT,
    HertzBallast,
    PreloadPad,
    SeriesFoundation,
    ballast_dynamic,
    ballast_static,
    initial_preloads,
)
from railfw.kernels.static_beam import (
    RAIL_BENDING_STIFFNESS,
    SupportPreloads,
    support_preloads,
    uniform_foundation_preload,
)
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast

__all__ = ["PreloadedPadSleeperBallast"]


class PreloadedPadSleeperBallast(PadSleeperBallast):
    """Pad-sleeper-ballast whose pad and ballast stiffnesses follow the static preload at each support.

    Parameters (all optional, thesis defaults): ``pad`` a :class:`PreloadPad` (Table 4.1, ratio
    3.6); ``static_ballast`` "soft" | "medium" | "stiff" | a factor | a :class:`HertzBallast` for
    the load-deflection law; ``dynamic_ballast`` the vibration law; the clip load and the rail
    (per span) and half-sleeper weights in N.
    """

    name: ClassVar[str] = "preloaded_pad_sleeper_ballast"
    description: ClassVar[str] = (
        "pad-sleeper-ballast with preload-dependent pad (PCHIP table) and Hertz ballast (eq. 4.1-4.10, 4.14)"
    )
    reference: ClassVar[str] = "Wu, thesis ch. 4.2-4.4 and 7.2, eq. 4.1-4.10, 4.14"

    def __init__(
        self,
        pad: PreloadPad | None = None,
        static_ballast: str | float | HertzBallast = "medium",
        dynamic_ballast: HertzBallast | None = None,
        clip_load: float = CLIP_LOAD,
        rail_weight: float = RAIL_WEIGHT,
        sleeper_weight: float = SLEEPER_WEIGHT,
    ) -> None:
        self.pad = pad if pad is not None else PreloadPad()
        if not isinstance(self.pad, PreloadPad):
            raise ConfigError("track.pad.table", pad, "a PreloadPad (load-stiffness table)")
        static = static_ballast if isinstance(static_ballast, HertzBallast) else ballast_static(static_ballast)
        self.dynamic_ballast = dynamic_ballast if dynamic_ballast is not None else ballast_dynamic()
        self.foundation = SeriesFoundation(self.pad, static, clip_load, rail_weight, sleeper_weight)

    def stiffnesses(self, pad_preload: ArrayLike, ballast_preload: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Dynamic pad and ballast stiffnesses (N/m) at the given preloads (N)."""
        return self.pad.dynamic_stiffness(pad_preload), self.dynamic_ballast.stiffness(ballast_preload)

    def unloaded_stiffnesses(self) -> tuple[float, float]:
        """Dynamic pad and ballast stiffnesses (N/m) under the clip load and the weights only."""
        pad, ballast = initial_preloads(
            0.0, self.foundation.clip_load, self.foundation.rail_weight, self.foundation.sleeper_weight,
        )
        kp, kb = self.stiffnesses(pad, ballast)
        return float(kp), float(kb)

    def preloaded_values(
        self, values: SupportValues, pad_preload: ArrayLike, ballast_preload: ArrayLike, relative: bool = False,
    ) -> SupportValues:
        """``values`` with the pad and ballast stiffnesses of the given per-support preloads.

        Loss factors and sleeper masses are kept; the pad rotational stiffness (b^2 K_p / 12,
        App. A) is scaled with the pad stiffness. ``relative``: the laws give only the stiffening
        k(P)/k(unloaded), applied to the configured values (a lateral rail: the laws are vertical
        data, the lateral pad and ballast stiffen by the same factor -- an assumption, see
        docs/theory/preload.md).
        """
        pad = np.asarray(pad_preload, dtype=float)
        ballast = np.asarray(ballast_preload, dtype=float)
        if pad.shape != (values.count,) or ballast.shape != (values.count,):
            expected = f"one pad and one ballast preload per support ({values.count})"
            raise ConfigError("track.preload", pad.shape, expected)
        kp, kb = self.stiffnesses(pad, ballast)
        if relative:
            kp0, kb0 = self.unloaded_stiffnesses()
            kp = np.broadcast_to(values.pad_stiffness, kp.shape) * (kp / kp0)
            kb = np.broadcast_to(values.ballast_stiffness, kb.shape) * (kb / kb0)
        base = np.broadcast_to(values.pad_stiffness, kp.shape)
        ratio = np.divide(kp, base, out=np.ones_like(kp), where=base > 0)
        return replace(
            values,
            pad_stiffness=kp,
            ballast_stiffness=kb,
            pad_rotational_stiffness=np.asarray(values.pad_rotational_stiffness) * ratio,
        )

    def loaded_values(
        self,
        values: SupportValues,
        support_positions: ArrayLike,
        wheel_positions: ArrayLike,
        wheel_loads: ArrayLike,
        spacing: float,
        method: Literal["exact", "equivalent_linear"] = "exact",
        domain_length: float = 8.0,
        bending_stiffness: float = RAIL_BENDING_STIFFNESS,
        relative: bool = False,
    ) -> tuple[SupportValues, SupportPreloads]:
        """Support values of the track under static wheel loads, with the static solution (``relative``:
        see :meth:`preloaded_values`).

        Positions in m on one axis (e.g. from the excitation point), loads in N; see
        :func:`railfw.kernels.static_beam.support_preloads` for ``method`` and ``domain_length``.
        """
        state = support_preloads(
            wheel_positions, wheel_loads, support_positions, self.foundation, spacing, method,
            domain_length, bending_stiffness,
        )
        return self.preloaded_values(values, state.pad_preload, state.ballast_preload, relative), state

    def uniform_loaded_values(
        self,
        values: SupportValues,
        wheel_positions: ArrayLike,
        wheel_loads: ArrayLike,
        spacing: float,
        at: float = 0.0,
        domain_length: float = 8.0,
        bending_stiffness: float = RAIL_BENDING_STIFFNESS,
        relative: bool = False,
    ) -> tuple[SupportValues, SupportPreloads]:
        """Every support at the preload under the wheel nearest ``at`` (m): the loaded continuous foundation.

        The preload is that of the equivalent linear foundation (eq. 4.8 for one wheel, 7.6 for
        several; :func:`railfw.kernels.static_beam.uniform_foundation_preload`).
        """
        state = uniform_foundation_preload(
            wheel_positions, wheel_loads, self.foundation, spacing, at, domain_length, bending_stiffness,
        )
        ones = np.ones(values.count)
        return self.preloaded_values(
            values, state.pad_preload[0] * ones, state.ballast_preload[0] * ones, relative
        ), state
