"""Wheel variables of the receptance studies (thesis 6.3-6.4, 7.4; docs/theory/wheels.md).

:func:`add_wheels` records the vehicle of a plan and, where passive wheels stand on the rail, the
receptances of the same track without them (``*_unloaded``), the ratio alpha_w / alpha (eq. 6.13),
the interaction forces P_j / F = -Z_j y_j (eq. 6.24, 6.31) and the wheel and contact receptances
(Fig. 6.6). :func:`wheel_metrics` gives the summary metrics that compare sweeps in MLflow.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw.kernels.decay import level_decay_rate
from railfw.solvers.base import TrackResponse
from railfw.studies.dataset import data_array

__all__ = ["add_wheels", "wheel_metrics", "vehicle_attrs"]


def vehicle_attrs(wheels: Any) -> dict[str, Any]:
    """Dataset attributes of a validated :class:`railfw.assembly.vehicle.Wheels`."""
    return {
        "wheel_positions": [float(z) for z in wheels.positions],
        "wheel_loads": [float(f) for f in wheels.loads],
        "wheel_model": wheels.model.name if wheels.model is not None else "none",
        "wheel_preload": "true" if wheels.preloads else "false",
    }


def add_wheels(ds: xr.Dataset, plan: Any, response: TrackResponse, bare: TrackResponse | None) -> None:
    """Vehicle attributes and, with passive wheels, their variables (``bare``: the response without them, or None)."""
    ds.attrs.update(vehicle_attrs(plan.wheels))
    attached = plan.problem.attachments
    if attached is None:
        return
    if response.attachment_displacement is None:
        raise RuntimeError(f"{type(plan.solver).__name__} returned no displacements at the wheels")
    frequency, positions = plan.frequency, plan.positions
    omega = 2 * np.pi * frequency
    if bare is not None:
        units, name = ds["receptance"].attrs["units"], ds["receptance"].attrs["long_name"]
        point = bare.point[:, 0]
        ds["receptance_unloaded"] = data_array(point, ("frequency",), units, f"{name}, the same track without wheels")
        ds["transfer_receptance_unloaded"] = data_array(
            bare.transfer.T, ("position", "frequency"), units, f"transfer {name}, the same track without wheels")
        index = int(np.argmin(np.abs(positions - plan.decay_distance)))
        ds["decay_rate_unloaded"] = data_array(
            level_decay_rate(point, bare.transfer[:, index], plan.decay_distance), ("frequency",), "dB/m",
            f"decay rate over {plan.decay_distance:g} m, the same track without wheels")
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = response.point[:, 0] / point
        ds["receptance_ratio"] = data_array(ratio, ("frequency",), "1",
                                            "point receptance with the wheels / without them (eq. 6.13)")
    z = attached.dynamic_stiffness(omega)  # (F, W, 1, 1)
    force = -np.einsum("fwij,fwj->fwi", z, response.attachment_displacement)[:, :, 0]  # (F, W)
    ds.coords["wheel_position"] = data_array(attached.positions, ("wheel",), "m",
                                             "passive wheel position from the excitation point")
    ds["interaction_force"] = data_array(
        force.T, ("wheel", "frequency"), "1",
        "wheel/rail interaction force per unit excitation force P/F, positive in the direction of F (eq. 6.24)")
    law = attached.law
    ds["wheel_receptance"] = data_array(law.wheel_receptance(omega), ("frequency",), "m/N",
                                        f"wheel point receptance alpha_W at the contact ({law.wheel.name} wheel)")
    ds["contact_receptance"] = data_array(1.0 / np.asarray(law.contact_stiffness, dtype=float), ("wheel",), "m/N",
                                          "contact spring receptance alpha_C = 1/K_H")


def _peak(frequency: NDArray, values: NDArray) -> tuple[float, float] | None:
    finite = np.isfinite(values)
    if not finite.any():
        return None
    top = int(np.argmax(np.where(finite, values, -np.inf)))
    return float(values[top]), float(frequency[top])


def wheel_metrics(dataset: xr.Dataset) -> dict[str, float]:
    """max |alpha_w/alpha|, max |P/F| and the largest decay-rate increase by the wheels, with their frequencies."""
    metrics: dict[str, float] = {}
    frequency = dataset["frequency"].values
    series = {
        "receptance_ratio": lambda ds: np.abs(ds["receptance_ratio"].values),
        "interaction_force": lambda ds: np.abs(ds["interaction_force"].values).max(axis=0),
        "decay_rate_increase": lambda ds: ds["decay_rate"].values - ds["decay_rate_unloaded"].values,
    }
    needs = {"receptance_ratio": "receptance_ratio", "interaction_force": "interaction_force",
             "decay_rate_increase": "decay_rate_unloaded"}
    for label, values in series.items():
        if needs[label] not in dataset or dataset[needs[label]].ndim != (2 if label == "interaction_force" else 1):
            continue
        found = _peak(frequency, values(dataset))
        if found is not None:
            metrics[f"max_{label}"], metrics[f"max_{label}_frequency"] = found
    return metrics
