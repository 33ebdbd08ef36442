"""Dispersion study: complex wavenumbers, decay rates and cut-on frequencies of a rail's waves.

Thesis Fig. 2.4, 2.6-2.8 (double Timoshenko beam) and 3.6-3.9, 3.19 (multiple beam): the waves of
an infinite uniform rail, free or on a continuous foundation, undamped or damped.

Config (besides ``rail``, ``track``, ``frequency``):

- ``study.support``: ``free`` (the rail alone) | ``supported`` (the rail on the continuous
  foundation of ``track``: per-length values = per-support values / ``track.spacing``, eq. 2.23,
  3.20; whatever ``track.support`` says, a dispersion relation needs a uniform waveguide)
- ``study.damped``: ``false`` sets every loss factor -- ``rail.loss_factor``,
  ``track.pad.loss_factor``, ``track.ballast.loss_factor`` -- to 0 before building the model
- ``study.reference_frequency``: Hz where the waves are numbered (default null: the top of the
  frequency axis, where most waves propagate); if set, the waves are also labelled there

The n waves towards +z (Im k <= 0, eq. 2.12-2.17) are followed across frequency
(:func:`railfw.kernels.dispersion.branch_order`) and numbered I, II, ... at the reference
frequency; ``cuton_frequency`` holds the free rail's cut-on frequencies (k = 0, eq. 2.13), one per
wave (:func:`_assign_cutons`); the decay rate is 8.686 |Im k| dB/m (eq. 2.24); ``wave_label`` is the
numeral and the degree of freedom carrying most kinetic energy. Without damping the wave identity
through exceptional points follows a stated convention (:func:`_resolve_exceptional_points`).
The numbering, the cut-on assignment, exceptional points and the sleeper-resonance pole:
docs/theory/rail_models.md, "Dispersion study: numbering, cut-ons, exceptional points".
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railfw import params as p
from railfw import registry
from railfw.assembly.frequency import frequency_axis, warn_outside_validity
from railfw.assembly.track import build_rail, build_track
from railfw.errors import ConfigError, ModelDomainError, PluginError
from railfw.interfaces import RailModel, Study
from railfw.kernels.dispersion import branch_order, decay_rate_per_wave, energy_fractions, reorder_waves
from railfw.kernels.waveguide import cuton_frequencies, stack_matrix, supported_stiffness, waveguide_modes
from railfw.parallel.policy import frequency_chunks
from railfw.solvers.base import TrackProblem
from railfw.solvers.continuous import foundation_stiffness
from railfw.studies.dataset import data_array

__all__ = ["DispersionStudy", "DispersionPlan", "SUPPORTS", "roman"]

SUPPORTS = ("free", "supported")
_ROMAN = ((10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I"))


def roman(number: int) -> str:
    """Roman numeral of a positive integer (wave I, II, ... as in the thesis)."""
    out = []
    for value, letters in _ROMAN:
        while number >= value:
            out.append(letters)
            number -= value
    return "".join(out)


def _undamped(rail_node: Mapping[str, Any], track_node: Mapping[str, Any]) -> tuple[dict, dict]:
    """Copies of the rail and track nodes with every loss factor set to 0."""
    rail = copy.deepcopy(dict(rail_node))
    if "loss_factor" in rail:
        rail["loss_factor"] = 0.0
    track = copy.deepcopy(dict(track_node))
    for part in ("pad", "ballast"):
        if isinstance(track.get(part), Mapping):
            track[part] = {**track[part], "loss_factor": 0.0}
    return rail, track


def _models_with_matrices() -> list[str]:
    names = []
    for name in registry.available("rails"):
        try:
            cls = registry.load("rails", name)
        except PluginError:  # a broken plugin is reported by railfw-plugins
            continue
        if cls.has_waveguide_matrices():
            names.append(name)
    return names


def _refuse_rail_model(name: str, why: str) -> None:
    usable = ", ".join(_models_with_matrices()) or "none installed"
    raise ConfigError(
        "rail.model", name,
        f"the dispersion study needs a waveguide rail model: {why}; models with waveguide matrices: {usable}",
    )


def _check_waveguide(rail: RailModel) -> None:
    """Raise a ConfigError naming ``rail.model`` if the model has no waveguide matrices (before computing)."""
    if not rail.has_waveguide_matrices():
        _refuse_rail_model(rail.name, _NO_MATRICES)
    try:
        rail.matrices(np.array([2 * np.pi * 100.0]))
    except ModelDomainError as exc:
        _refuse_rail_model(rail.name, str(exc))


_NO_MATRICES = "it provides no waveguide matrices (M, D, G, K_R), only closed-form waves or a Green's function"


def _waves(rail: RailModel, problem: TrackProblem | None, omega: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Unordered wavenumbers (F, n), wave shapes (F, n, n) and mass matrices (F, n, n), chunked for memory."""
    size = np.shape(rail.matrices(omega[:1]).d2)[-1]
    chunks = frequency_chunks(omega.size, 16.0 * 12 * (2 * size) ** 2)
    ks, shapes, masses = [], [], []
    for chunk in chunks:
        w = omega[chunk]
        mats = rail.matrices(w)
        stiffness = mats.stiffness
        if problem is not None:
            stiffness = supported_stiffness(stiffness, problem.port_matrix(), foundation_stiffness(w, problem))
        modes = waveguide_modes(w, mats.mass, mats.d2, mats.d1, stiffness)
        ks.append(1j * modes.exponents_right)
        shapes.append(modes.shapes_right)
        masses.append(stack_matrix(mats.mass, w.size, size))
    return np.concatenate(ks), np.concatenate(shapes), np.concatenate(masses)


