"""Rigid wheel: the unsprung mass alone (eq. 6.9 with K_M -> infinity)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from numpy.typing import NDArray

from railfw import params as p
from railfw.interfaces import WheelModel
from railfw.kernels.wheels import rigid_wheel_receptance

__all__ = ["RigidWheel"]


class RigidWheel(WheelModel):
    """alpha_W = -1/(M_w omega^2): ``vehicle.wheel.mass`` M_w (kg)."""

    name: ClassVar[str] = "rigid"
    description: ClassVar[str] = "unsprung mass only, no wheel flexibility (eq. 6.9 without 1/K_M)"
    reference: ClassVar[str] = "Wu, thesis 6.2.3"
    parameter_names: ClassVar[tuple[str, ...]] = ("mass",)
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ("modal_stiffness", "modes", "modes_file")

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        self.mass = p.positive(params, "mass", "vehicle.wheel")

    def receptance(self, omega: NDArray) -> NDArray:
        return rigid_wheel_receptance(omega, self.mass)
