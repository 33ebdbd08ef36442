"""Random track study: Monte Carlo statistics over random sleeper spacing and support values (thesis ch. 5).

Config (besides ``rail``, ``track`` with ``track.random.*``, ``frequency``, ``n_jobs``, ``seed``, ``solver``):

- ``study.samples``: number of random tracks (thesis: 100); sample k is the same track for any
  sample count, ``n_jobs`` or chunking (its own seed, :mod:`railfw.kernels.random_track`)
- ``study.excitation``: ``midspan`` | ``sleeper``; ``study.decay_spans``: decay rate over that many
  mean spans (25)
- ``study.plot_sample``: the sample drawn beside the uniform track (the thesis's "specific sample")
- ``study.vibration``: also the summed rail and sleeper vibration per unit contact force (eq. 5.8:
  39 mean spans at d / 4, the 40 sleepers nearest the force)
- ``study.roughness``: roughness amplitude r (m, thesis 1e-6) or null: each sample's contact force
  per unit roughness -1/(alpha_W + alpha_C + alpha_R) (eq. 5.7) with that sample's point
  receptance alpha_R and the excited wheel of ``vehicle.wheel.*`` / ``vehicle.contact.*`` (the
  wheel at z = 0, else an unloaded one there), and with ``study.vibration`` the sums for r
- ``vehicle.wheel_positions`` without preloading loads: passive wheels (z != 0) stand on the rail
  of every sample and of the uniform track (eq. 6.23-6.35); preloading loads are refused

``track.num_supports`` supports (thesis N = 80) are random; with the periodic far field the mean
uniform track continues beyond them (docs/theory/random_track.md#far-field). The uniform track
for comparison has the mean spacing and the mean values. Samples, not frequencies, are the unit
of parallel work (:func:`railfw.parallel.sweep.map_chunks`).
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw.assembly import vehicle as vehicle_config
from railfw.assembly.frequency import frequency_axis, warn_outside_validity
from railfw.assembly.layout import layout_kind
from railfw.assembly.random_layout import RandomSpec, RandomTrack, random_spec
from railfw.assembly.track import build_track, support_positions
from railfw.errors import ConfigError
from railfw.interfaces import Study, WheelModel
from railfw.kernels.bands import band_average, nominal_label, occupied_bands, sparse_bands_note, third_octave_bands
from railfw.kernels.decay import level_decay_rate
from railfw.kernels.peaks import find_peaks, level_db
from railfw.kernels.vibration import roughness_vibration, vibration_positions
from railfw.kernels.wheels import roughness_contact_force
from railfw.parallel import policy
from railfw.solvers import TrackProblem, solver_for
from railfw.solvers.base import Attachments
from railfw.studies import engine
from railfw.studies.dataset import data_array
from railfw.studies.random_track_samples import UNIFORM, SampleJob, SampleResult, solve_samples
from railfw.studies.receptance import check_decay_distance, check_decay_resolved
from railfw.studies.wheels import vehicle_attrs

__all__ = ["RandomTrackStudy", "RandomTrackPlan", "pinned_pinned_prominence", "VIBRATION_SPANS", "VIBRATION_SLEEPERS"]

log = logging.getLogger(__name__)

#: eq. 5.8: rail vibration over this many spans at a quarter span, sleeper vibration of this many sleepers
VIBRATION_SPANS, VIBRATION_PER_SPAN, VIBRATION_SLEEPERS = 39, 4, 40
#: the band whose level the summary reports (Hz, nominal)
SUMMARY_BAND = "1000"


@dataclass(frozen=True)
class RandomTrackPlan:
    """A validated random-track computation: the sample job, the sample count, the run settings."""

    job: SampleJob
    samples: int
    n_jobs: int
    excitation: str
    decay_distance: float
    plot_sample: int
    #: roughness amplitude r (m) or None; the excited wheel's model and contact stiffness K_H (N/m)
    roughness: float | None = None
    wheel: WheelModel | None = None
    contact_stiffness: float = float("nan")
    #: the validated vehicle (attributes), None without wheel positions
    wheels: Any = None


def pinned_pinned_prominence(frequency: NDArray, level: NDArray, peak: float) -> tuple[float, float]:
    """(frequency, prominence in dB) of the pinned-pinned peak of ``level`` near ``peak`` (Hz).

    The peak: the highest local maximum within a third of an octave of ``peak``, or ``peak``
    itself where the curve has none there (a smeared-out peak). Prominence: its level over the mean
    of the levels half an octave below and above it (only the side inside the grid where the other
    one is not); NaN if neither is.
    """
    if not np.isfinite(peak):
        return float("nan"), float("nan")
    window = (frequency >= peak * 2 ** (-1 / 3)) & (frequency <= peak * 2 ** (1 / 3))
    maxima = [i for i in find_peaks(level, 0.0) if window[i]]
    top = float(frequency[max(maxima, key=lambda i: level[i])]) if maxima else float(peak)
    sides = [np.interp(f, frequency, level) for f in (top / np.sqrt(2), top * np.sqrt(2))
             if frequency[0] <= f <= frequency[-1]]
    height = float(np.interp(top, frequency, level))
    return top, height - float(np.mean(sides)) if sides else float("nan")


def _uniform_peak(frequency: NDArray, level: NDArray) -> float:
    """The uniform track's pinned-pinned frequency: its highest peak (>= 1 dB prominence) above 600 Hz; NaN if none."""
    found = [i for i in find_peaks(level, 1.0) if frequency[i] >= 600.0]
    return float(frequency[max(found, key=lambda i: level[i])]) if found else float("nan")


