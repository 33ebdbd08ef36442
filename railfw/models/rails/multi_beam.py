"""Multiple beam rail model for lateral vibration (thesis ch. 3, App. B, App. C).

Head and foot are Timoshenko beams in lateral bending with torsion; the web is a continuum of
vertical beams bending laterally between them. q = (v_h, psi_h, theta_h, v_f, psi_f, theta_f);
the matrices are built by :func:`railfw.kernels.multi_beam.multi_beam_section`. Parameters
``rail.*`` in SI units (listed on :class:`MultiBeamRail`).

Presets: :data:`UIC60_LATERAL` (multiple beam I, I_w + 10 %), :data:`UIC60_LATERAL_IW`
(multiple beam II, I_w as is), :data:`UIC60_LATERAL_TUNED` (App. C, Table C1, tuned version).

Model, parameter table and corrections: docs/theory/rail_models.md#multiple-beam-lateral.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw.interfaces import Output, RailModel, SectionMatrices, SupportPort
from railfw.kernels.multi_beam import (
    effective_torsion_constants,
    foot_underside_vector,
    multi_beam_section,
    top_of_head_vector,
)

__all__ = ["MultiBeamRail", "UIC60_LATERAL", "UIC60_LATERAL_IW", "UIC60_LATERAL_TUNED"]

#: Multiple beam I (thesis ch. 3.2.4, docs/theory/rail_models.md): simplified UIC 60, I_w increased by 10 %.
UIC60_LATERAL: dict[str, Any] = {
    "model": "multi_beam",
    "E": 2.1e11,
    "G": 0.77e11,
    "density": 7850.0,
    "loss_factor": 0.01,
    "head_area": 2.847e-3,
    "head_second_moment": 1.264e-6,
    "head_polar_moment": 1.625e-6,
    "head_torsion_constant": 0.9549e-6,
    "foot_area": 2.625e-3,
    "foot_second_moment": 4.921e-6,
    "foot_polar_moment": 4.988e-6,
    "foot_torsion_constant": 0.2471e-6,
    "head_shear_coefficient": 0.85,
    "foot_shear_coefficient": 0.85,
    "web_area": 2.166e-3,
    "web_second_moment": 0.630e-6,
    "web_torsion_constant": 0.2338e-6,
    "web_height": 0.114,
    "head_half_height": 0.0195,
    "foot_half_height": 0.00875,
    "include_web_torsion": True,
}

#: Multiple beam II: as I with the web second moment not increased (I_w = 0.5716e-6).
UIC60_LATERAL_IW: dict[str, Any] = {**UIC60_LATERAL, "web_second_moment": 0.5716e-6}

#: Tuned parameters of App. C (Table C1, "tuned version"); J_h, J_f already include the web, so
#: J_w (kept for reference) is not added.
UIC60_LATERAL_TUNED: dict[str, Any] = {
    **UIC60_LATERAL,
    "web_second_moment": 0.572e-6,
    "web_height": 0.095,
    "head_half_height": 0.024,
    "foot_half_height": 0.014,
    "head_torsion_constant": 1.240e-6,
    "foot_torsion_constant": 0.806e-6,
    "include_web_torsion": False,
}


class MultiBeamRail(RailModel):
    """Lateral vibration of a rail: head and foot Timoshenko beams joined by a web of vertical beams.

    q = (v_h, psi_h, theta_h, v_f, psi_f, theta_f) (eq. 3.5). The external force acts laterally at
    the top of the head (B17); the pad acts at the foot underside (translational port) and through
    its rotational stiffness on theta_f (rotational port), eq. 3.6-3.7, 3.27-3.28.

    Parameters (``rail.*``): ``E``, ``G`` (Pa), ``density`` (kg/m^3), ``loss_factor`` (eta_r, on E
    and G); ``head_area``, ``foot_area``, ``web_area`` (m^2); ``head_second_moment``,
    ``foot_second_moment``, ``head_polar_moment``, ``foot_polar_moment``, ``head_torsion_constant``,
    ``foot_torsion_constant``, ``web_torsion_constant`` (m^4); ``web_second_moment`` (m^4/m);
    ``head_shear_coefficient``, ``foot_shear_coefficient`` (-); ``web_height``,
    ``head_half_height``, ``foot_half_height`` (m); ``include_web_torsion`` (bool: add J_w/3 and
    2 J_w/3 to J_h and J_f). Meanings: docs/theory/rail_models.md#parameters.
    """

    name: ClassVar[str] = "multi_beam"
    description: ClassVar[str] = "multiple beam model, lateral: head/foot Timoshenko beams + web beams (ch. 3)"
    reference: ClassVar[str] = "Wu, thesis ch. 3 and App. B, C"
    direction: ClassVar[str] = "lateral"
    dof_names: ClassVar[tuple[str, ...]] = ("v_h", "psi_h", "theta_h", "v_f", "psi_f", "theta_f")
    parameter_names: ClassVar[tuple[str, ...]] = (
        "E", "G", "density", "loss_factor",
        "head_area", "head_second_moment", "head_polar_moment", "head_torsion_constant",
        "foot_area", "foot_second_moment", "foot_polar_moment", "foot_torsion_constant",
        "head_shear_coefficient", "foot_shear_coefficient",
        "web_area", "web_second_moment", "web_torsion_constant", "web_height",
        "head_half_height", "foot_half_height", "include_web_torsion",
    )
    valid_frequency_range: ClassVar[tuple[float, float]] = (0.0, 5000.0)

    def __init__(self, params: Mapping[str, Any]) -> None:
        super().__init__(params)
        r = "rail"
        self.youngs = p.positive(params, "E", r)
        self.shear = p.positive(params, "G", r)
        self.density = p.positive(params, "density", r)
        self.loss_factor = p.fraction(params, "loss_factor", r)
        self.head_area = p.positive(params, "head_area", r)
        self.head_second_moment = p.positive(params, "head_second_moment", r)
        self.head_polar_moment = p.positive(params, "head_polar_moment", r)
        self.head_torsion_constant = p.positive(params, "head_torsion_constant", r)
        self.foot_area = p.positive(params, "foot_area", r)
        self.foot_second_moment = p.positive(params, "foot_second_moment", r)
        self.foot_polar_moment = p.positive(params, "foot_polar_moment", r)
        self.foot_torsion_constant = p.positive(params, "foot_torsion_constant", r)
        self.head_shear_coefficient = p.positive(params, "head_shear_coefficient", r)
        self.foot_shear_coefficient = p.positive(params, "foot_shear_coefficient", r)
        self.web_area = p.positive(params, "web_area", r)
        self.web_second_moment = p.positive(params, "web_second_moment", r)
        self.include_web_torsion = p.boolean(params, "include_web_torsion", r, default=True)
        if self.include_web_torsion or params.get("web_torsion_constant") is not None:
            self.web_torsion_constant = p.non_negative(params, "web_torsion_constant", r)
        else:  # not needed when the head and foot constants already include the web
            self.web_torsion_constant = 0.0
        self.web_height = p.positive(params, "web_height", r)
        self.head_half_height = p.non_negative(params, "head_half_height", r)
        self.foot_half_height = p.non_negative(params, "foot_half_height", r)

    def complex_moduli(self) -> tuple[complex, complex]:
        """E (1 + i eta_r) and G (1 + i eta_r), Pa."""
        factor = 1 + 1j * self.loss_factor
        return self.youngs * factor, self.shear * factor

    def vertical_bending_stiffness(self) -> None:
        """None: a lateral model states no vertical bending (its second moments are about the vertical axis).

        The static beam under vertical wheel loads then takes ``track.preload.bending_stiffness`` or,
        unset, the UIC 60 value of the thesis (:func:`railfw.assembly.preload.static_bending_stiffness`).
        """
        return None

    def torsion_constants(self) -> tuple[float, float]:
        """Head and foot torsion constants used in D, m^4 (web share added if ``include_web_torsion``)."""
        return effective_torsion_constants(
            self.head_torsion_constant, self.foot_torsion_constant, self.web_torsion_constant, self.include_web_torsion
        )

    def matrices(self, omega: NDArray) -> SectionMatrices:
        youngs, shear = self.complex_moduli()
        head_j, foot_j = self.torsion_constants()
        return SectionMatrices(
            *multi_beam_section(
                youngs, shear, self.density,
                self.head_area, self.head_second_moment, self.head_polar_moment, head_j,
                self.foot_area, self.foot_second_moment, self.foot_polar_moment, foot_j,
                self.head_shear_coefficient, self.foot_shear_coefficient,
                self.web_area, self.web_second_moment, self.web_height,
                self.head_half_height, self.foot_half_height,
            )
        )

    def excitation(self) -> NDArray:
        """Unit lateral force at the top of the head: (1, 0, h_h/2, 0, 0, 0) (eq. 3.18d, B17)."""
        return top_of_head_vector(self.head_half_height)

    def outputs(self) -> tuple[Output, ...]:
        """Point receptance at the top of the head (eq. 3.26), then the cross receptances of Fig. 3.11/3.14."""
        e = np.eye(6)
        group = "cross_receptance"
        return (
            Output(
                "receptance", top_of_head_vector(self.head_half_height),
                "lateral point receptance at the top of the head",
            ),
            Output("head_displacement", e[0], "lateral displacement of the head centre per unit force", "m/N", group),
            Output("head_rotation", e[2], "rotation of the head about the rail axis per unit force", "rad/N", group),
            Output("foot_displacement", e[3], "lateral displacement of the foot centre per unit force", "m/N", group),
            Output("foot_rotation", e[5], "rotation of the foot about the rail axis per unit force", "rad/N", group),
        )

    def support_ports(self) -> tuple[SupportPort, ...]:
        """Pad at the foot underside, b = e4 - (h_f/2) e6, and its rotational stiffness on theta_f (eq. 3.6, 3.27)."""
        return (
            SupportPort("lateral", foot_underside_vector(self.foot_half_height), "translational", 1.0),
            SupportPort("rotation", np.eye(6)[5], "rotational", 0.0),
        )
