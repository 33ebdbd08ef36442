"""Simple wheel: the unsprung mass on a modal spring (thesis eq. 6.9, Fig. 6.4)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from numpy.typing import NDArray

from railfw import params as p
from railfw.interfaces import WheelModel
from railfw.kernels.wheels import simple_wheel_receptance

__all__ = ["SimpleWheel"]


class SimpleWheel(WheelModel):
    """alpha_W = 1/K_M - 1/(M_w omega^2) (eq. 6.9).

    ``vehicle.wheel.mass`` M_w (kg), ``vehicle.wheel.modal_stiffness`` K_M (N/m).
    """

    name: ClassVar[str] = "simple"
    description: ClassVar[str] = "unsprung mass M_w on a modal spring K_M (eq. 6.9; 600 kg, 4.39e9 N/m: zero at 430 Hz)"
    reference: ClassVar[str] = "Wu, thesis 6.2.3, eq. 6.9"
    parameter_names: ClassVar[tuple[str, ...]] = ("mass", "modal_stiffness")
    ignored_parameter_names: ClassVar[tuple[str, ...]] = ("modes", "modes_file")

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        self.mass = p.positive(params, "mass", "vehicle.wheel")
        self.modal_stiffness = p.positive(params, "modal_stiffness", "vehicle.wheel")

    def receptance(self, omega: NDArray) -> NDArray:
        return simple_wheel_receptance(omega, self.mass, self.modal_stiffness)