#: relative tolerance of the mirror-pair test k_j = -conj(k_i) (undamped complex roots)
_MIRROR_TOLERANCE = 1e-6


def _mirror_pairs(k: NDArray) -> NDArray[np.bool_]:
    """(..., n, n): waves i, j form an undamped mirror pair k_j = -conj(k_i) off both axes."""
    scale = np.maximum(np.abs(k), 1e-300)
    off_axes = (np.abs(k.real) > _MIRROR_TOLERANCE * scale) & (np.abs(k.imag) > _MIRROR_TOLERANCE * scale)
    size = np.maximum(scale[..., :, None], scale[..., None, :])
    mirror = np.abs(k[..., :, None] + np.conj(k[..., None, :])) <= _MIRROR_TOLERANCE * size
    return mirror & off_axes[..., :, None] & off_axes[..., None, :]


def _resolve_exceptional_points(k: NDArray, shapes: NDArray, ref_index: int) -> tuple[NDArray, NDArray]:
    """Make the wave identity through undamped exceptional points independent of the frequency grid.

    Without damping complex roots come in mirror pairs k = +-a - ib; a pair forms where two roots
    meet on an axis and splits where it returns to one. Which incoming root continues as which
    outgoing one is a convention, not a matter of continuity. Walking away from the reference
    frequency (where the waves are numbered): on entering a pair the root with the larger
    Re k - |Im k| becomes the member with Re k >= 0; on leaving it that member continues as the
    root with the larger Re k - |Im k|. Columns are swapped beyond such a point where the branch
    tracking chose otherwise; elsewhere the tracking is untouched. Damped waveguides have no
    mirror pairs, so this changes nothing there.
    """
    k, shapes = k.copy(), shapes.copy()
    flags = _mirror_pairs(k)
    changed = np.flatnonzero(np.any(flags[1:] != flags[:-1], axis=(1, 2))) + 1  # rows s with flags[s] != flags[s-1]
    upward = [(s, s - 1, 1) for s in changed if s > ref_index]
    downward = [(s - 1, s, -1) for s in changed[::-1] if s <= ref_index]
    steps = upward + downward
    steps.sort(key=lambda step: abs(step[0] - ref_index))
    for row, previous, direction in steps:
        before, after = _mirror_pairs(k[previous]), _mirror_pairs(k[row])
        for i, j in zip(*np.nonzero(np.triu(before != after, 1)), strict=True):
            score_prev = k[previous, [i, j]].real - np.abs(k[previous, [i, j]].imag)
            score_row = k[row, [i, j]].real - np.abs(k[row, [i, j]].imag)
            if after[i, j]:  # entering a pair: the larger score becomes the Re k >= 0 member
                keep = (score_prev[0] >= score_prev[1]) == (k[row, i].real >= 0)
            else:  # leaving a pair: the Re k >= 0 member becomes the larger score
                keep = (k[previous, i].real >= 0) == (score_row[0] >= score_row[1])
            if not keep:
                rows = slice(row, None) if direction > 0 else slice(0, row + 1)
                k[rows, [i, j]] = k[rows, [j, i]]
                shapes[rows, :, [i, j]] = shapes[rows, :, [j, i]]
    return k, shapes


#: share of the frequency axis, from where a wave starts to propagate, over which it is labelled
_LABEL_SPAN = 0.1


