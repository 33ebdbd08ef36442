"""Train noise: a train on the loaded track, every wheel excited by its own roughness (thesis ch. 8.2-8.4).

Each wheel j is excited by an uncorrelated roughness; its contact force per unit roughness is
F_j = -1/(alpha_W + alpha_C + alpha_R,j) (eq. 8.6), alpha_R,j the rail's point receptance at z_j
of the loaded track with the other wheels on it (eq. 8.4-8.5); the track's mean-square responses
to the wheels add (ch. 8.2). Responses within one wagon length centred on the central group of
wheels (Fig. 8.2): sum |v|^2 dz of the rail head and foot (dz = d / ``per_span``), sum |v_s|^2 of
the sleepers (eq. 2.18b); band means times the roughness spectrum and the radiation models give
the sound power of rail and sleepers (eq. 8.7-8.8). docs/theory/train_noise.md.

Config: ``rail``, ``track`` (``track.preload.*``; ``track.support=continuous``: the thesis's model
C), ``frequency``, ``solver`` (discrete: ``far_field=free``, the thesis's N supports), ``n_jobs``,
``vehicle.preload``, ``vehicle.wheel.*``, ``vehicle.contact.*`` (``vehicle.wheel_positions`` and
``wheel_loads`` stay empty: the study places the train), and ``study.*``:

- ``excitation``: ``midspan`` | ``sleeper`` (where the wheels stand; thesis B / A)
- ``groups``, ``group``, ``wagon_length``, ``wheel_load``: the train (groups of wheels at ``group``
  m from each group centre, one wagon length apart; static load per wheel, N)
- ``passive_wheels``: the other wheels stand on the rail (track types III, IV) or not (I, II)
- ``per_span``: rail points per span in the window sums
- ``speed`` (m/s), ``roughness`` (:func:`railfw.models.roughness.combined.roughness_from_config`),
  ``radiation.rail`` / ``radiation.sleeper`` / ``radiation.wheel`` (``railfw.radiation`` plugins; the
  wheel null: rail and sleepers only, as the thesis), ``foot_share``
  (share of the rail's radiation carried by the foot's velocity), ``bands`` ([first, last]
  nominal one-third-octave centres, Hz; a band holding no frequency of the grid is dropped with a
  WARNING, :func:`railfw.kernels.bands.occupied_bands`, so that every band power and the A-weighted
  totals are finite; a grid leaving every band empty is refused)
- ``velocity_convention``: ``mean_square`` (default, consistent) or ``thesis_peak`` (the thesis's
  radiation data per 1 m/s peak amplitude used with mean squares: every band power 3.0 dB lower)
"""

from __future__ import annotations

import functools
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw.assembly import vehicle as vehicle_config
from railfw.assembly.frequency import frequency_axis, warn_outside_validity
from railfw.assembly.random_layout import load_realisation, realisation_sample
from railfw.assembly.track import build_track
from railfw.errors import ConfigError
from railfw.interfaces import RadiationModel, Study, WheelModel
from railfw.kernels.bands import nominal_label, occupied_bands, sparse_bands_note, third_octave_bands
from railfw.kernels.train_noise import (
    band_mean,
    band_power,
    mirror_cases,
    train_positions,
    window_points,
    window_sleepers,
)
from railfw.kernels.weighting import a_weighted_total, power_level
from railfw.kernels.wheels import roughness_contact_force
from railfw.models.roughness.combined import Roughness, check_speed, roughness_from_config
from railfw.parallel import policy
from railfw.parameter_tables import number_list
from railfw.registry import build_plugin
from railfw.solvers import solver_for
from railfw.solvers.discrete import support_mirror
from railfw.studies import engine
from railfw.studies.dataset import data_array
from railfw.studies.train_noise_cases import CaseResult, TrainTrack, solve_track
from railfw.studies.uncertainty import (
    UncertaintySpec,
    refuse_replaced_under_load,
    uncertainty_metrics,
    uncertainty_spec,
    with_uncertainty,
)

