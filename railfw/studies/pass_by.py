"""Pass-by noise: the rolling noise of a passing train at a microphone, and its CNOSSOS-EU transfer functions.

Built on :class:`~railfw.studies.train_noise.TrainNoiseStudy` (every ``study.*`` key of it
applies; its Dataset is kept whole): the sound power of rail, sleepers and wheels per wagon length
of one rail, for the train of ``study.group`` wheels per ``study.wagon_length``, then

The train noise runs on the finite layout of ``track.num_supports`` supports (``solver.far_field``
is not read) and on its own log-spaced grid of ``study.points_per_band`` frequencies per band over
``study.bands`` (``frequency.*`` is not read), so that every band is covered.

- rail and sleepers: incoherent line sources moving with the train over its length
  L = ``study.vehicles`` x ``study.wagon_length``, W' = 2 W / wagon length (both rails at the
  track's centre line);
- wheels: moving point sources, one per wheel of each rail, W per wheel = W_wagon / axles;
- propagation (:mod:`railfw.kernels.propagation`): free field plus a rigid ground image added in
  energy (``study.ground``), the CNOSSOS-EU horizontal directivity (``study.directivity``), the
  microphone at ``study.receiver.distance`` from the centre line and ``study.receiver.height`` above
  the rail head; the exposure within the ISO 3095 pass-by time T_p = L / v (front to rear passing
  the microphone) gives L_pAeq,Tp per band and A-weighted, per component and in total;
- CNOSSOS-EU (:mod:`railfw.kernels.cnossos`): the track and vehicle transfer functions per axle
  L_H,TR, L_H,VEH from the same powers and the total roughness level, written as
  ``cnossos_transfer.csv`` into the run folder (:func:`transfer_table_text`, :func:`read_transfer_table`).

docs/theory/propagation.md, "The pass-by study"; docs/studies.md.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw.errors import ConfigError
from railfw.interfaces import Study
from railfw.kernels.cnossos import source_power_level, transfer_level
from railfw.kernels.propagation import (
    GROUND_MODELS,
    moving_line_exposure,
    moving_point_exposure,
    pass_by_level,
    pass_by_time,
    transit_exposure_level,
)
from railfw.kernels.weighting import a_weighted_total
from railfw.parameter_tables import read_text_file
from railfw.studies import engine
from railfw.studies.dataset import data_array
from railfw.studies.train_noise import TrainNoisePlan, TrainNoiseStudy
from railfw.studies.uncertainty import (
    UncertaintySpec,
    refuse_replaced_under_load,
    uncertainty_metrics,
    uncertainty_spec,
    with_uncertainty,
)

__all__ = ["PassByStudy", "PassByPlan", "SOURCE_HEIGHTS", "RAIL_HEAD_HEIGHT", "transfer_table_text",
           "read_transfer_table", "DIRECTIVITIES"]

log = logging.getLogger(__name__)

#: height of the rail head above the reflecting ground plane (m): the sleeper top, 0.2 m below it
RAIL_HEAD_HEIGHT = 0.2
#: source heights above the rail head (m): the rail's centre, the sleeper top, the wheel's centre
SOURCE_HEIGHTS = {"rail_head": -0.02, "rail_foot": -0.15, "rail": -0.08, "sleeper": -0.2, "wheel": 0.46}
def _grid(bands: Any, per_band: int) -> dict[str, Any]:
    """The log-spaced frequency axis over the one-third-octave bands ``bands`` [first, last] (Hz):
    ``per_band`` points per band, from the first band's lower to the last band's upper edge."""
    from railfw.kernels.bands import third_octave_bands

    try:
        low, high = float(bands[0]), float(bands[1])
    except (TypeError, ValueError):
        raise ConfigError("study.bands", bands, "[first, last] nominal band centres in Hz, 10-20000") from None
    if not 10.0 <= low < high <= 20000.0:
        raise ConfigError("study.bands", list(bands), "[first, last] nominal band centres in Hz, 10-20000")
    centre, lower, upper = third_octave_bands(low, high)
    return {"start": float(lower[0]) * 0.999, "stop": float(upper[-1]) * 1.001, "num": int(per_band * centre.size + 1),
            "spacing": "log"}


#: ``study.directivity``
DIRECTIVITIES = ("cnossos", "none")
#: the pass-by components summed into the total (rail = head + foot)
TOTAL = ("rail", "sleeper", "wheel")


@dataclass(frozen=True)
class PassByPlan:
    """The train-noise plan and the pass-by geometry."""

    noise: TrainNoisePlan
    vehicles: int
    wagon_length: float
    axles: NDArray
    distance: float
    height: float
    ground: str
    directivity: bool
    speed: float
    uncertainty: UncertaintySpec | None = None


class PassByStudy(Study):
    """L_pAeq,Tp of a passing train at a microphone, per component, and the CNOSSOS-EU transfer functions."""

    name: ClassVar[str] = "pass_by"
    description: ClassVar[str] = "pass-by level at a microphone (ISO 3095) and CNOSSOS-EU transfer functions"
    config_keys: ClassVar[tuple[str, ...]] = (*TrainNoiseStudy.config_keys, "vehicles", "receiver", "ground",
                                              "directivity", "points_per_band")
    #: one realisation of track.random.* with track.random.sample (railfw.assembly.random_layout)
    random_realisation: ClassVar[bool] = True
    uncertainty_outputs: ClassVar[tuple[str, ...]] = ("pass_by_level_a", "component_pass_by_level_a", "pass_by_level",
                                                      "sound_power_level_a")

    def prepare(self, cfg: Mapping[str, Any]) -> PassByPlan:
        """The train_noise plan of the same configuration and the checked geometry; computes nothing."""
        study = cfg["study"]
        vehicles = p.integer(study, "vehicles", "study", low=1, high=200)
        receiver = study.get("receiver") or {}
        if not isinstance(receiver, Mapping) or set(receiver) - {"distance", "height"}:
            raise ConfigError("study.receiver", receiver, "a node {distance: m from the track centre, height: m above "
                              "the rail head}")
        distance = p.positive({"distance": 7.5, **receiver}, "distance", "study.receiver", low=1.0, high=1000.0,
                              unit="m")
        height = p.non_negative({"height": 1.2, **receiver}, "height", "study.receiver", high=100.0, unit="m")
        ground = p.choice({"ground": "rigid_incoherent", **study}, "ground", GROUND_MODELS, "study")
        directivity = p.choice({"directivity": "cnossos", **study}, "directivity", DIRECTIVITIES, "study")
        per_band = p.integer({"points_per_band": 24, **study}, "points_per_band", "study", low=3, high=400)
        inner = {k: v for k, v in study.items() if k in TrainNoiseStudy.config_keys and k != "uncertainty"}
        bands = inner.get("bands") or [50, 5000]
        if not isinstance(bands, list | tuple) or len(bands) != 2:
            raise ConfigError("study.bands", bands, "[first, last] nominal band centres in Hz, 10-20000")
        frequency = _grid(bands, per_band)
        solver = {**(cfg.get("solver") or {}), "far_field": "free"}  # the train's finite track of N supports
        noise = TrainNoiseStudy().prepare({**cfg, "frequency": frequency, "solver": solver,
                                           "study": {**inner, "name": TrainNoiseStudy.name}})
        wagon = float(noise.attrs["wagon_length"])
        group = np.asarray(study.get("group"), dtype=float)
        axles = np.sort(np.mod(group, wagon))  # each wheel of the group from its wagon's front (m)
        uncertainty = uncertainty_spec(cfg, engine.seed(cfg))
        if noise.attrs["preload"] == "true":
            refuse_replaced_under_load(uncertainty)
        return PassByPlan(noise, vehicles, wagon, axles, distance, height, ground, directivity == "cnossos",
                          float(noise.speed), uncertainty)

    def compute(self, plan: PassByPlan, progress: bool = False) -> xr.Dataset:
        """The train_noise Dataset with the pass-by levels and the transfer functions added."""
        start = time.perf_counter()
        ds = self._pass_by(plan, progress)
        if plan.uncertainty is None:
            return ds
        return with_uncertainty(ds, type(self), plan.uncertainty, self.uncertainty_outputs, plan.noise.n_jobs,
                                time.perf_counter() - start, progress)

    def _pass_by(self, plan: PassByPlan, progress: bool) -> xr.Dataset:
        ds = TrainNoiseStudy().compute(plan.noise, progress=progress)
        centre = ds["band"].values
        components = [str(c) for c in ds["component"].values]
        power = ds["sound_power"].values  # (component, band), W per wagon length of one rail
        length = plan.vehicles * plan.wagon_length
        duration = float(pass_by_time(length, plan.speed))
        receiver = RAIL_HEAD_HEIGHT + plan.height
        exposure = np.zeros_like(power)  # within the pass-by time T_p (L_pAeq,Tp)
        whole = np.zeros_like(power)  # of the whole pass (TEL)
        for i, component in enumerate(components):
            source = RAIL_HEAD_HEIGHT + SOURCE_HEIGHTS[component]
            geometry = dict(frequency=centre, horizontal=plan.directivity, ground=plan.ground)
            if component == "wheel":  # one point source per wheel of each rail
                per_wheel = 2 * power[i] / plan.axles.size
                offsets = (np.arange(plan.vehicles)[:, None] * plan.wagon_length + plan.axles[None, :]).ravel()
                exposure[i] = sum(moving_point_exposure(per_wheel, plan.speed, plan.distance, source, receiver,
                                                        window=(-s / plan.speed, duration - s / plan.speed), **geometry)
                                  for s in offsets)
                whole[i] = offsets.size * moving_point_exposure(per_wheel, plan.speed, plan.distance, source, receiver,
                                                                **geometry)
            else:  # both rails' line sources along the train
                line = (2 * power[i] / plan.wagon_length, length, plan.speed, plan.distance, source, receiver)
                exposure[i] = moving_line_exposure(*line, window=(0.0, duration), **geometry)
                whole[i] = moving_line_exposure(*line, **geometry)
        level = pass_by_level(exposure, duration)
        ds["component_pass_by_level"] = data_array(level, ("component", "band"), "dB re 20 uPa",
                                                   "L_pAeq,Tp of each component, one-third-octave bands (ISO 3095)")
        ds["component_pass_by_level_a"] = data_array(a_weighted_total(level, centre), ("component",), "dB(A) re 20 uPa",
                                                     "A-weighted L_pAeq,Tp of each component")
        summed = [components.index(c) for c in TOTAL if c in components]
        total = exposure[summed].sum(axis=0)
        ds["pass_by_level"] = data_array(pass_by_level(total, duration), ("band",), "dB re 20 uPa",
                                         "L_pAeq,Tp of the train (rail, sleepers, wheels), one-third-octave bands")
        ds["pass_by_level_a"] = data_array(a_weighted_total(ds["pass_by_level"].values, centre), (), "dB(A) re 20 uPa",
                                           "A-weighted pass-by level L_pAeq,Tp (ISO 3095)")
        ds["transit_exposure_level"] = data_array(
            a_weighted_total(transit_exposure_level(whole[summed].sum(axis=0), duration), centre), (), "dB(A) re 20 uPa",
            "transit exposure level TEL (ISO 3095), A-weighted")
        self._cnossos(ds, plan, components, power)
        shares = {c: 10 ** (float(ds["component_pass_by_level_a"].sel(component=c)) / 10) for c in TOTAL
                  if c in components}
        whole_a = 10 ** (float(ds["pass_by_level_a"]) / 10)
        log.info("pass_by: L_pAeq,Tp %.1f dB(A) at %g m, %g m above the rail head: %s", float(ds["pass_by_level_a"]),
                 plan.distance, plan.height, ", ".join(f"{c} {10 * np.log10(e):.1f} dB(A) ({100 * e / whole_a:.0f} %)"
                                                       for c, e in shares.items()))
        ds.attrs.update(study=self.name, vehicles=plan.vehicles, train_length=length, pass_by_time=duration,
                        receiver_distance=plan.distance, receiver_height=plan.height, ground=plan.ground,
                        directivity="cnossos" if plan.directivity else "none", axles_per_vehicle=int(plan.axles.size),
                        rail_head_height=RAIL_HEAD_HEIGHT)
        return ds

    @staticmethod
    def _cnossos(ds: xr.Dataset, plan: PassByPlan, components: list[str], power: NDArray) -> None:
        axles = int(plan.axles.size)
        roughness = ds["roughness_level"].values
        track = 2 * (power[components.index("rail")] + power[components.index("sleeper")])  # both rails, W/vehicle
        ds["total_roughness_level"] = data_array(roughness, ("band",), "dB re 1 um",
                                                 "L_R,TOT: total effective roughness level at the wavelength v / f")
        ds["track_transfer_level"] = data_array(transfer_level(track, roughness, axles), ("band",), "dB",
                                                "L_H,TR: track transfer function per axle (CNOSSOS-EU, Directive "
                                                "2015/996, Annex II 2.3.2), dB re 1 pW per um^2")
        lw0 = source_power_level(roughness, ds["track_transfer_level"].values, axles)
        if "wheel" in components:
            wheel = 2 * power[components.index("wheel")]
            ds["vehicle_transfer_level"] = data_array(transfer_level(wheel, roughness, axles), ("band",), "dB",
                                                      "L_H,VEH: vehicle (wheel) transfer function per axle "
                                                      "(CNOSSOS-EU), dB re 1 pW per um^2")
            lw0 = 10 * np.log10(10 ** (lw0 / 10) + 10 ** (source_power_level(
                roughness, ds["vehicle_transfer_level"].values, axles) / 10))
        ds["cnossos_power_level"] = data_array(lw0, ("band",), "dB re 1 pW",
                                               "L_W,0 = L_R,TOT + L_H,TR (+ L_H,VEH, in energy) + 10 lg N_a: one vehicle")

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """L_pAeq,Tp (dB(A)), TEL, each component's level, the train_noise metrics."""
        metrics = {"pass_by_level_a": float(dataset["pass_by_level_a"]),
                   "transit_exposure_level": float(dataset["transit_exposure_level"])}
        total = 10 ** (float(dataset["pass_by_level_a"]) / 10)
        for c, value in zip(dataset["component"].values, dataset["component_pass_by_level_a"].values, strict=True):
            metrics[f"pass_by_level_a_{c}"] = float(value)
            if c in TOTAL:
                metrics[f"pass_by_share_{c}"] = 10 ** (float(value) / 10) / total  # share of the A-weighted energy
        metrics.update(uncertainty_metrics(dataset, ("pass_by_level_a", "component_pass_by_level_a")))
        metrics.update(TrainNoiseStudy().summary(dataset))
        return {k: v for k, v in metrics.items() if np.isfinite(v)}

    def result_files(self, dataset: xr.Dataset) -> dict[str, str]:
        """``cnossos_transfer.csv``: the transfer functions in the band layout of the Directive's tables."""
        return {"cnossos_transfer.csv": transfer_table_text(dataset)}