def _labels(
    fractions: NDArray, k: NDArray, frequency: NDArray, dof_names: list[str], ref_index: int | None
) -> list[str]:
    """Dominant DOF of each wave: at ``ref_index`` if given, else where the wave starts to propagate.

    The thesis names waves by their character at low wavenumbers ("wave I represents vertical
    bending at low wavenumbers", "wave III starts as foot flapping"), so the energy shares are
    averaged over the first :data:`_LABEL_SPAN` of the axis from the first propagating frequency
    (|Re k| > |Im k|), or over the whole axis for a wave that never propagates.
    """
    if ref_index is not None:
        return [dof_names[i] for i in np.argmax(fractions[ref_index], axis=0)]
    propagating = np.abs(k.real) > np.abs(k.imag)
    span = _LABEL_SPAN * (frequency[-1] - frequency[0])
    names = []
    for j in range(k.shape[1]):
        rows: Any = slice(None)
        if propagating[:, j].any():
            onset = frequency[np.argmax(propagating[:, j])]
            rows = propagating[:, j] & (frequency <= onset + span)
        names.append(dof_names[int(np.argmax(fractions[rows, :, j].mean(axis=0)))])
    return names


def _assign_cutons(mass: NDArray, stiffness: NDArray, frequency: NDArray, shapes: NDArray) -> NDArray[np.float64]:
    """Free-rail cut-on frequency (eq. 2.13) of each wave, one-to-one by mode shape, (n,) Hz.

    Cut-on c has the k = 0 mode Q_c of (omega^2 M - K_R) Q = 0. It is given to the wave whose shape
    at the axis frequency nearest to f_c has the largest share in Q_c (mass-weighted projection; for
    equal cut-ons, in their common subspace), all cut-ons at once by the assignment method. For a
    free rail the wave cutting on at f_c has exactly that shape there; on a foundation the waves
    keep the character of their free-rail counterparts.
    """
    from scipy.linalg import eigh
    from scipy.optimize import linear_sum_assignment

    m, kr = np.real(mass), np.real(stiffness)
    cuts = cuton_frequencies(m, kr)  # ascending; zero for rigid-body waves
    omega_sq, modes = eigh(kr, m)
    modes = modes[:, np.argsort(omega_sq)]
    rows = np.clip(np.searchsorted(frequency, cuts), 0, frequency.size - 1)
    q = shapes[rows]  # (c, n_dof, n): the waves' shapes near each cut-on
    # eigh's modes are M-orthonormal: the share of wave w's shape in mode c is |Q_c^T M q_w|^2 / q_w^H M q_w;
    # equal cut-ons (e.g. the rigid-body pair at 0 Hz) span one subspace, so their shares are summed
    share = np.abs(np.einsum("ic,ij,cjw->cw", modes, m, q)) ** 2
    norms = np.real(np.einsum("ciw,ij,cjw->cw", q.conj(), m, q))
    share = share / np.where(norms > 0, norms, 1.0)
    same = np.isclose(cuts[:, None], cuts[None, :], rtol=1e-6, atol=1e-6 * max(float(cuts.max()), 1.0))
    mac = same.astype(float) @ share
    cut_index, wave_index = linear_sum_assignment(-mac)
    out = np.empty(cuts.size)
    out[wave_index] = cuts[cut_index]
    return out


def _wave_order(k_ref: NDArray) -> NDArray[np.intp]:
    """Numbering at the reference frequency: propagating by decreasing Re k, then near fields by |Im k|."""
    propagating = np.abs(k_ref.real) > np.abs(k_ref.imag)
    secondary = np.where(propagating, -k_ref.real, np.abs(k_ref.imag))
    return np.lexsort((secondary, ~propagating))


@dataclass(frozen=True)
class DispersionPlan:
    """A checked dispersion computation: the rail (and its foundation, or None: free), frequencies (Hz).

    ``ref_index``: the frequency where the waves are numbered; ``label_index``: where they are
    labelled (None: where each starts to propagate).
    """

    rail: RailModel
    problem: TrackProblem | None
    damped: bool
    frequency: NDArray
    ref_index: int
    label_index: int | None