__all__ = ["TrainNoiseStudy", "TrainNoisePlan", "COMPONENTS", "VELOCITY_CONVENTIONS"]

log = logging.getLogger(__name__)

#: components of the sound power
#: radiating components of a rail with a head and a foot output; a rail without a foot (a single
#: beam) has ("rail_head", "rail", "sleeper"): its head is the whole rail
COMPONENTS = ("rail_head", "rail_foot", "rail", "sleeper")
#: ``study.velocity_convention`` -> factor on the rail and sleeper band powers: ``mean_square`` (the
#: radiation models give power per unit mean-square velocity), ``thesis_peak`` (the thesis's radiation
#: data "for 1 m/s peak velocity amplitude", i.e. mean square 1/2, combined with mean-square sums:
#: 10 lg 2 = 3.0 dB less, for comparing with Table 8.2 like for like; docs/validation.md)
VELOCITY_CONVENTIONS = {"mean_square": 1.0, "thesis_peak": 0.5}
#: rail output names -> velocity component (double beam: head and foot; single beam: the rail head)
_FOOT_OUTPUT = "foot_response"


@dataclass(frozen=True)
class TrainNoisePlan:
    """A validated train_noise computation."""

    track: TrainTrack
    #: index of each case's wheel and its multiplicity (mirror image counted)
    case_wheels: NDArray
    case_weights: NDArray
    #: every wheel: its position (m, from the central group's centre) and the case that gives it
    wheel_positions: NDArray
    wheel_case: NDArray
    frequency: NDArray
    n_jobs: int
    wheel: WheelModel
    contact_stiffness: float
    components: tuple[str, ...]
    roughness: Roughness
    speed: float
    rail_radiation: RadiationModel
    sleeper_radiation: RadiationModel
    foot_share: float
    bands: tuple[NDArray, NDArray, NDArray]
    attrs: dict[str, Any]
    #: the wheels' radiation (None: rail and sleepers only, as the thesis) and the wheels of the
    #: window (the central group: one wagon length's wheels)
    wheel_radiation: RadiationModel | None = None
    window_wheels: NDArray | None = None
    #: factor on the band powers: 1 (radiation per unit mean-square velocity, consistent), 0.5 (the
    #: thesis's radiation data "for 1 m/s peak velocity amplitude" applied to mean squares, sec. 8.4.3)
    convention_factor: float = 1.0
    #: ``study.uncertainty`` (None: a single deterministic run)
    uncertainty: UncertaintySpec | None = None


def _radiation(node: Any, key: str, component: str) -> RadiationModel:
    model = build_plugin("radiation", node, key, RadiationModel)
    if component not in model.applies_to:
        raise ConfigError(f"{key}.model", node.get("model"), f"this radiation model does not describe the {component}")
    tabulated_for = getattr(model, "component", component)
    if tabulated_for != component:
        raise ConfigError(f"{key}.component", tabulated_for, f"the table must be for the {component}")
    return model


