"""Preload study: static deflection, per-support preloads and preloaded stiffnesses (thesis ch. 4.3-4.4, 7.2).

The static beam on the non-linear pad-ballast foundation under the wheels of ``vehicle.*``
(:func:`railfw.kernels.static_beam.support_preloads`, eq. 4.5-4.10, 7.4-7.6), the supports'
preloads by eq. 4.9 and their dynamic pad and ballast stiffnesses (Table 4.1 x ratio, eq. 4.1).

Config: ``vehicle.wheel_positions`` / ``wheel_loads`` (at least one wheel), ``track.spacing``,
``track.preload.*`` (:mod:`railfw.assembly.preload`), the rail (``rail.*``: the static beam's bending
stiffness E I is the rail's, :func:`railfw.assembly.preload.static_bending_stiffness`, unless
``track.preload.bending_stiffness`` sets it) and

- ``study.excitations``: support layouts, ``sleeper`` (support n at n d, a support under the
  excitation point z = 0) and / or ``midspan`` (support n at (n - 1/2) d), as in Fig. 4.8;
- ``study.ballast_classes``: static ballast classes solved in turn (null: ``track.preload.ballast``);
- ``study.linear_modulus``: the modulus of the linear foundation set beside the solution (Fig. 4.7,
  7.2-7.3): ``fit`` (eq. 7.6, default) or ``equal_deflection`` (eq. 4.8: its Winkler deflection
  peaks at the solution's largest deflection; needs ``track.preload.method=exact`` for Fig. 4.7).

Supports n = -M ... M cover the whole solved domain (beyond it they are unloaded). Dataset: dims
``ballast_class``, ``excitation``, ``support`` and ``position`` (m, the wheels' axis); the attribute
``bending_stiffness`` (N m^2) records the E I used; see docs/theory/preload.md.

The rail and the ``track.*`` support values are built and checked as by every other study
(:func:`railfw.assembly.track.build_track`), although the static solution reads only the rail's
E I: the pad and ballast stiffnesses of a loaded track follow the preload laws.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw.assembly import vehicle as vehicle_config
from railfw.assembly.layout import layout_kind
from railfw.assembly.preload import PreloadSettings, preload_settings, static_bending_stiffness
from railfw.assembly.track import EXCITATIONS, build_track
from railfw.errors import ConfigError
from railfw.interfaces import Study
from railfw.kernels.preload_laws import BALLAST_STATIC_FACTORS
from railfw.kernels.static_beam import (
    RAIL_BENDING_STIFFNESS,
    SupportPreloads,
    equal_deflection_modulus,
    support_preloads,
    winkler_deflection,
)
from railfw.studies.dataset import data_array

__all__ = ["PreloadStudy", "PreloadPlan", "layout", "LINEAR_MODULI"]

#: ``study.linear_modulus`` choices
LINEAR_MODULI = ("fit", "equal_deflection")


def layout(excitation: str, count: int, spacing: float) -> NDArray:
    """Positions (m) of supports n = -count ... count: n d above a sleeper, (n - 1/2) d at mid-span."""
    n = np.arange(-count, count + 1, dtype=float)
    return (n if excitation == "sleeper" else n - 0.5) * spacing


def _names(study: Mapping[str, Any], key: str, allowed: tuple[str, ...], default: list[str]) -> list[str]:
    raw = study.get(key)
    if raw is None:
        return default
    if isinstance(raw, str) or not isinstance(raw, list | tuple):
        raise ConfigError(f"study.{key}", raw, f"must be a list of {', '.join(allowed)}")
    values = [str(v) for v in raw]
    if not values or len(set(values)) != len(values) or any(v not in allowed for v in values):
        raise ConfigError(f"study.{key}", list(raw), f"must be a non-empty list of distinct {', '.join(allowed)}")
    return values


@dataclass(frozen=True)
class PreloadPlan:
    """A validated preload computation."""

    wheels: vehicle_config.Wheels
    settings: PreloadSettings
    spacing: float
    excitations: list[str]
    ballast_classes: list[str]
    count: int
    linear_modulus: str = "fit"
    #: E I of the static beam, N m^2 (the rail's, or ``track.preload.bending_stiffness``)
    bending_stiffness: float = RAIL_BENDING_STIFFNESS


class PreloadStudy(Study):
    """Static deflection and per-support preloads and preloaded stiffnesses under static wheel loads."""

    name: ClassVar[str] = "preload"
    description: ClassVar[str] = "static preloads and preloaded pad/ballast stiffnesses under wheel loads (ch. 4, 7.2)"
    config_keys: ClassVar[tuple[str, ...]] = ("name", "excitations", "ballast_classes", "linear_modulus")

    def prepare(self, cfg: Mapping[str, Any]) -> PreloadPlan:
        """Check the wheels, the preload settings and the study keys; computes nothing."""
        study, track = cfg["study"], cfg["track"]
        wheels = vehicle_config.wheels(cfg)
        if not wheels.loaded:
            raise ConfigError("vehicle.wheel_loads", [], "the preload study needs wheels, e.g. vehicle=single_75kN "
                              "or vehicle.wheel_positions=[0.0] vehicle.wheel_loads=[75e3]")
        settings = preload_settings(track)
        if layout_kind(track) != "uniform":
            raise ConfigError("track.layout", track.get("layout"), "the preload study lays out uniform supports "
                              "(study.excitations); for an irregular layout run study=receptance with vehicle.*")
        spacing = p.positive(track, "spacing", "track")
        excitations = _names(study, "excitations", EXCITATIONS, ["sleeper"])
        # the rail and the support values, checked as every study checks them (the static beam takes the rail's EI)
        problem = build_track(cfg["rail"], track, excitations[0], "free")
        bending = static_bending_stiffness(problem.rail, settings)
        classes = _names(study, "ballast_classes", tuple(BALLAST_STATIC_FACTORS), [settings.ballast])
        linear = p.choice({"linear_modulus": "fit", **{k: v for k, v in study.items() if v is not None}},
                          "linear_modulus", LINEAR_MODULI, "study")
        reach = float(np.max(np.abs(wheels.positions))) + settings.domain_length
        count = int(np.ceil(reach / spacing)) + 1
        return PreloadPlan(wheels, settings, spacing, excitations, classes, count, linear, bending)

    @staticmethod
    def _linear(plan: PreloadPlan, state: SupportPreloads, grid: NDArray) -> tuple[float, NDArray]:
        """Modulus (N/m^2) and deflection (m) on ``grid`` of the linear foundation beside ``state``."""
        zw, pw, ei = plan.wheels.positions, plan.wheels.loads, plan.bending_stiffness
        if plan.linear_modulus == "fit":
            k = state.equivalent_modulus
        else:  # eq. 4.8, generalised: the Winkler superposition peaks at the solution's largest deflection
            k = equal_deflection_modulus(float(pw.max()), float(np.max(state.deflection)), ei)
            for _ in range(60):  # one wheel: exact at once; several: fixed point on the peak ratio
                peak = float(np.max(winkler_deflection(grid, zw, pw, k, ei)))
                ratio = peak / float(np.max(state.deflection))
                if abs(ratio - 1) < 1e-10:
                    break
                k *= ratio ** (4 / 3)
        return float(k), winkler_deflection(grid, zw, pw, k, ei)

    def compute(self, plan: PreloadPlan, progress: bool = False) -> xr.Dataset:
        """Solve every ballast class and support layout (a few static solves: no progress bar); one Dataset."""
        states: dict[tuple[str, str], SupportPreloads] = {}
        stiff: dict[tuple[str, str], tuple[NDArray, NDArray]] = {}
        for cls in plan.ballast_classes:
            law = plan.settings.law(cls)
            for exc in plan.excitations:
                state = support_preloads(
                    plan.wheels.positions, plan.wheels.loads, layout(exc, plan.count, plan.spacing), law.foundation,
                    plan.spacing, plan.settings.method, plan.settings.domain_length, plan.bending_stiffness,
                )
                states[cls, exc] = state
                stiff[cls, exc] = law.stiffnesses(state.pad_preload, state.ballast_preload)
        first = states[plan.ballast_classes[0], plan.excitations[0]]
        grid = first.positions
        per_class = [states[cls, plan.excitations[0]] for cls in plan.ballast_classes]
        linear = [self._linear(plan, s, grid) for s in per_class]
        mixed = [plan.settings.law(cls).foundation.load(u) / plan.spacing
                 for cls, (_, u) in zip(plan.ballast_classes, linear, strict=True)]

        def support_var(values, units: str, long_name: str) -> xr.DataArray:
            data = [[values(cls, exc) for exc in plan.excitations] for cls in plan.ballast_classes]
            return data_array(data, ("ballast_class", "excitation", "support"), units, long_name)

        ds = xr.Dataset(coords={
            "ballast_class": data_array(plan.ballast_classes, ("ballast_class",), "1", "static ballast class"),
            "excitation": data_array(plan.excitations, ("excitation",), "1",
                                     "support layout: sleeper (support under z = 0) or midspan"),
            "position": data_array(grid, ("position",), "m", "position along the rail (axis of the wheels)"),
            "support": data_array(np.arange(-plan.count, plan.count + 1), ("support",), "1",
                                  "support number n (Fig. 4.8: z = n d above a sleeper, (n - 1/2) d at mid-span)"),
            "support_position": data_array([layout(e, plan.count, plan.spacing) for e in plan.excitations],
                                           ("excitation", "support"), "m", "support position (axis of the wheels)"),
        })
        ds["deflection"] = data_array([np.interp(grid, s.positions, s.deflection) for s in per_class],
                                      ("ballast_class", "position"), "m", "static rail deflection (downwards)")
        ds["foundation_reaction"] = data_array([np.interp(grid, s.positions, s.reaction) for s in per_class],
                                               ("ballast_class", "position"), "N/m",
                                               "non-linear foundation reaction per length (eq. 4.5)")
        ds["foundation_load"] = support_var(lambda c, e: states[c, e].foundation_load, "N",
                                            "wheel-induced support load P_f (eq. 4.9)")
        ds["pad_preload"] = support_var(lambda c, e: states[c, e].pad_preload, "N", "static pad preload (eq. 4.10)")
        ds["ballast_preload"] = support_var(lambda c, e: states[c, e].ballast_preload, "N",
                                            "static ballast preload (eq. 4.10)")
        ds["pad_stiffness"] = support_var(lambda c, e: stiff[c, e][0], "N/m",
                                          "dynamic pad stiffness at the preload (Table 4.1 x ratio)")
        ds["ballast_stiffness"] = support_var(lambda c, e: stiff[c, e][1], "N/m",
                                              "dynamic ballast stiffness at the preload (eq. 4.1)")
        rule = "eq. 7.6 fit" if plan.linear_modulus == "fit" else "eq. 4.8, equal largest deflection"
        ds["linear_modulus"] = data_array([k for k, _ in linear], ("ballast_class",), "N/m^2",
                                          f"modulus of the linear foundation ({rule})")
        ds["linear_deflection"] = data_array([u for _, u in linear], ("ballast_class", "position"), "m",
                                             f"deflection of the linear foundation (eq. 4.7 / 7.4; {rule})")
        ds["linear_reaction"] = data_array([k * u for k, u in linear], ("ballast_class", "position"), "N/m",
                                           "reaction of the linear foundation k u")
        ds["mixed_reaction"] = data_array(mixed, ("ballast_class", "position"), "N/m",
                                          "non-linear law at the linear deflection F(u)/d (equivalent-linear method)")
        ds["equivalent_modulus"] = data_array([s.equivalent_modulus for s in per_class], ("ballast_class",),
                                              "N/m^2", "equivalent linear foundation modulus (eq. 7.6)")
        ds["load_balance"] = data_array(
            [[states[c, e].load_balance for e in plan.excitations] for c in plan.ballast_classes],
            ("ballast_class", "excitation"), "1", "sum of the support loads / applied load",
        )
        ds.attrs.update(
            study=self.name,
            wheel_positions=[float(z) for z in plan.wheels.positions],
            wheel_loads=[float(f) for f in plan.wheels.loads],
            preload_method=plan.settings.method,
            preload_domain_length=float(plan.settings.domain_length),
            pad_dynamic_ratio=float(plan.settings.pad.dynamic_ratio),
            spacing=float(plan.spacing),
            linear_modulus=plan.linear_modulus,
            bending_stiffness=float(plan.bending_stiffness),
        )
        return ds

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """Preload metrics per ballast class and layout (prefixed ``<class>_<layout>_`` when there are several).

        ``pad_stiffness_under_wheel`` / ``ballast_stiffness_under_wheel`` / ``pad_preload_under_wheel``:
        at the support nearest the first wheel (N/m, N); ``load_balance``; ``max_deflection`` (m);
        ``equivalent_modulus`` (N/m^2).
        """
        wheel = float(np.atleast_1d(dataset.attrs["wheel_positions"])[0])
        classes = [str(c) for c in dataset["ballast_class"].values]
        layouts = [str(e) for e in dataset["excitation"].values]
        several = len(classes) * len(layouts) > 1
        metrics: dict[str, float] = {}
        for cls in classes:
            for exc in layouts:
                part = dataset.sel(ballast_class=cls, excitation=exc)
                under = int(np.argmin(np.abs(part["support_position"].values - wheel)))
                prefix = f"{cls}_{exc}_" if several else ""
                metrics.update({
                    f"{prefix}pad_stiffness_under_wheel": float(part["pad_stiffness"].values[under]),
                    f"{prefix}ballast_stiffness_under_wheel": float(part["ballast_stiffness"].values[under]),
                    f"{prefix}pad_preload_under_wheel": float(part["pad_preload"].values[under]),
                    f"{prefix}load_balance": float(part["load_balance"]),
                    f"{prefix}max_deflection": float(part["deflection"].max()),
                    f"{prefix}equivalent_modulus": float(part["equivalent_modulus"]),
                    f"{prefix}linear_modulus": float(part["linear_modulus"]),
                })
        return {k: v for k, v in metrics.items() if np.isfinite(v)}
