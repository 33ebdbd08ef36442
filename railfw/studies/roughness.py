"""Roughness response: one excited wheel at z = 0 on the track with the other wheels on it (thesis 5.4, 6.1, 8.3).

The roughness r (relative displacement of wheel and rail) drives the contact of the wheel at the
excitation point. Per unit roughness the contact force is F = -r/(alpha_W + alpha_C + alpha_R)
(eq. 5.7, 6.1, 8.6), alpha_R the rail's point receptance of the track with every passive wheel
on it (eq. 6.28, 7.10); the rail then moves alpha_R F at the contact (and its transfer receptance
times F along it), the wheel -alpha_W F, the sleeper beneath its pad accordingly.

Config: ``rail``, ``track`` (``track.preload.*`` with loads), ``frequency``, ``solver``, ``n_jobs``,
``vehicle.*`` (the wheel model and contact of the excited wheel are those of all wheels; the
excited wheel is the one listed at z = 0, else an unloaded wheel there), and

- ``study.excitation``: ``midspan`` | ``sleeper`` (where the excited wheel stands);
- ``study.positions``: rail positions (m from the contact) for ``rail_transfer_response``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw.assembly import vehicle as vehicle_config
from railfw.assembly.frequency import frequency_axis, warn_outside_validity
from railfw.assembly.track import build_track
from railfw.errors import ConfigError
from railfw.interfaces import Study, WheelModel
from railfw.kernels.peaks import level_db
from railfw.kernels.wheels import roughness_contact_force
from railfw.solvers import TrackProblem, TrackSolver, WaveScatteringSolver, solver_for
from railfw.studies import engine
from railfw.studies.dataset import data_array
from railfw.studies.wheels import vehicle_attrs

__all__ = ["RoughnessResponseStudy", "RoughnessPlan"]


@dataclass(frozen=True)
class RoughnessPlan:
    """A validated roughness-response computation."""

    problem: TrackProblem
    frequency: NDArray
    positions: NDArray
    excitation: str
    n_jobs: int
    solver: TrackSolver
    wheel: WheelModel
    contact_stiffness: float
    wheels: Any
    preload: Any


class RoughnessResponseStudy(Study):
    """Contact force and rail, wheel and sleeper responses per unit roughness at one wheel."""

    name: ClassVar[str] = "roughness_response"
    description: ClassVar[str] = "contact force and rail/wheel/sleeper response per unit roughness (eq. 5.7, 6.1, 8.6)"
    config_keys: ClassVar[tuple[str, ...]] = ("name", "excitation", "positions")

    def prepare(self, cfg: Mapping[str, Any]) -> RoughnessPlan:
        """Check what the study reads and assemble the track with its passive wheels; computes nothing."""
        excitation = str(cfg["study"].get("excitation"))
        problem = build_track(cfg["rail"], cfg["track"], excitation)
        wheels = vehicle_config.wheels(cfg)
        if wheels.model is None:
            raise ConfigError("vehicle.wheel.model", vehicle_config.NO_WHEEL_MODEL,
                              "the roughness_response study needs a wheel model for the excited wheel "
                              "(e.g. simple, modal, rigid)")
        from railfw.assembly.preload import loaded_problem, preload_settings

        settings = preload_settings(cfg["track"])
        state = None
        if wheels.preloads:
            problem, state = loaded_problem(problem, wheels, settings)
        attached = vehicle_config.attachments(wheels, problem)
        if attached is not None:
            problem = replace(problem, attachments=attached)
        excited = np.flatnonzero(wheels.excited)
        load = wheels.load_of(excited) if excited.size else np.array([np.nan])
        contact_stiffness = float(wheels.contact.stiffness_at(load)[0])
        frequency = frequency_axis(cfg["frequency"])
        positions = np.unique(np.round(engine.requested_positions(cfg["study"]), 9))
        options = engine.solver_options(cfg)
        if options["far_field"] == "free":
            engine.check_coverage(problem, {"study.positions": positions})
        chosen = solver_for(problem, **options)
        if isinstance(chosen, WaveScatteringSolver):
            chosen.outer_ports = False
        warn_outside_validity(problem.rail, frequency)
        return RoughnessPlan(problem, frequency, positions, excitation, engine.n_jobs(cfg), chosen,
                             wheels.model, contact_stiffness, wheels, state)

    def compute(self, plan: RoughnessPlan, progress: bool = False) -> xr.Dataset:
        """Solve the track once (unit force at the contact) and scale every response by the contact force."""
        problem, frequency = plan.problem, plan.frequency
        response = engine.solve_track(problem, frequency, plan.positions, plan.n_jobs, plan.solver, progress,
                                      supports=np.array([engine.nearest_support(problem)]))
        omega = 2 * np.pi * frequency
        rail = response.point[:, 0]
        wheel = np.asarray(plan.wheel.receptance(omega), dtype=complex)
        contact = 1.0 / plan.contact_stiffness
        force = roughness_contact_force(wheel, contact, rail)
        ds = xr.Dataset(coords={
            "frequency": data_array(frequency, ("frequency",), "Hz", "frequency"),
            "position": data_array(plan.positions, ("position",), "m", "distance along the rail from the contact"),
        })
        ds["contact_force"] = data_array(force, ("frequency",), "N/m",
                                         "contact force per unit roughness F/r (eq. 5.7, 8.6)")
        ds["receptance"] = data_array(rail, ("frequency",), "m/N",
                                      "rail point receptance at the contact, with the other wheels on the rail")
        ds["wheel_receptance"] = data_array(wheel, ("frequency",), "m/N",
                                            f"wheel point receptance alpha_W ({plan.wheel.name} wheel)")
        ds["contact_receptance"] = data_array(contact, (), "m/N", "contact spring receptance alpha_C = 1/K_H")
        ds["receptance_sum"] = data_array(wheel + contact + rail, ("frequency",), "m/N",
                                          "alpha_W + alpha_C + alpha_R (Fig. 6.6)")
        ds["rail_response"] = data_array(rail * force, ("frequency",), "1",
                                         "rail displacement at the contact per unit roughness")
        ds["wheel_response"] = data_array(-wheel * force, ("frequency",), "1",
                                          "wheel displacement at the contact per unit roughness")
        ds["rail_transfer_response"] = data_array(
            (response.transfer * force[:, None]).T, ("position", "frequency"), "1",
            "rail displacement along the rail per unit roughness")
        sleeper = engine.sleeper_receptance(problem, frequency, response)
        if sleeper is not None:
            ds["sleeper_response"] = data_array(
                sleeper * force, ("frequency",), "1",
                "sleeper displacement per unit roughness (sleeper nearest the contact)")
        attached = problem.attachments
        if attached is not None and response.attachment_displacement is not None:
            z = attached.dynamic_stiffness(omega)
            passive = -np.einsum("fwij,fwj->fwi", z, response.attachment_displacement)[:, :, 0] * force[:, None]
            ds.coords["wheel_position"] = data_array(attached.positions, ("wheel",), "m",
                                                     "passive wheel position from the contact")
            ds["passive_wheel_force"] = data_array(
                passive.T, ("wheel", "frequency"), "N/m",
                "force of each passive wheel on the rail per unit roughness (eq. 8.5)")
        elif attached is not None:
            raise RuntimeError(f"{type(plan.solver).__name__} returned no displacements at the wheels")
        low, high = problem.rail.valid_frequency_range
        ds.attrs.update(
            study=self.name, rail_model=problem.rail.name, support=problem.support, excitation=plan.excitation,
            num_supports=int(problem.positions.size) if problem.support == "discrete" else 0,
            spacing=float(problem.spacing), contact_stiffness=plan.contact_stiffness,
            rail_valid_frequency_range=f"{low:g}-{high:g} Hz", solver=type(plan.solver).__name__,
            **vehicle_attrs(plan.wheels),
        )
        return ds

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """Peak contact force per unit roughness (and its frequency) and its level at the peak, dB re 1 N/m."""
        frequency = dataset["frequency"].values
        magnitude = np.abs(dataset["contact_force"].values)
        finite = np.isfinite(magnitude)
        if not finite.any():
            return {}
        top = int(np.argmax(np.where(finite, magnitude, -np.inf)))
        metrics = {
            "max_contact_force": float(magnitude[top]),
            "max_contact_force_frequency": float(frequency[top]),
            "max_contact_force_db": float(level_db(magnitude[top : top + 1])[0]),
            "mean_contact_force_db": float(np.mean(level_db(magnitude[finite]))),
        }
        return {k: v for k, v in metrics.items() if np.isfinite(v)}