class TrainNoiseStudy(Study):
    """Rolling noise of a train: A-weighted sound power of rail and sleepers over a wagon length (ch. 8)."""

    name: ClassVar[str] = "train_noise"
    description: ClassVar[str] = "train on the track: summed rail/sleeper vibration and sound power (eq. 8.4-8.8)"
    config_keys: ClassVar[tuple[str, ...]] = (
        "name", "excitation", "groups", "group", "wagon_length", "wheel_load", "passive_wheels", "per_span",
        "speed", "roughness", "radiation", "foot_share", "bands", "velocity_convention", "uncertainty",
    )
    #: one realisation of track.random.* with track.random.sample (railfw.assembly.random_layout)
    random_realisation: ClassVar[bool] = True
    uncertainty_outputs: ClassVar[tuple[str, ...]] = ("sound_power_level_a", "sound_power_level")

    # ------------------------------------------------------------------ checks and cases
    def prepare(self, cfg: Mapping[str, Any]) -> TrainNoisePlan:
        """Check what the study reads and assemble every wheel's track; computes nothing."""
        study = cfg["study"]
        excitation = str(study.get("excitation"))
        options = engine.solver_options(cfg)
        problem = build_track(cfg["rail"], cfg["track"], excitation, options["far_field"], engine.seed(cfg))
        if problem.support == "discrete" and options["far_field"] != "free":
            raise ConfigError("solver.far_field", options["far_field"],
                              "the train_noise study sums the response of the N modelled supports: "
                              "use solver.far_field=free (the thesis's finite track)")
        vehicle = cfg.get("vehicle") or {}
        for key in ("wheel_positions", "wheel_loads"):
            if vehicle.get(key):
                raise ConfigError(f"vehicle.{key}", vehicle.get(key),
                                  "the train_noise study places the train itself (study.groups, study.group, "
                                  "study.wagon_length, study.wheel_load): leave it empty (vehicle=none)")
        groups = p.integer(study, "groups", "study", low=1, high=15)
        if groups % 2 == 0:
            raise ConfigError("study.groups", groups,
                              "an odd number of groups (the window is centred on the middle one)")
        group = number_list(study, "group", "study", minimum=1)
        wagon = p.positive(study, "wagon_length", "study", low=2.0, high=100.0, unit="m")
        if np.ptp(group) >= wagon:
            raise ConfigError("study.group", group.tolist(), "the group must be shorter than study.wagon_length")
        load = study.get("wheel_load")
        positions = train_positions(groups, group, wagon)
        node = {**vehicle, "wheel_positions": positions.tolist(),
                "wheel_loads": [] if load is None else [float(load)] * positions.size}
        if load is not None:
            p.positive(study, "wheel_load", "study", low=1e3, high=5e5, unit="N")
        wheels = vehicle_config.wheels({**cfg, "vehicle": node})
        if wheels.model is None:
            raise ConfigError("vehicle.wheel.model", vehicle_config.NO_WHEEL_MODEL,
                              "every excited wheel needs a wheel model (eq. 8.6); without passive wheels "
                              "(track types I, II) set study.passive_wheels=false instead")
        passive = p.boolean(study, "passive_wheels", "study", default=True)
        per_span = p.integer(study, "per_span", "study", low=1, high=20)
        speed = check_speed(study.get("speed"), "study.speed")
        roughness = roughness_from_config(study.get("roughness"), "study.roughness")
        radiation = study.get("radiation") or {}
        if not isinstance(radiation, Mapping):
            raise ConfigError("study.radiation", radiation, "a node with rail and sleeper radiation models")
        unknown = set(radiation) - {"rail", "sleeper", "wheel"}
        if unknown:
            raise ConfigError(f"study.radiation.{sorted(unknown)[0]}", radiation[sorted(unknown)[0]],
                              "study.radiation has rail, sleeper and wheel only")
        rail_radiation = _radiation(radiation.get("rail"), "study.radiation.rail", "rail")
        sleeper_radiation = _radiation(radiation.get("sleeper"), "study.radiation.sleeper", "sleeper")
        wheel_node = radiation.get("wheel")
        wheel_radiation = None if wheel_node is None else _radiation(wheel_node, "study.radiation.wheel", "wheel")
        foot_share = p.fraction(study, "foot_share", "study", high=1.0)
        convention = p.choice({"velocity_convention": "mean_square", **study}, "velocity_convention",
                              tuple(VELOCITY_CONVENTIONS), "study")
        bands = self._bands(study, cfg["frequency"])
        frequency = frequency_axis(cfg["frequency"])
        centre, lower, upper = bands
        if frequency[0] > lower[0] * 1.0001 or frequency[-1] < upper[-1] / 1.0001:
            key = "frequency.start" if frequency[0] > lower[0] * 1.0001 else "frequency.stop"
            raise ConfigError(key, float(frequency[0] if key.endswith("start") else frequency[-1]),
                              f"the frequency grid ({frequency[0]:g}-{frequency[-1]:g} Hz) must cover the bands "
                              f"of study.bands ({lower[0]:.4g}-{upper[-1]:.4g} Hz)")
        centre, lower, upper, counts = occupied_bands(frequency, centre, lower, upper)  # empty bands: no average
        if counts.size == 0:
            raise ConfigError("frequency.num", int(frequency.size),
                              f"no band of study.bands ({bands[1][0]:.4g}-{bands[2][-1]:.4g} Hz) holds a frequency "
                              "of the grid: raise frequency.num")
        note = sparse_bands_note(bands[0].size, counts)
        if note:
            log.warning("train_noise: frequency grid too coarse for one-third-octave bands: %s; raise frequency.num "
                        "(now %d)", note, frequency.size)
        bands = (centre, lower, upper)

        from railfw.assembly.preload import loaded_problem, preload_settings

        settings = preload_settings(cfg["track"])
        if problem.support == "discrete":
            vehicle_config.check_on_track(wheels, problem.positions, problem.spacing)
        if wheels.preloads:
            if problem.support == "discrete":
                problem, _ = load_realisation(problem, wheels, settings, cfg["track"])
            else:  # the uniform foundation at the preload under the wheel nearest the centre (ch. 8.4.2)
                near = wheels.positions[int(np.argmin(np.abs(wheels.positions)))]
                shifted = replace(wheels, positions=wheels.positions - near)
                problem, _ = loaded_problem(problem, shifted, settings)
        points, point_weights = window_points(wagon, problem.spacing, per_span)
        sleeper_index, sleeper_weights = window_sleepers(problem.positions, wagon)
        solve, multiplicity = mirror_cases(wheels.positions, wheels.loads if wheels.loaded else
                                           np.zeros(wheels.positions.size))
        if problem.support == "discrete" and support_mirror(problem) is None:
            solve, multiplicity = np.arange(wheels.positions.size), np.ones(wheels.positions.size)
        if passive:  # every wheel on the rail; each case takes its own excited wheel off (eq. 8.4-8.6)
            problem = replace(problem, attachments=vehicle_config.attachments(wheels, problem, every=True))
        chosen = solver_for(problem, **options)
        sleepers = sleeper_index if problem.support == "discrete" else problem.positions[sleeper_index]
        track = TrainTrack(chosen, problem, wheels.positions[solve].astype(float),
                           np.asarray(solve if passive else np.full(solve.size, -1), dtype=np.intp),
                           points, point_weights, sleepers, sleeper_weights)
        wheel_case = self._wheel_case(wheels.positions, solve)
        outputs = [out.name for out in problem.rail.outputs()]
        components = ("rail_head", "rail_foot") if _FOOT_OUTPUT in outputs else ("rail_head",)
        warn_outside_validity(problem.rail, frequency)
        excited_load = wheels.load_of(np.array([0]))
        attrs = {
            "rail_model": problem.rail.name, "support": problem.support, "excitation": excitation,
            "num_supports": int(problem.positions.size) if problem.support == "discrete" else 0,
            "spacing": float(problem.spacing), "solver": type(chosen).__name__, "groups": groups,
            "wagon_length": wagon, "wheel_load": float(load) if load is not None else 0.0,
            "preload": "true" if wheels.preloads else "false", "passive_wheels": "true" if passive else "false",
            "wheel_model": wheels.model.name, "speed": speed, "foot_share": foot_share,
            "track_type": {(False, False): "I", (True, False): "II", (False, True): "III",
                           (True, True): "IV"}[(wheels.preloads, passive)],
            "window_rail_points": int(points.size), "window_sleepers": float(sleeper_weights.sum()),
            "cases_solved": int(solve.size), "velocity_convention": convention,
        }
        if realisation_sample(cfg["track"]) is not None:  # one realisation of the random track
            attrs["random_track_sample"] = realisation_sample(cfg["track"])
        uncertainty = uncertainty_spec(cfg, engine.seed(cfg))
        if wheels.preloads:
            refuse_replaced_under_load(uncertainty)
        return TrainNoisePlan(
            track, solve, multiplicity, wheels.positions, wheel_case, frequency, engine.n_jobs(cfg),
            wheels.model, float(wheels.contact.stiffness_at(excited_load)[0]), components, roughness, speed,
            rail_radiation, sleeper_radiation, foot_share, bands, attrs, wheel_radiation,
            np.flatnonzero(np.abs(wheels.positions) < 0.5 * wagon), VELOCITY_CONVENTIONS[convention], uncertainty,
        )

    @staticmethod
    def _bands(study: Mapping[str, Any], frequency: Mapping[str, Any]) -> tuple[NDArray, NDArray, NDArray]:
        edges = number_list(study, "bands", "study", minimum=2)
        if edges.size != 2 or not 10.0 <= edges[0] < edges[1] <= 20000.0:
            raise ConfigError("study.bands", edges.tolist(), "[first, last] nominal band centres in Hz, 10-20000")
        return third_octave_bands(float(edges[0]), float(edges[1]))

    @staticmethod
    def _wheel_case(positions: NDArray, solve: NDArray) -> NDArray:
        """For every wheel the case index giving its response (itself, or its mirror image)."""
        out = np.empty(positions.size, dtype=int)
        solved = positions[solve]
        for i, z in enumerate(positions):
            hit = np.flatnonzero(np.abs(solved - z) < 1e-9)
            out[i] = hit[0] if hit.size else int(np.flatnonzero(np.abs(solved + z) < 1e-9)[0])
        return out

    # ------------------------------------------------------------------ solve
    def solve(self, plan: TrainNoisePlan, progress: bool = False) -> list[CaseResult]:
        """Every case on the plan's frequencies, in one frequency map (:mod:`railfw.parallel.policy`)."""
        track = plan.track
        cases = track.excitations.size
        # an upper bound: one solve per case (the wave solver sweeps once for all of them)

        def seconds(chunks: list[slice]) -> float:
            return cases * sum(track.solver.estimated_seconds(track.problem, track.rail_points, chunk.stop - chunk.start)
                               for chunk in chunks)

        per_frequency = (track.solver.bytes_per_frequency(track.problem, track.rail_points.size, track.rail_points)
                         + 16.0 * cases * track.rail_points.size * 4 * track.problem.port_matrix().shape[0])
        parts = policy.map_planned(functools.partial(solve_track, track), plan.frequency, seconds, per_frequency,
                                   plan.n_jobs, progress, description=f"train: {cases} wheel cases")
        return [engine.join_chunks([part[k] for part in parts]) for k in range(cases)]

    def compute(self, plan: TrainNoisePlan, progress: bool = False) -> xr.Dataset:
        """Solve every wheel's case and build the Dataset (with ``study.uncertainty``: and its samples)."""
        start = time.perf_counter()
        ds = self.dataset(plan, self.solve(plan, progress))
        if plan.uncertainty is None:
            return ds
        return with_uncertainty(ds, type(self), plan.uncertainty, self.uncertainty_outputs, plan.n_jobs,
                                time.perf_counter() - start, progress)

    def dataset(self, plan: TrainNoisePlan, results: list[CaseResult]) -> xr.Dataset:
        frequency = plan.frequency
        omega = 2 * np.pi * frequency
        wheel = np.asarray(plan.wheel.receptance(omega), dtype=complex)
        contact = 1.0 / plan.contact_stiffness
        rail = np.stack([r.point for r in results])  # (cases, F)
        force = roughness_contact_force(wheel[None, :], contact, rail)  # (cases, F), N/m
        scale = np.abs(force) ** 2 * omega[None, :] ** 2
        n_out = len(plan.components)
        rail_case = np.stack([r.rail[:, :n_out].T for r in results]) * scale[:, None, :]  # (cases, C, F)
        sleeper_case = np.stack([r.sleeper for r in results]) * scale  # (cases, F)
        weights = plan.case_weights
        rail_total = np.einsum("c,cmf->mf", weights, rail_case)
        sleeper_total = weights @ sleeper_case
        idx = plan.wheel_case
        centre, lower, upper = plan.bands
        ds = xr.Dataset(coords={
            "frequency": data_array(frequency, ("frequency",), "Hz", "frequency"),
            "wheel_position": data_array(plan.wheel_positions, ("wheel",), "m",
                                         "wheel position from the centre of the central group"),
            "rail_component": data_array(list(plan.components), ("rail_component",), "1", "rail velocity component"),
        })
        ds["receptance"] = data_array(rail[idx], ("wheel", "frequency"), "m/N",
                                      "rail point receptance at each wheel with the other wheels on the rail (eq. 8.4)")
        ds["wheel_receptance"] = data_array(wheel, ("frequency",), "m/N",
                                            f"wheel point receptance alpha_W ({plan.wheel.name} wheel)")
        ds["contact_receptance"] = data_array(contact, (), "m/N", "contact spring receptance alpha_C = 1/K_H")
        ds["receptance_sum"] = data_array(wheel[None, :] + contact + rail[idx], ("wheel", "frequency"), "m/N",
                                          "alpha_W + alpha_C + alpha_R at each wheel (Fig. 8.4)")
        ds["contact_force"] = data_array(force[idx], ("wheel", "frequency"), "N/m",
                                         "contact force per unit roughness at each wheel (eq. 8.6, Fig. 8.5)")
        ds["wheel_rail_velocity_sum"] = data_array(
            rail_case[idx], ("wheel", "rail_component", "frequency"), "m/s^2",
            "sum |v|^2 dz of the rail over the window per unit roughness of one wheel")
        ds["wheel_sleeper_velocity_sum"] = data_array(
            sleeper_case[idx], ("wheel", "frequency"), "1/s^2",
            "sum |v_s|^2 of the window's sleepers per unit roughness of one wheel")
        ds["rail_velocity_sum"] = data_array(
            rail_total, ("rail_component", "frequency"), "m/s^2",
            "sum |v|^2 dz of the rail over a wagon length, all wheels, per unit roughness (Fig. 8.6)")
        ds["sleeper_velocity_sum"] = data_array(
            sleeper_total, ("frequency",), "1/s^2",
            "sum |v_s|^2 over the sleepers of a wagon length, all wheels, per unit roughness (eq. 2.18b, Fig. 8.6)")
        wheel_total = None
        if plan.wheel_radiation is not None:  # the window's wheels: v_w = i omega alpha_W F_j per unit roughness
            velocity = (np.abs(wheel[None, :] * force[idx]) * omega[None, :]) ** 2  # (W, F)
            wheel_total = velocity[plan.window_wheels].sum(axis=0)
            ds["wheel_velocity_sum"] = data_array(
                wheel_total, ("frequency",), "1/s^2",
                "sum |v_w|^2 of the wheels of one wagon length (the central group), per unit roughness of each")
        self._add_noise(ds, plan, rail_total, sleeper_total, centre, lower, upper, wheel_total)
        ds.attrs.update(study=self.name, **plan.attrs,
                        contact_stiffness=plan.contact_stiffness,
                        roughness_wheel=repr(plan.roughness.wheel), roughness_rail=repr(plan.roughness.rail),
                        rail_radiation=plan.rail_radiation.name, sleeper_radiation=plan.sleeper_radiation.name,
                        wheel_radiation="none" if plan.wheel_radiation is None else plan.wheel_radiation.name)
        return ds

    @staticmethod
    def _add_noise(ds, plan, rail_total, sleeper_total, centre, lower, upper, wheel_total=None) -> None:
        frequency = plan.frequency
        rail_band = band_mean(frequency, rail_total, lower, upper)  # (C, B)
        sleeper_band = band_mean(frequency, sleeper_total, lower, upper)  # (B,)
        r_b = plan.roughness.amplitude(centre, plan.speed, "study.speed")
        p_rail = plan.rail_radiation.sound_power_per_velocity(centre)
        p_sleeper = plan.sleeper_radiation.sound_power_per_velocity(centre)
        factor = plan.convention_factor
        sleeper = band_power(sleeper_band, r_b, p_sleeper) * factor
        if rail_band.shape[0] == 2:  # head and foot radiate their shares of the rail's radiation
            head = band_power(rail_band[0], r_b, p_rail) * (1.0 - plan.foot_share) * factor
            foot = band_power(rail_band[1], r_b, p_rail) * plan.foot_share * factor
            components, power = COMPONENTS, np.stack([head, foot, head + foot, sleeper])
        else:  # a rail without a foot output: the head is the whole rail, and there is no foot component
            head = band_power(rail_band[0], r_b, p_rail) * factor
            components, power = ("rail_head", "rail", "sleeper"), np.stack([head, head, sleeper])
        if wheel_total is not None:  # the wheels radiate their own power (no velocity convention: railfw's form)
            p_wheel = plan.wheel_radiation.sound_power_per_velocity(centre)
            wheel_power = band_power(band_mean(frequency, wheel_total, lower, upper), r_b, p_wheel)
            components, power = (*components, "wheel"), np.concatenate([power, wheel_power[None]])
            ds["wheel_radiation"] = data_array(p_wheel, ("band",), "W/(m/s)^2",
                                               f"sound power per wheel per unit mean-square velocity "
                                               f"({plan.wheel_radiation.name})")
        ds.coords["band"] = data_array(centre, ("band",), "Hz", "one-third-octave band centre frequency (exact)")
        ds.coords["band_label"] = data_array([nominal_label(c) for c in centre], ("band",), "Hz", "nominal band")
        ds.coords["component"] = data_array(list(components), ("component",), "1", "radiating component")
        ds["roughness_level"] = data_array(plan.roughness.levels(centre, plan.speed, "study.speed"), ("band",),
                                           "dB re 1 um", "combined wheel and rail roughness band level at f = v/lambda")
        ds["rail_radiation"] = data_array(p_rail, ("band",), "W/(m/s)^2/m",
                                          f"rail sound power per metre per unit mean-square velocity "
                                          f"({plan.rail_radiation.name})")
        ds["sleeper_radiation"] = data_array(p_sleeper, ("band",), "W/(m/s)^2",
                                             f"sound power per sleeper per unit mean-square velocity "
                                             f"({plan.sleeper_radiation.name})")
        ds["sound_power"] = data_array(power, ("component", "band"), "W",
                                       "sound power over a wagon length, one-third-octave bands (Fig. 8.15)")
        level = power_level(power)
        ds["sound_power_level"] = data_array(level, ("component", "band"), "dB re 1e-12 W",
                                             "sound power level over a wagon length")
        ds["sound_power_level_a"] = data_array(a_weighted_total(level, centre), ("component",),
                                               "dB(A) re 1e-12 W", "A-weighted sound power level (Table 8.2)")

    # ------------------------------------------------------------------ tracking and plots
    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """A-weighted sound power levels of rail head, foot, rail and sleepers, dB(A) re 1e-12 W."""
        values = dataset["sound_power_level_a"]
        metrics = {f"sound_power_level_a_{c}": float(v)
                   for c, v in zip(values["component"].values, values.values, strict=True)}
        metrics.update(uncertainty_metrics(dataset, ("sound_power_level_a",)))  # a Monte Carlo's spread
        return {k: v for k, v in metrics.items() if np.isfinite(v)}