class DispersionStudy(Study):
    """Branch-tracked complex wavenumbers, decay rate per wave and cut-on frequencies of a rail."""

    name: ClassVar[str] = "dispersion"
    description: ClassVar[str] = "wavenumbers, decay per wave, cut-on frequencies; free or supported rail (2.3, 3.3)"
    config_keys: ClassVar[tuple[str, ...]] = ("name", "support", "damped", "reference_frequency")

    @classmethod
    def check_rail_model(cls, rail_cls: type[RailModel]) -> None:
        """Refuse (before the rail keys are checked) a rail model without waveguide matrices."""
        if not rail_cls.has_waveguide_matrices():
            _refuse_rail_model(rail_cls.name, _NO_MATRICES)

    def prepare(self, cfg: Mapping[str, Any]) -> DispersionPlan:
        """Check the study keys and build the rail (a waveguide, refused otherwise); computes no wave."""
        study = cfg["study"]
        support = p.choice(study, "support", SUPPORTS, "study")
        damped = p.boolean(study, "damped", "study", default=True)
        frequency = frequency_axis(cfg["frequency"])
        rail_node, track_node = dict(cfg["rail"]), dict(cfg.get("track") or {})
        if not damped:
            rail_node, track_node = _undamped(rail_node, track_node)
        problem = build_track(rail_node, track_node, "midspan") if support == "supported" else None
        rail = problem.rail if problem is not None else build_rail(rail_node)
        _check_waveguide(rail)
        warn_outside_validity(rail, frequency)
        label_index = None
        if study.get("reference_frequency") is None:
            ref_index = frequency.size - 1
        else:
            ref = p.positive(study, "reference_frequency", "study", frequency[0], frequency[-1], "Hz")
            ref_index = label_index = int(np.argmin(np.abs(frequency - ref)))
        return DispersionPlan(rail, problem, damped, frequency, ref_index, label_index)

    def compute(self, plan: DispersionPlan, progress: bool = False) -> xr.Dataset:
        """Waves at every frequency, followed across frequency, numbered and labelled; their cut-ons."""
        rail, problem, frequency, ref_index = plan.rail, plan.problem, plan.frequency, plan.ref_index
        omega = 2 * np.pi * frequency
        k, shapes, mass = _waves(rail, problem, omega)
        order = branch_order(omega, k)
        k, shapes = reorder_waves(k, order), reorder_waves(shapes, order)
        numbering = _wave_order(k[ref_index])
        k, shapes = _resolve_exceptional_points(k[:, numbering], shapes[:, :, numbering], ref_index)
        fractions = energy_fractions(shapes, mass)  # (F, n_dof, n)
        free = rail.matrices(omega[:1])
        size = np.shape(free.d2)[-1]
        cuts = _assign_cutons(stack_matrix(free.mass, 1, size)[0], stack_matrix(free.stiffness, 1, size)[0],
                              frequency, shapes)
        return self._dataset(rail, problem, plan.damped, frequency, ref_index, plan.label_index, k, fractions, cuts)

    def _dataset(self, rail, problem, damped, frequency, ref_index, label_index, k, fractions, cuts) -> xr.Dataset:
        n = k.shape[1]
        dof_names = list(getattr(rail, "dof_names", ())) or [f"q{i}" for i in range(fractions.shape[1])]
        dominant = _labels(fractions, k, frequency, dof_names, label_index)
        where = (f"at {frequency[label_index]:g} Hz" if label_index is not None
                 else "where the wave starts to propagate")
        labels = [f"{roman(j + 1)}: {dominant[j]}" for j in range(n)]
        ds = xr.Dataset(
            coords={
                "frequency": data_array(frequency, ("frequency",), "Hz", "frequency"),
                "wave": data_array(
                    np.arange(1, n + 1), ("wave",), "1",
                    f"wave I, II, ... numbered at {frequency[ref_index]:g} Hz (propagating by decreasing Re k, "
                    "then near fields by increasing |Im k|)",
                ),
                "wave_label": data_array(labels, ("wave",), "1", f"wave numeral: dominant DOF ({where})"),
                "dominant_dof": data_array(
                    dominant, ("wave",), "1", f"DOF with the largest kinetic energy share ({where})"
                ),
                "dof": data_array(dof_names, ("dof",), "1", "generalised coordinate of the rail model"),
            }
        )
        ds["wavenumber"] = data_array(
            k, ("frequency", "wave"), "1/m", "complex wavenumber of the wave towards +z (Im k <= 0), branch-tracked"
        )
        ds["decay_rate_per_wave"] = data_array(
            decay_rate_per_wave(k), ("frequency", "wave"), "dB/m", "decay rate of each wave, 8.686 |Im k| (eq. 2.24)"
        )
        ds["cuton_frequency"] = data_array(
            cuts, ("wave",), "Hz",
            "cut-on frequency of the free rail, k = 0 problem (eq. 2.13), matched to the wave by mode shape",
        )
        ds["energy_fraction"] = data_array(
            fractions, ("frequency", "dof", "wave"), "1", "share of each DOF in the kinetic energy of each wave"
        )
        ds.attrs.update(
            study=self.name, rail_model=rail.name, support="free" if problem is None else "continuous",
            damped=int(damped), reference_frequency=float(frequency[ref_index]),
            spacing=float(problem.spacing) if problem is not None else 0.0,
        )
        return ds

    def summary(self, dataset: xr.Dataset) -> dict[str, float]:
        metrics: dict[str, float] = {}
        decay = dataset["decay_rate_per_wave"].values
        for j, wave in enumerate(dataset["wave"].values):
            cut = float(dataset["cuton_frequency"].values[j])
            if np.isfinite(cut):
                metrics[f"cuton_frequency_{roman(int(wave))}"] = cut
            metrics[f"mean_decay_rate_{roman(int(wave))}"] = float(np.mean(decay[:, j]))
        return metrics