class RandomTrackStudy(Study):
    """Point receptance and decay rate statistics over random tracks, with the uniform mean track."""

    name: ClassVar[str] = "random_track"
    description: ClassVar[str] = "Monte Carlo statistics over random sleeper spacing and support values (ch. 5)"
    config_keys: ClassVar[tuple[str, ...]] = (
        "name", "excitation", "samples", "decay_spans", "plot_sample", "vibration", "roughness",
    )
    #: reads ``track.random.*`` (other studies refuse it, :func:`railfw.config.validation.validate_keys`)
    reads_random_track: ClassVar[bool] = True

    def prepare(self, cfg: Mapping[str, Any]) -> RandomTrackPlan:
        """Check what the study reads and assemble the sample job; computes nothing."""
        study, track = cfg["study"], cfg["track"]
        excitation = str(study.get("excitation"))
        kind = layout_kind(track)
        if kind != "uniform":
            raise ConfigError("track.layout", kind,
                              "the random_track study draws its own layouts: use track.layout=uniform")
        if p.choice(track, "support", ("discrete", "continuous"), "track") != "discrete":
            raise ConfigError("track.support", track.get("support"), "a random track has discrete supports")
        wheels = vehicle_config.wheels(cfg)
        spec = random_spec(track, engine.seed(cfg))
        solver = engine.solver_options(cfg)
        base = build_track(cfg["rail"], {k: v for k, v in track.items() if k != "random"}, excitation,
                           solver["far_field"])
        attached = self._attachments(wheels, base, spec)
        roughness, contact_stiffness = self._roughness(study, wheels)
        samples = p.integer(study, "samples", "study", low=1, high=100_000)
        plot_sample = p.integer({"plot_sample": 0, **study}, "plot_sample", "study", low=0, high=samples - 1)
        spans = p.integer(study, "decay_spans", "study")
        vibration = p.boolean(study, "vibration", "study", default=False)
        frequency = frequency_axis(cfg["frequency"])
        n_jobs = engine.n_jobs(cfg)
        mean_spacing = spec.mean("spacing", base.spacing)
        uniform = support_positions(base.positions.size, mean_spacing, excitation)
        decay_distance = spans * mean_spacing
        positions = [np.array([decay_distance])]
        vib = None
        if vibration:
            points = vibration_positions(mean_spacing, VIBRATION_SPANS, VIBRATION_PER_SPAN)
            vib = (1, mean_spacing / VIBRATION_PER_SPAN, VIBRATION_SLEEPERS)
            positions.append(points)
            if uniform.size < VIBRATION_SLEEPERS:
                raise ConfigError("track.num_supports", int(uniform.size),
                                  f"study.vibration sums over the {VIBRATION_SLEEPERS} sleepers nearest the force: "
                                  f"needs at least {VIBRATION_SLEEPERS} supports")
        chosen = solver_for(replace(base, attachments=attached), **solver)
        random_track = RandomTrack(spec, base.rail, base.support_law, base.values, base.spacing, uniform, excitation,
                                   solver["far_field"], attached, base.damper)
        preload = None
        if wheels.preloads:  # under load: every sample's supports at their preload on its own layout
            from railfw.assembly.preload import loaded_problem, preload_settings

            settings = preload_settings(track)
            preload = (wheels, settings)
            loaded_problem(random_track.problem(uniform, random_track.mean_values().broadcast(uniform.size)), wheels,
                           settings)  # the preload's checks and notes once, on the mean track
        job = SampleJob(random_track, chosen, frequency, np.concatenate(positions), 0, vib, preload)
        if solver["far_field"] == "free":
            reach = {"study.decay_spans": np.array([decay_distance])}
            engine.check_coverage(random_track.problem(uniform, random_track.mean_values()), reach)
        check_decay_distance(spans, mean_spacing)
        warn_outside_validity(base.rail, frequency)
        return RandomTrackPlan(job, samples, n_jobs, excitation, decay_distance, plot_sample, roughness,
                               wheels.model if roughness is not None else None, contact_stiffness,
                               wheels if wheels.positions.size else None)

    @staticmethod
    def _attachments(wheels: vehicle_config.Wheels, base: TrackProblem, spec: RandomSpec) -> Attachments | None:
        """The passive wheels on every sample; refused where a sample's supports may not reach them."""
        attached = vehicle_config.attachments(wheels, base)  # checks them on the uniform layout
        if attached is None:
            return None
        spacing = spec.get("spacing")
        shortest = base.spacing if spacing is None else float(spacing.distribution.support()[0])
        reach = (base.positions.size - 1) / 2 * shortest  # the outermost support of any sample is this far out
        if np.max(np.abs(attached.positions)) > reach:
            raise ConfigError("vehicle.wheel_positions", wheels.positions.tolist(),
                              f"passive wheels within {reach:g} m of the excitation, where every random track "
                              f"has supports ({base.positions.size - 1} spans of at least {shortest:g} m); "
                              "raise track.num_supports")
        return attached

    @staticmethod
    def _roughness(study: Mapping[str, Any], wheels: vehicle_config.Wheels) -> tuple[float | None, float]:
        """``study.roughness`` (m, or None) and the excited wheel's contact stiffness K_H (N/m)."""
        if study.get("roughness") is None:
            return None, float("nan")
        roughness = p.positive(study, "roughness", "study")
        if wheels.model is None:
            raise ConfigError("vehicle.wheel.model", vehicle_config.NO_WHEEL_MODEL,
                              "study.roughness needs the excited wheel's model (e.g. simple, modal, rigid), "
                              "or set study.roughness=null (vibration per unit contact force only)")
        excited = np.flatnonzero(wheels.excited)
        load = wheels.load_of(excited) if excited.size else np.array([np.nan])
        return roughness, float(wheels.contact.stiffness_at(load)[0])

    # -------------------------------------------------------------------------------------------

    def compute(self, plan: RandomTrackPlan, progress: bool = False) -> xr.Dataset:
        """Solve every sample (in parallel over samples) and the uniform track; build the Dataset."""
        job, track = plan.job, plan.job.track
        indices = np.append(np.arange(plan.samples), UNIFORM)  # the uniform track rides along in the map
        first = track.problem(*track.layout(0))  # an irregular track: the uniform one has a fast path
        per_sample = job.solver.estimated_seconds(first, job.positions, job.frequency.size)
        label = f"random track: {track.rail.name} on {track.uniform_positions.size} supports"
        parts = policy.map_planned(functools.partial(solve_samples, job), indices, policy.per_item_seconds(per_sample),
                                   n_jobs=plan.n_jobs, progress=progress, description=label, unit="samples")
        *results, uniform = [r for part in parts for r in part]
        return self._dataset(plan, results, uniform)

    def _dataset(self, plan: RandomTrackPlan, results: list[SampleResult], uniform: SampleResult) -> xr.Dataset:
        job = plan.job
        f = job.frequency
        count = len(results)
        alpha = np.stack([r.point for r in results])  # (S, F)
        spans = round(plan.decay_distance / plan.job.track.mean_spacing())
        check_decay_resolved(f, np.stack([r.point for r in [*results, uniform]]),
                             np.stack([r.decay_transfer for r in [*results, uniform]]), plan.decay_distance, spans)
        decay = np.stack([level_decay_rate(r.point, r.decay_transfer, plan.decay_distance) for r in results])
        uniform_decay = level_decay_rate(uniform.point, uniform.decay_transfer, plan.decay_distance)
        ds = xr.Dataset(coords={
            "frequency": data_array(f, ("frequency",), "Hz", "frequency"),
            "sample": data_array(np.arange(count), ("sample",), "1", "random track sample index"),
            "support": data_array(np.arange(job.track.uniform_positions.size), ("support",), "1",
                                  "support index (from the left)"),
        })
        dims = ("sample", "frequency")
        ds["receptance"] = data_array(alpha, dims, "m/N", "point receptance of each random track")
        ds["decay_rate"] = data_array(decay, dims, "dB/m", f"decay rate over {plan.decay_distance:g} m, each track")
        ds["support_position"] = data_array(np.stack([r.positions for r in results]), ("sample", "support"), "m",
                                            "support position from the excitation point")
        for field, units, name in (("pad_stiffness", "N/m", "pad stiffness"), ("sleeper_mass", "kg", "sleeper mass"),
                                   ("ballast_stiffness", "N/m", "ballast stiffness")):
            values = np.stack([getattr(r.values.broadcast(job.track.uniform_positions.size), field) for r in results])
            ds[field] = data_array(values, ("sample", "support"), units, f"{name} per support")
        self._statistics(ds, "receptance_level", level_db(alpha), "dB re 1 m/N", "point receptance level")
        square = np.abs(alpha) ** 2
        ds["receptance_mean_square"] = data_array(square.mean(axis=0), ("frequency",), "m^2/N^2",
                                                  "mean of |receptance|^2 over samples")
        ds["receptance_mean_square_sem"] = data_array(_sem(square), ("frequency",), "m^2/N^2",
                                                      "Monte Carlo standard error of the mean of |receptance|^2")
        self._statistics(ds, "receptance_phase", np.degrees(np.angle(alpha)), "deg", "point receptance phase")
        self._statistics(ds, "decay_rate", decay, "dB/m", "decay rate")
        running = np.cumsum(level_db(alpha), axis=0) / np.arange(1, count + 1)[:, None]
        ds["receptance_level_running_mean"] = data_array(
            running, dims, "dB re 1 m/N", "mean point receptance level over samples 0..k (convergence in the count)")
        ds["uniform_receptance"] = data_array(uniform.point, ("frequency",), "m/N",
                                              "point receptance of the uniform (mean) track")
        ds["uniform_decay_rate"] = data_array(uniform_decay, ("frequency",), "dB/m",
                                              "decay rate of the uniform (mean) track")
        bands = third_octave_bands(f[0], f[-1])
        centre, lower, upper, counts = occupied_bands(f, *bands)  # a band without a frequency has no level
        note = sparse_bands_note(bands[0].size, counts)
        if note:
            log.warning("random_track: frequency grid too coarse for one-third-octave bands: %s; raise "
                        "frequency.num (now %d frequencies; or give more frequency.values)", note, f.size)
        banded = band_average(f, np.stack([square.mean(axis=0), np.abs(uniform.point) ** 2]), lower, upper)
        ds.coords["band"] = data_array(centre, ("band",), "Hz", "one-third-octave band centre frequency (exact)")
        ds.coords["band_label"] = data_array([nominal_label(c) for c in centre], ("band",), "Hz", "nominal band")
        ds["receptance_band_level"] = data_array(10 * np.log10(banded[0]), ("band",), "dB re 1 m^2/N^2",
                                                 "one-third-octave level of the mean |receptance|^2")
        ds["uniform_receptance_band_level"] = data_array(10 * np.log10(banded[1]), ("band",), "dB re 1 m^2/N^2",
                                                         "one-third-octave level of the uniform track's |receptance|^2")
        force = uniform_force = None
        if plan.roughness is not None:
            force, uniform_force = self._add_contact_force(ds, plan, alpha, uniform.point)
        if job.vibration is not None:
            self._add_vibration(ds, results, uniform, lower, upper)
            if force is not None:
                self._add_vibration(ds, results, uniform, lower, upper, plan.roughness, force, uniform_force)
        ds.attrs.update(self._attrs(plan, count))
        return ds

    @staticmethod
    def _add_contact_force(ds: xr.Dataset, plan: RandomTrackPlan, alpha: NDArray,
                           uniform: NDArray) -> tuple[NDArray, NDArray]:
        """Contact force per unit roughness of each sample and of the uniform track (eq. 5.7); returns both."""
        omega = 2 * np.pi * plan.job.frequency
        wheel = np.asarray(plan.wheel.receptance(omega), dtype=complex)
        contact = 1.0 / plan.contact_stiffness
        force = roughness_contact_force(wheel, contact, alpha)  # (S, F)
        uniform_force = roughness_contact_force(wheel, contact, uniform)
        ds["contact_force"] = data_array(force, ("sample", "frequency"), "N/m",
                                         "contact force per unit roughness F/r of each random track (eq. 5.7)")
        ds["uniform_contact_force"] = data_array(uniform_force, ("frequency",), "N/m",
                                                 "contact force per unit roughness F/r, uniform track (eq. 5.7)")
        ds["wheel_receptance"] = data_array(wheel, ("frequency",), "m/N",
                                            f"excited wheel's point receptance alpha_W ({plan.wheel.name} wheel)")
        ds["contact_receptance"] = data_array(contact, (), "m/N", "contact spring receptance alpha_C = 1/K_H")
        return force, uniform_force

    @staticmethod
    def _statistics(ds: xr.Dataset, name: str, values: NDArray, units: str, what: str) -> None:
        """``<name>_mean``, ``_std`` and ``_sem`` (Monte Carlo standard error of the mean) over samples."""
        ds[f"{name}_mean"] = data_array(values.mean(axis=0), ("frequency",), units, f"mean {what} over samples")
        ds[f"{name}_std"] = data_array(values.std(axis=0, ddof=1) if values.shape[0] > 1 else np.zeros(values.shape[1]),
                                       ("frequency",), units, f"standard deviation of the {what} over samples")
        ds[f"{name}_sem"] = data_array(_sem(values), ("frequency",), units,
                                       f"Monte Carlo standard error of the mean {what}")

    def _add_vibration(self, ds: xr.Dataset, results: list[SampleResult], uniform: SampleResult,
                       lower: NDArray, upper: NDArray, roughness: float | None = None,
                       force: NDArray | None = None, uniform_force: NDArray | None = None) -> None:
        """``<kind>_vibration`` per unit contact force (eq. 5.8) or, with ``roughness`` (m) and the contact
        forces per unit roughness, ``<kind>_roughness_vibration`` for that roughness (eq. 5.7-5.8)."""
        f = ds["frequency"].values
        per = "per unit force" if roughness is None else f"for {roughness:g} m roughness"
        infix = "" if roughness is None else "_roughness"
        for kind, per_force_units, what in (("rail", "m^3/(s^2 N^2)", "sum |v|^2 dz over 39 spans (eq. 5.8)"),
                                            ("sleeper", "m^2/(s^2 N^2)", "sum |v_s|^2 over 40 sleepers")):
            values = np.stack([getattr(r, f"{kind}_vibration") for r in results])
            base = getattr(uniform, f"{kind}_vibration")
            units = per_force_units
            if roughness is not None:
                values = roughness_vibration(values, force, roughness)
                base = roughness_vibration(base, uniform_force, roughness)
                units = per_force_units.replace("/(s^2 N^2)", "/s^2")
            name = f"{kind}{infix}_vibration"
            ds[name] = data_array(values, ("sample", "frequency"), units, f"{kind} {what} {per}")
            self._statistics(ds, f"{name}_level", 10 * np.log10(values), f"dB re 1 {units}",
                             f"{kind} vibration level {per}")
            ds[f"uniform_{name}"] = data_array(base, ("frequency",), units, f"uniform track: {kind} {what} {per}")
            banded = band_average(f, np.stack([values.mean(axis=0), base]), lower, upper)
            ds[f"{name}_band_level"] = data_array(10 * np.log10(banded[0]), ("band",), f"dB re 1 {units}",
                                                  f"one-third-octave level of the mean {kind} vibration {per}")
            ds[f"uniform_{name}_band_level"] = data_array(
                10 * np.log10(banded[1]), ("band",), f"dB re 1 {units}",
                f"one-third-octave level of the uniform track's {kind} vibration {per}")

    def _attrs(self, plan: RandomTrackPlan, count: int) -> dict[str, Any]:
        track, spec = plan.job.track, plan.job.track.spec
        attrs: dict[str, Any] = {
            "study": self.name, "rail_model": track.rail.name, "support": "discrete", "excitation": plan.excitation,
            "num_supports": int(track.uniform_positions.size), "spacing": float(track.mean_spacing()),
            "decay_distance": float(plan.decay_distance), "samples": int(count), "seed": int(spec.seed),
            "sampling_method": spec.method, "plot_sample": int(plan.plot_sample), "far_field": track.far_field,
            "solver": type(plan.job.solver).__name__,
        }
        if spec.method == "table":
            attrs["table_size"] = int(spec.table_size)
        for variable in spec.variables:
            attrs[f"random_{variable.name}"] = variable.label
        if plan.roughness is not None:
            attrs.update(roughness=float(plan.roughness), contact_stiffness=float(plan.contact_stiffness),
                         excited_wheel_model=plan.wheel.name)
        if plan.wheels is not None:
            attrs.update(vehicle_attrs(plan.wheels))
        if track.far_field == "periodic":
            attrs["far_field_track"] = (f"mean uniform track: spacing {track.mean_spacing():g} m, mean support values, "
                                        "from one mean spacing beyond each outermost random support")
        return attrs

    # -------------------------------------------------------------------------------------------

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """Mean vs uniform: pinned-pinned prominence, 1 kHz band levels; mean decay rates (finite only)."""
        f = dataset["frequency"].values
        uniform = level_db(dataset["uniform_receptance"].values)
        mean = 10 * np.log10(dataset["receptance_mean_square"].values)
        peak = _uniform_peak(f, uniform)
        metrics: dict[str, float] = {"uniform_pinned_pinned_frequency": peak}
        _, metrics["uniform_pinned_pinned_prominence"] = pinned_pinned_prominence(f, uniform, peak)
        metrics["mean_pinned_pinned_frequency"], metrics["mean_pinned_pinned_prominence"] = (
            pinned_pinned_prominence(f, mean, peak))
        labels = list(dataset["band_label"].values) if "band_label" in dataset.coords else []
        if SUMMARY_BAND in labels:
            i = labels.index(SUMMARY_BAND)
            metrics["mean_level_1000Hz"] = float(dataset["receptance_band_level"].values[i])
            metrics["uniform_level_1000Hz"] = float(dataset["uniform_receptance_band_level"].values[i])
            metrics["level_difference_1000Hz"] = metrics["mean_level_1000Hz"] - metrics["uniform_level_1000Hz"]
            for kind in ("rail", "sleeper", "rail_roughness", "sleeper_roughness"):
                if f"{kind}_vibration_band_level" in dataset:
                    metrics[f"{kind}_vibration_difference_1000Hz"] = float(
                        dataset[f"{kind}_vibration_band_level"].values[i]
                        - dataset[f"uniform_{kind}_vibration_band_level"].values[i])
        metrics["mean_decay_rate"] = float(np.nanmean(dataset["decay_rate_mean"].values))
        metrics["uniform_mean_decay_rate"] = float(np.nanmean(dataset["uniform_decay_rate"].values))
        return {k: v for k, v in metrics.items() if np.isfinite(v)}


def _sem(values: NDArray) -> NDArray:
    """Standard error of the mean over axis 0 (zero for a single sample)."""
    n = values.shape[0]
    return values.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else np.zeros(values.shape[1:])

