"""Receptance study: point and transfer receptances, decay rates of a track (thesis ch. 2, 4.5, 5.3, 6.2).

Config (besides ``rail``, ``track``, ``frequency``, ``n_jobs``, ``solver``):

- ``study.excitation``: ``midspan`` | ``sleeper``
- ``study.positions``: extra transfer-receptance positions, m from the excitation
- ``study.decay_spans``: spans n of the thesis decay rate (level drop over n d, divided by n d); the
  decay position n d must lie within :data:`MAX_DECAY_DISTANCE` (1000 m, as ``study.positions``), on
  the modelled supports with ``solver.far_field=free``, and where the response is still a double
  (:func:`check_decay_resolved`: refused after the solve where it underflows, e.g. 600 m at 50 Hz)
- ``study.tdr``: also compute the EN 15461-style track decay rate (needs supports beyond 66 bays)
- ``study.tdr_limits``: null, or ``iso3095``: check the TDR against the reference-track lower limits
  of ISO 3095:2013 Figure 3 (curve A vertical, curve B lateral, 250-5000 Hz;
  :mod:`railfw.kernels.tdr_limits`, docs/tdr_limits.md), the curve of the rail model's
  ``direction``; needs ``study.tdr=true`` and a frequency axis holding at least one of its bands.
  The result gets ``tdr_limit`` and ``tdr_margin`` on their own dimension ``limit_band`` (the bands
  of ``band`` the limit has a value for: no NaN fill) and the scalars ``tdr_meets_iso3095`` (1/0)
  and ``tdr_min_margin`` (dB/m)
- ``vehicle.*`` and ``track.preload.*``: with static wheel loads the track is the loaded one (each
  support's pad and ballast stiffness at its preload, :mod:`railfw.assembly.preload`); the Dataset then
  records the loads (attributes) and the per-support preloads and stiffnesses (dim ``support``)
- ``vehicle.wheel.*``, ``vehicle.contact.*``: the wheels off z = 0 stand on the rail as passive
  impedances (eq. 6.23-6.35, 7.7-7.11); the Dataset's receptances are then those with the wheels,
  beside ``receptance_unloaded`` (the same track without them), ``receptance_ratio``,
  ``interaction_force`` (dims ``wheel``, ``frequency``), ``wheel_receptance`` and ``contact_receptance``;
  ``study.without_wheels=false`` skips the wheel-free track (and the variables comparing with it)
"""

from __future__ import annotations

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
from railfw.errors import ConfigError, ModelDomainError
from railfw.interfaces import Study
from railfw.kernels.bands import (
    MIN_BAND_POINTS,
    band_average,
    nominal_label,
    occupied_bands,
    sparse_bands_note,
    third_octave_bands,
)
from railfw.kernels.decay import en15461_positions, level_decay_rate, track_decay_rate
from railfw.kernels.peaks import first_peak, level_db
from railfw.kernels.tdr_limits import DIRECTIONS, LIMIT_SOURCES, LIMITS, tdr_limit, tdr_margin
from railfw.solvers import TrackProblem, TrackResponse, TrackSolver, WaveScatteringSolver, solver_for
from railfw.studies import engine
from railfw.studies.dataset import data_array
from railfw.studies.uncertainty import (
    refuse_replaced_under_load,
    uncertainty_metrics,
    uncertainty_spec,
    with_uncertainty,
)
from railfw.studies.wheels import add_wheels, wheel_metrics
from railfw.suggest import closest_name

__all__ = ["ReceptanceStudy", "ReceptancePlan", "MAX_DECAY_DISTANCE", "check_decay_distance",
           "check_decay_resolved", "tdr_limits_setting", "tdr_direction", "check_limit_coverage", "add_tdr_limits"]

log = logging.getLogger(__name__)

#: farthest decay position, m from the excitation (as ``study.positions``): beyond it the level drop of
#: a track at low frequencies (about 11 dB/m at 50 Hz) leaves the range of double precision
MAX_DECAY_DISTANCE = 1000.0