#: columns of :func:`transfer_table_text`
TABLE_COLUMNS = ("frequency_hz", "total_roughness_level_db", "track_transfer_level_db", "vehicle_transfer_level_db")


def transfer_table_text(dataset: xr.Dataset) -> str:
    """The CNOSSOS-EU transfer functions of a pass_by Dataset as CSV, one row per one-third-octave band."""
    labels = dataset["band_label"].values
    vehicle = dataset["vehicle_transfer_level"].values if "vehicle_transfer_level" in dataset else None
    lines = [
        "# railfw pass_by: CNOSSOS-EU rolling-noise transfer functions (Commission Directive (EU) 2015/996, Annex II "
        "2.3.2), derived from the physical track model",
        f"# speed {float(dataset.attrs['speed']):g} m/s; {int(dataset.attrs['axles_per_vehicle'])} axles per vehicle; "
        f"L_W,0 = L_R,TOT + L_H,TR + 10 lg N_a (+ L_H,VEH in energy)",
        "# frequency_hz: nominal one-third-octave band centre (Hz); total_roughness_level_db: L_R,TOT (dB re 1 um) "
        "at the wavelength speed / frequency;",
        "# track_transfer_level_db: L_H,TR per axle (dB re 1 pW per um^2); vehicle_transfer_level_db: L_H,VEH per "
        "axle (dB re 1 pW per um^2; empty without a wheel radiation model)",
        ",".join(TABLE_COLUMNS),
    ]
    for i, label in enumerate(labels):
        row = [str(label), f"{dataset['total_roughness_level'].values[i]:.4f}",
               f"{dataset['track_transfer_level'].values[i]:.4f}",
               "" if vehicle is None else f"{vehicle[i]:.4f}"]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def read_transfer_table(path: str, key: str = "file") -> dict[str, NDArray]:
    """The columns of a :func:`transfer_table_text` file (an empty vehicle column reads as NaN)."""
    text = read_text_file(path, key, what="a CNOSSOS transfer table (railfw pass_by)")
    rows = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]
    header = tuple(rows[0].split(","))
    if header != TABLE_COLUMNS:
        raise ConfigError(key, path, f"header {rows[0][:60]!r}; expected {','.join(TABLE_COLUMNS)}")
    values = np.array([[float(x) if x else np.nan for x in r.split(",")] for r in rows[1:]])
    return {name: values[:, j] for j, name in enumerate(TABLE_COLUMNS)}
