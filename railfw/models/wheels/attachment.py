"""The wheels as point impedances on the rail: the attachment law the solvers see (eq. 6.24-6.25, 6.31)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railfw.interfaces import WheelModel
from railfw.kernels.wheels import wheel_dynamic_stiffness

__all__ = ["WheelAttachmentLaw"]


@dataclass(frozen=True)
class WheelAttachmentLaw:
    """W wheels of one model, each on its own linear contact spring K_H (N/m, (W,)).

    ``dynamic_stiffness(omega)`` returns Z_w = 1/(alpha_W + 1/K_H) (eq. 6.25) as (F, W, 1, 1),
    N/m: one port per wheel, the rail displacement along the rail's excitation direction.
    Picklable (a plain wheel model and an array).
    """

    wheel: WheelModel
    contact_stiffness: NDArray

    def wheel_receptance(self, omega: NDArray) -> NDArray:
        """alpha_W (F,), m/N."""
        return np.asarray(self.wheel.receptance(np.atleast_1d(omega)), dtype=complex)

    def dynamic_stiffness(self, omega: NDArray) -> NDArray:
        alpha_w = self.wheel_receptance(omega)[:, None]
        z = wheel_dynamic_stiffness(alpha_w, 1.0 / np.asarray(self.contact_stiffness, dtype=float)[None, :])
        return z[:, :, None, None]