def check_decay_distance(spans: int, spacing: float) -> float:
    """The decay position ``spans`` x ``spacing`` (m), refused beyond :data:`MAX_DECAY_DISTANCE`."""
    distance = spans * spacing
    if distance > MAX_DECAY_DISTANCE:
        most = int(MAX_DECAY_DISTANCE // spacing)
        raise ConfigError("study.decay_spans", spans,
                          f"puts the decay position {distance:.4g} m from the excitation, beyond the limit of "
                          f"{MAX_DECAY_DISTANCE:g} m (there the response of a track falls below double precision): "
                          f"at most {most} spans of {spacing:g} m")
    return distance


def check_decay_resolved(frequency: NDArray, point: NDArray, transfer: NDArray, distance: float, spans: int) -> None:
    """Refuse a decay position where the response (``transfer``, (..., F)) underflows double precision.

    There the level drop from ``point`` exceeds about 6000 dB: the decay rate would be inf or NaN.
    Checked after the solve, the only place the drop is known (it grows with the distance at each
    frequency's own rate, highest below the track's resonance).
    """
    a = np.abs(np.asarray(transfer))
    lost = ~np.isfinite(a) | (a < np.finfo(float).tiny)
    lost = lost.reshape(-1, lost.shape[-1]).any(axis=0)
    if not lost.any():
        return
    f = np.asarray(frequency)[lost]
    where = f"{f[0]:.4g} Hz" if f.size == 1 else f"{f.size} of {lost.size} frequencies, {f.min():.4g}-{f.max():.4g} Hz"
    top = np.abs(np.asarray(point)).reshape(-1, lost.size)[:, lost]
    with np.errstate(divide="ignore", invalid="ignore"):
        drop = float(np.nanmin(20 * np.log10(np.max(top, axis=0) / np.finfo(float).tiny)))
    raise ConfigError("study.decay_spans", spans,
                      f"the response {distance:.4g} m from the excitation underflows double precision at {where} "
                      f"(a level drop of more than {drop:.0f} dB, i.e. above {drop / distance:.3g} dB/m): no decay "
                      "rate there; lower study.decay_spans")


def _check_output_groups(rail) -> None:
    """Refuse a rail whose outputs form more than one group: a result has one ``output`` axis."""
    groups = list(dict.fromkeys(out.group for out in rail.outputs()[1:] if out.group is not None))
    if len(groups) > 1:
        raise ModelDomainError(f"rail model {rail.name!r}: its outputs form the groups {', '.join(groups)}, "
                               "but a result has one 'output' axis: give them one group")


@dataclass(frozen=True)
class ReceptancePlan:
    """A validated receptance computation: the track, frequencies (Hz), response positions (m)."""

    problem: TrackProblem
    frequency: NDArray
    positions: NDArray
    decay_distance: float
    tdr_positions: NDArray
    excitation: str
    n_jobs: int
    solver: TrackSolver
    far_field: str
    #: the static state of a loaded track (None: no wheels) and its settings
    preload: Any = None
    preload_settings: Any = None
    wheels: Any = None
    #: the same track without its passive wheels (None: no passive wheels)
    bare: TrackProblem | None = None
    #: ``study.tdr_limits`` (None: no check) and the direction of the limit curve checked
    tdr_limits: str | None = None
    tdr_direction: str = "vertical"
    #: ``study.uncertainty`` (None: one deterministic run; :mod:`railfw.studies.uncertainty`)
    uncertainty: Any = None
    #: the realisation of ``track.random.*`` computed (``track.random.sample``), or None
    random_sample: int | None = None


def _lost_ranges(frequency: NDArray, positions: NDArray, lost: NDArray) -> str:
    """'15 m (250-400 Hz), ...' for every position with a lost value."""
    return ", ".join(
        f"{positions[j]:g} m ({frequency[lost[:, j]].min():.4g}-{frequency[lost[:, j]].max():.4g} Hz)"
        for j in np.flatnonzero(lost.any(axis=0))
    )


def _flag_roundoff(ds: xr.Dataset, plan: ReceptancePlan, lost: NDArray) -> None:
    """Record transfer receptances below the solver's round-off floor; warn where a reported result uses them.

    ``lost`` (F, P). The decay-rate position and ``study.positions`` are reported on their own: a
    WARNING. The EN 15461 positions enter the TDR only through a sum dominated by the near ones
    (a lost far term changes it by far less than 0.01 dB): an INFO line and the flag variable.
    """
    ds["transfer_roundoff_limited"] = data_array(
        lost.T.astype(np.uint8), ("position", "frequency"), "1",
        "1 where the transfer receptance is below the solver's round-off floor (likely off by > 0.1 dB)",
    )
    positions, frequency = plan.positions, plan.frequency
    reported = np.ones(positions.size, dtype=bool)
    if plan.tdr_positions.size:
        reported &= ~np.isin(np.round(positions, 9), np.round(plan.tdr_positions, 9))
    reported |= np.isclose(positions, plan.decay_distance)
    headline, others = lost & reported, lost & ~reported
    if headline.any():
        log.warning(
            "%s: transfer receptances at %s are below its round-off floor: likely off by more than 0.1 dB, and "
            "so are decay rates using them (flagged in transfer_roundoff_limited); use solver.name=wave",
            type(plan.solver).__name__, _lost_ranges(frequency, positions, headline),
        )
    if others.any():
        log.info(
            "%s: far EN 15461 transfer receptances at %s are below its round-off floor (flagged in "
            "transfer_roundoff_limited); the TDR is dominated by the near positions and unaffected",
            type(plan.solver).__name__, _lost_ranges(frequency, positions, others),
        )


def tdr_limits_setting(study: Mapping[str, Any], with_tdr: bool) -> str | None:
    """``study.tdr_limits``: None (no check) or the name of a limit set of :data:`railfw.kernels.tdr_limits.LIMITS`.

    Refused: any other value, and a limit without ``study.tdr=true`` (there is no TDR to check).
    """
    value = study.get("tdr_limits")
    if value is None:
        return None
    if not isinstance(value, str) or value not in LIMITS:
        close = closest_name(value.strip().lower(), LIMITS) if isinstance(value, str) else None
        hint = f"; did you mean {close}?" if close else ""
        raise ConfigError("study.tdr_limits", value,
                          f"must be null or {' | '.join(LIMITS)} (ISO 3095:2013 reference-track TDR limits){hint}")
    if not with_tdr:
        raise ConfigError("study.tdr_limits", value, "needs study.tdr=true: the limits are checked against the TDR")
    return value


def tdr_direction(rail) -> str:
    """The limit curve of a rail model: its ``direction`` (vertical or lateral; vertical if it states neither)."""
    direction = getattr(rail, "direction", "vertical")
    if direction not in DIRECTIONS:
        log.warning("rail model %r states the direction %r, neither vertical nor lateral: its TDR is checked "
                    "against the vertical limit", getattr(rail, "name", type(rail).__name__), direction)
        return "vertical"
    return str(direction)


def check_limit_coverage(limits: str, direction: str, frequency: NDArray) -> None:
    """Refuse a frequency axis whose TDR bands hold none of the limit's bands; warn when it holds only some."""
    bands = third_octave_bands(frequency[0], frequency[-1])
    centre = occupied_bands(frequency, *bands)[0]
    covered = np.isfinite(tdr_limit(centre, direction, limits)) if centre.size else np.zeros(0, dtype=bool)
    table = LIMITS[limits][direction]
    low, high = min(table), max(table)
    if not covered.any():
        raise ConfigError("study.tdr_limits", limits,
                          f"the limit ({LIMIT_SOURCES[limits]}) has values in the bands {low:g}-{high:g} Hz, but the "
                          f"TDR of frequency {frequency[0]:g}-{frequency[-1]:g} Hz holds none of them: widen "
                          "frequency.start / frequency.stop")
    if covered.sum() < len(table):
        labels = [nominal_label(c) for c in centre[covered]]
        log.warning("tdr_limits: the frequency axis %g-%g Hz holds %d of the %d bands of the %s %s limit "
                    "(%s-%s Hz): the verdict tdr_meets_%s covers those bands only; set frequency.start <= %g "
                    "and frequency.stop >= %g for the whole check", frequency[0], frequency[-1], int(covered.sum()),
                    len(table), limits, direction, labels[0], labels[-1], limits, low, high)


def add_tdr_limits(ds: xr.Dataset, limits: str, direction: str) -> None:
    """``tdr_limit``, ``tdr_margin`` (dim ``limit_band``), ``tdr_meets_<limits>`` and ``tdr_min_margin`` (scalars).

    ``limit_band`` holds the bands of ``band`` the limit has a value for (the others are left out:
    no variable holds NaN); its values are those of ``band``, so ``ds.tdr.sel(band=ds.limit_band)``
    lines up with ``tdr_margin``. The verdict and the smallest margin are scalar variables, so that
    the excitation_comparison study stacks them per excitation.
    """
    centre = ds["band"].values
    result = tdr_margin(centre, ds["tdr"].values, direction, limits)
    keep = result.checked
    source = f"{LIMIT_SOURCES[limits]}, {direction}"
    limit = tdr_limit(centre[keep], direction, limits)
    margin = result.margin[keep]
    coords = {
        "limit_band": data_array(centre[keep], ("limit_band",), "Hz",
                                 "one-third-octave band centre (exact) of the bands the TDR limit covers"),
        "limit_band_label": data_array(ds["band_label"].values[keep], ("limit_band",), "Hz", "nominal band"),
    }
    variables = {
        "tdr_limit": data_array(limit, ("limit_band",), "dB/m", f"lower limit of the track decay rate ({source})"),
        "tdr_margin": data_array(margin, ("limit_band",), "dB/m",
                                 f"track decay rate minus its lower limit ({source}); < 0: below the limit"),
        f"tdr_meets_{limits}": data_array(float(result.meets), (), "1",
                                          f"1 if the TDR is at or above the limit in every band of limit_band "
                                          f"({source}), else 0"),
        "tdr_min_margin": data_array(float(np.min(margin)), (), "dB/m",
                                     f"smallest margin of the TDR over its lower limit ({source})"),
    }
    ds.update(xr.Dataset(variables, coords=coords))  # one merge
    ds.attrs.update(tdr_limits=limits, tdr_limits_source=LIMIT_SOURCES[limits], tdr_limits_direction=direction)


def preload_metrics(dataset: xr.Dataset) -> dict[str, float]:
    """Preload figures of a loaded track for tracking: the most loaded support (under a wheel)."""
    if "pad_preload" not in dataset:
        return {}
    pad = np.asarray(dataset["pad_preload"].values, dtype=float)
    top = int(np.argmax(pad))
    metrics = {
        "pad_preload_under_wheel": float(pad[top]),
        "ballast_preload_under_wheel": float(dataset["ballast_preload"].values[top]),
        "pad_stiffness_under_wheel": float(dataset["pad_stiffness"].values[top]),
        "ballast_stiffness_under_wheel": float(dataset["ballast_stiffness"].values[top]),
    }
    for name in ("load_balance", "preload_equivalent_modulus"):
        if name in dataset.attrs:
            metrics[name] = float(dataset.attrs[name])
    return metrics


class ReceptanceStudy(Study):
    """Point receptance, transfer receptances and decay rates of a rail on its supports."""

    name: ClassVar[str] = "receptance"
    description: ClassVar[str] = "point/transfer receptance and decay rates (thesis 2.4-2.5, 4.5, 5.3)"
    config_keys: ClassVar[tuple[str, ...]] = ("name", "excitation", "positions", "decay_spans", "tdr", "without_wheels",
                                              "tdr_limits", "uncertainty")
    #: one realisation of track.random.* with track.random.sample (railfw.assembly.random_layout)
    random_realisation: ClassVar[bool] = True
    uncertainty_outputs: ClassVar[tuple[str, ...]] = ("decay_rate", "tdr")

    def prepare(self, cfg: Mapping[str, Any]) -> ReceptancePlan:
        """Check what the study reads and assemble the problem; computes nothing."""
        study = cfg["study"]
        excitation = str(study.get("excitation"))
        solver = engine.solver_options(cfg)
        problem = build_track(cfg["rail"], cfg["track"], excitation, solver["far_field"], engine.seed(cfg))
        wheels = vehicle_config.wheels(cfg)
        from railfw.assembly.preload import preload_settings

        settings = preload_settings(cfg["track"])  # checked on unloaded runs too
        state = None
        if wheels.preloads:
            problem, state = load_realisation(problem, wheels, settings, cfg["track"])
        attached = vehicle_config.attachments(wheels, problem)
        bare = None
        if attached is not None:
            bare, problem = problem, replace(problem, attachments=attached)
            if not p.boolean(study, "without_wheels", "study", default=True):
                bare = None
        frequency = frequency_axis(cfg["frequency"])
        n_jobs = engine.n_jobs(cfg)
        spans = p.integer(study, "decay_spans", "study")
        with_tdr = p.boolean(study, "tdr", "study", default=True)
        limits = tdr_limits_setting(study, with_tdr)
        decay_distance = spans * problem.spacing
        tdr_x = en15461_positions(problem.spacing) if with_tdr else np.zeros(0)
        requested = engine.requested_positions(study)
        positions = np.unique(np.round(np.concatenate([[decay_distance], tdr_x, requested]), 9))
        if solver["far_field"] == "free":
            engine.check_coverage(problem, {"study.decay_spans": np.array([decay_distance]), "study.tdr": tdr_x,
                                            "study.positions": requested})
        check_decay_distance(spans, problem.spacing)  # after the coverage: too few supports is said first
        chosen = solver_for(problem, **solver)  # rejects impossible solver choices
        _check_output_groups(problem.rail)
        if isinstance(chosen, WaveScatteringSolver):
            chosen.outer_ports = False  # the study reads the support nearest the excitation only: cost independent of N
        warn_outside_validity(problem.rail, frequency)
        direction = "vertical"
        if limits is not None:
            direction = tdr_direction(problem.rail)
            check_limit_coverage(limits, direction, frequency)
        far_field = solver["far_field"] if problem.support == "discrete" else "none"
        uncertainty = uncertainty_spec(cfg, engine.seed(cfg))
        if wheels.preloads:
            refuse_replaced_under_load(uncertainty)
        return ReceptancePlan(
            problem, frequency, positions, decay_distance, tdr_x, excitation, n_jobs, chosen, far_field,
            state, settings, wheels if wheels.positions.size else None, bare, limits, direction,
            uncertainty, realisation_sample(cfg["track"]),
        )

    def compute(self, plan: ReceptancePlan, progress: bool = False) -> xr.Dataset:
        """Solve a prepared plan and build its Dataset (with ``study.uncertainty``: and its samples)."""
        start = time.perf_counter()
        [ds] = self.compute_many([plan], progress)
        if plan.uncertainty is None:
            return ds
        return with_uncertainty(ds, type(self), plan.uncertainty, self.uncertainty_outputs, plan.n_jobs,
                                time.perf_counter() - start, progress)

    def compute_many(self, plans: list[ReceptancePlan], progress: bool = False) -> list[xr.Dataset]:
        """Solve several prepared plans sharing one frequency axis and ``n_jobs`` in one frequency map."""
        cases = [(problem, plan.positions, plan.solver, np.array([engine.nearest_support(problem)]))
                 for plan in plans for problem in (plan.problem, plan.bare) if problem is not None]
        responses = iter(engine.solve_tracks(cases, plans[0].frequency, plans[0].n_jobs, progress))
        out = []
        for plan in plans:
            response = next(responses)
            bare = next(responses) if plan.bare is not None else None
            out.append(self._finish(plan, response, bare))
        return out

    def _finish(self, plan: ReceptancePlan, response: TrackResponse, bare: TrackResponse | None = None) -> xr.Dataset:
        problem = plan.problem
        decay_index = int(np.argmin(np.abs(plan.positions - plan.decay_distance)))
        check_decay_resolved(plan.frequency, response.point[:, 0], response.transfer[:, decay_index],
                             plan.decay_distance, round(plan.decay_distance / problem.spacing))
        ds = self._dataset(
            problem, plan.frequency, plan.positions, response, plan.decay_distance, plan.tdr_positions, plan.excitation
        )
        lost = plan.solver.roundoff_limited(problem, response.point[:, 0], response.transfer)
        if lost is not None and lost.any():
            _flag_roundoff(ds, plan, lost)
        low, high = problem.rail.valid_frequency_range
        ds.attrs.update(
            rail_valid_frequency_range=f"{low:g}-{high:g} Hz",
            solver=type(plan.solver).__name__,
            far_field=plan.far_field,
        )
        if plan.random_sample is not None:
            ds.attrs["random_track_sample"] = plan.random_sample
        if plan.preload is not None:
            self._add_preload(ds, plan)
        if plan.wheels is not None:
            add_wheels(ds, plan, response, bare)
        if plan.tdr_limits is not None:
            add_tdr_limits(ds, plan.tdr_limits, plan.tdr_direction)
        return ds

    @staticmethod
    def _add_preload(ds: xr.Dataset, plan: ReceptancePlan) -> None:
        """Loads (attributes) and per-support preloads and dynamic stiffnesses of a loaded track."""
        state, values = plan.preload, plan.problem.values.broadcast()
        n = state.pad_preload.size  # a continuous foundation: one entry, the wheel defining it (uniform)
        ds.coords["support_position"] = data_array(
            state.support_positions, ("support",), "m", "support position from the excitation point"
        )
        ds["pad_preload"] = data_array(state.pad_preload, ("support",), "N", "static pad preload (eq. 4.10)")
        ds["ballast_preload"] = data_array(state.ballast_preload, ("support",), "N",
                                           "static ballast preload (eq. 4.10)")
        ds["pad_stiffness"] = data_array(values.pad_stiffness[:n], ("support",), "N/m",
                                         "dynamic pad stiffness at the preload")
        ds["ballast_stiffness"] = data_array(values.ballast_stiffness[:n], ("support",), "N/m",
                                             "dynamic ballast stiffness at the preload")
        ds.attrs.update(
            preload_method=plan.preload_settings.method,
            preload_domain_length=float(plan.preload_settings.domain_length),
            preload_ballast=plan.preload_settings.ballast,
            load_balance=float(state.load_balance),
            preload_equivalent_modulus=float(state.equivalent_modulus),
        )

    def _dataset(self, problem, frequency, positions, response, decay_distance, tdr_x, excitation) -> xr.Dataset:
        rail = problem.rail
        outputs = rail.outputs()
        point = response.point
        primary = point[:, 0]
        transfer = response.transfer
        # one Dataset call: each later ``ds[name] = ...`` would merge the whole Dataset again
        # (docs/performance.md, "Two cores of a shared VM (2026-12-23)")
        variables = {
            "receptance": data_array(primary, ("frequency",), outputs[0].units, outputs[0].long_name),
            "transfer_receptance": data_array(
                transfer.T, ("position", "frequency"), outputs[0].units, f"transfer {outputs[0].long_name}"
            ),
        }
        groups: dict[str, list[int]] = {}
        for i, out in enumerate(outputs[1:], start=1):
            if out.group is None:
                variables[out.name] = data_array(point[:, i], ("frequency",), out.units, out.long_name)
            else:
                groups.setdefault(out.group, []).append(i)
        decay_index = int(np.argmin(np.abs(positions - decay_distance)))
        variables["decay_rate"] = data_array(
            level_decay_rate(primary, transfer[:, decay_index], decay_distance),
            ("frequency",),
            "dB/m",
            f"decay rate over {decay_distance:g} m (level drop / distance)",
        )
        coords = {
            "frequency": data_array(frequency, ("frequency",), "Hz", "frequency"),
            "position": data_array(positions, ("position",), "m", "distance along the rail from the excitation"),
        }
        for group, idx in groups.items():  # at most one (_check_output_groups)
            units = [outputs[i].units for i in idx]
            variables[group] = data_array(
                point[:, idx].T,
                ("output", "frequency"),
                units[0] if len(set(units)) == 1 else "see output_units",
                f"{group.replace('_', ' ')} at the excitation point",
            )
            coords["output"] = data_array([outputs[i].name for i in idx], ("output",), "1", "response quantity")
            coords["output_units"] = data_array(units, ("output",), "1", "units of each response quantity")
        sleeper = self._sleeper_receptance(problem, frequency, response)
        if sleeper is not None:
            variables["sleeper_receptance"] = sleeper
        if tdr_x.size:
            tdr_variables, tdr_coords = self._tdr(frequency, positions, transfer, tdr_x)
            variables.update(tdr_variables)
            coords.update(tdr_coords)
        ds = xr.Dataset(variables, coords=coords)
        ds.attrs.update(
            study=self.name,
            rail_model=rail.name,
            support=problem.support,
            excitation=excitation,
            num_supports=int(problem.positions.size) if problem.support == "discrete" else 0,
            spacing=float(problem.spacing),
            decay_distance=float(decay_distance),
        )
        return ds

    @staticmethod
    def _sleeper_receptance(problem: TrackProblem, frequency: NDArray, response: TrackResponse) -> xr.DataArray | None:
        """:func:`railfw.studies.engine.sleeper_receptance` as a variable (None without sleepers)."""
        sleeper = engine.sleeper_receptance(problem, frequency, response)
        if sleeper is None:
            return None
        where = ("under the excitation" if problem.support == "continuous"
                 else f"at z = {problem.positions[engine.nearest_support(problem)]:g} m")
        return data_array(sleeper, ("frequency",), "m/N", f"sleeper displacement {where} per unit force (eq. 2.18b)")

    @staticmethod
    def _tdr(frequency: NDArray, positions: NDArray, transfer: NDArray, tdr_x: NDArray) -> tuple[
            dict[str, xr.DataArray], dict[str, xr.DataArray]]:
        """EN 15461-style TDR, narrow band and per one-third-octave band (docs/theory/decay.md#band-averaging):
        its variables and its band coordinates.

        Only bands holding at least one frequency are kept; ``tdr_points`` counts the frequencies of
        each band, and a grid that leaves bands empty or under :data:`MIN_BAND_POINTS` is warned about.
        """
        idx = np.searchsorted(positions, np.round(tdr_x, 9))
        squared = np.abs(transfer[:, idx]) ** 2  # (F, 29)
        narrow = data_array(
            track_decay_rate(squared, tdr_x),
            ("frequency",),
            "dB/m",
            "track decay rate, narrow band (EN 15461 positions)",
        )
        bands = third_octave_bands(frequency[0], frequency[-1])
        centre, lower, upper, counts = occupied_bands(frequency, *bands)
        note = sparse_bands_note(bands[0].size, counts)
        if note:
            log.warning("tdr: frequency grid too coarse for one-third-octave bands: %s (see tdr_points); raise "
                        "frequency.num (now %d frequencies; or give more frequency.values)", note, frequency.size)
        banded = band_average(frequency, squared.T, lower, upper).T  # (B, 29)
        coords = {
            "band": data_array(centre, ("band",), "Hz", "one-third-octave band centre frequency (exact)"),
            "band_label": data_array([nominal_label(c) for c in centre], ("band",), "Hz", "nominal band"),
        }
        variables = {
            "tdr_narrowband": narrow,
            "tdr": data_array(track_decay_rate(banded, tdr_x), ("band",), "dB/m", "track decay rate (EN 15461 style)"),
            "tdr_points": data_array(counts, ("band",), "1",
                                     f"narrow-band frequencies averaged in the band (< {MIN_BAND_POINTS}: too coarse)"),
        }
        return variables, coords

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        """Scalar metrics for tracking; a metric that is undefined (no peak, non-finite data) is omitted."""
        frequency = dataset["frequency"].values
        level = level_db(dataset["receptance"].values)
        decay = dataset["decay_rate"].values
        lowest = first_peak(frequency, dataset["receptance"].values, prominence_db=1.0)
        metrics: dict[str, float] = {}
        finite_level = np.isfinite(level)
        if finite_level.any():
            top = int(np.argmax(np.where(finite_level, level, -np.inf)))
            metrics["max_receptance_db"] = float(level[top])
            metrics["max_receptance_frequency"] = float(frequency[top])
        if lowest is not None:  # the lowest resonance, also where it rises from the grid's start
            metrics["first_peak_frequency"] = lowest
        finite_decay = np.isfinite(decay)
        if finite_decay.any():
            metrics["mean_decay_rate"] = float(np.mean(decay[finite_decay]))
            metrics["max_decay_rate_frequency"] = float(frequency[np.argmax(np.where(finite_decay, decay, -np.inf))])
        for limits in LIMITS:  # the verdict before the bands: among the headline figures the CLI prints
            if f"tdr_meets_{limits}" in dataset:
                metrics[f"tdr_meets_{limits}"] = float(dataset[f"tdr_meets_{limits}"].values)
                metrics["tdr_min_margin"] = float(dataset["tdr_min_margin"].values)
        if "tdr" in dataset:
            for label, value in zip(dataset["band_label"].values, dataset["tdr"].values, strict=True):
                metrics[f"tdr_{label}Hz"] = float(value)
        metrics.update(uncertainty_metrics(dataset, ("tdr",)))  # a Monte Carlo's spread at 1 kHz
        metrics.update(wheel_metrics(dataset))
        metrics.update(preload_metrics(dataset))
        return {name: value for name, value in metrics.items() if np.isfinite(value)}
