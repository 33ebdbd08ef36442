"""Assembling a :class:`~railfw.solvers.TrackProblem` from the ``rail`` and ``track`` config nodes.

Support positions are measured from the excitation point (z = 0). Mid-span excitation: N supports
at z = (n - (N-1)/2) d, N even. Above a sleeper: a support at z = 0 and the layout symmetric,
so N is odd (an even ``track.num_supports`` gets one more support; the Dataset records the
actual number).

``track.layout``: ``uniform`` (the above), ``explicit`` (``track.positions``, values from
``track.*``) or ``file`` (``track.layout_file``, a CSV with per-support values; :mod:`railfw.assembly.layout`).
An explicit or file layout replaces ``track.spacing`` and ``track.num_supports``; the excitation is
at its z = 0 and the problem's spacing is the mean spacing. With the periodic far field an
irregular layout is continued by the mean uniform track (:func:`railfw.assembly.layout.with_mean_far_field`).
``track.random.*`` is read by the ``random_track`` study (statistics over its samples) and, with
``track.random.sample=k``, by the studies that compute one realisation of it (receptance, train
noise, pass-by: :func:`railfw.assembly.random_layout.random_realisation`, passed ``seed``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from railfw import params as p
from railfw import registry
from railfw.assembly import layout as layouts
from railfw.assembly.preload import PRELOAD_KEYS
from railfw.errors import ConfigError
from railfw.interfaces import RailModel, SupportLaw, SupportValues
from railfw.solvers.base import TrackProblem

__all__ = ["build_rail", "build_support_values", "support_positions", "build_track", "EXCITATIONS", "TRACK_KEYS",
           "RANDOM_KEYS", "check_poisson_ratio", "check_not_random"]

EXCITATIONS = ("midspan", "sleeper")

#: ``track.random.*`` keys (the random_track study; null / unset elsewhere)
RANDOM_KEYS: tuple[str, ...] = (
    "random.spacing", "random.ballast_factor", "random.pad_factor", "random.mass_factor", "random.method",
    "random.table_size", "random.sample",
)
#: ``track.*`` keys read by the track builder itself; the support law declares the rest
#: (:attr:`railfw.interfaces.SupportLaw.parameter_names`, e.g. ``pad.stiffness``)
TRACK_KEYS: tuple[str, ...] = (
    "support", "law", "spacing", "num_supports", "damper",
    # read by railfw.assembly.preload for loaded tracks and the preload study
    *PRELOAD_KEYS,
    # irregular layouts (railfw.assembly.layout)
    "layout", "positions", "layout_file",
    # random track: read by the random_track study (railfw.assembly.random_layout)
    *RANDOM_KEYS,
)


def build_rail(node: Mapping[str, Any]) -> RailModel:
    """The rail model named by ``rail.model`` with its parameters (validated)."""
    name = node.get("model")
    cls = registry.load("rails", str(name), config_key="rail.model")
    params = {k: v for k, v in node.items() if k != "model"}
    rail = cls(params)
    if {"E", "G"} <= set(getattr(cls, "parameter_names", ())):
        check_poisson_ratio(float(params["E"]), float(params["G"]))  # both validated by the model
    return rail


def check_poisson_ratio(youngs: float, shear: float) -> None:
    """Refuse ``rail.G`` unless Poisson's ratio E / (2 G) - 1 lies in (0, 0.5) (isotropic, compressible).

    The model classes accept any positive G (e.g. a shear-rigid limit in a numerical study); a
    configuration must describe a real material.
    """
    ratio = youngs / (2.0 * shear) - 1.0
    if not 0.0 < ratio < 0.5:
        raise ConfigError(
            "rail.G", shear,
            f"gives Poisson's ratio E/(2G) - 1 = {ratio:.3g} with rail.E={youngs:g} Pa; it must lie in (0, 0.5), "
            f"i.e. G between {youngs / 3:g} and {youngs / 2:g} Pa",
        )


def _sub(node: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = node.get(key)
    if not isinstance(value, Mapping):
        raise ConfigError(f"track.{key}", value, "must be a mapping (e.g. stiffness, loss_factor)")
    return value


def build_support_values(node: Mapping[str, Any], count: int) -> SupportValues:
    """Per-support values (N,) from ``track.pad``, ``track.sleeper``, ``track.ballast`` (per support, SI)."""
    pad, sleeper, ballast = _sub(node, "pad"), _sub(node, "sleeper"), _sub(node, "ballast")
    ones = np.ones(count)
    rotational = 0.0
    if pad.get("rotational_stiffness") is not None:
        rotational = p.non_negative(pad, "rotational_stiffness", "track.pad")
    if pad.get("length") is not None:  # eq. A4: Z_r = b^2 K_p (1 + i eta_p) / 12 (the loss factor: the law's)
        length = p.positive(pad, "length", "track.pad", low=0.02, high=0.5, unit="m")
        rotational = length**2 * p.positive(pad, "stiffness", "track.pad") / 12.0
    return SupportValues(
        pad_stiffness=ones * p.positive(pad, "stiffness", "track.pad"),
        pad_loss_factor=ones * p.fraction(pad, "loss_factor", "track.pad"),
        sleeper_mass=ones * p.non_negative(sleeper, "mass", "track.sleeper"),
        ballast_stiffness=ones * p.positive(ballast, "stiffness", "track.ballast"),
        ballast_loss_factor=ones * p.fraction(ballast, "loss_factor", "track.ballast"),
        pad_rotational_stiffness=ones * rotational,
    )


def support_positions(count: int, spacing: float, excitation: str) -> NDArray[np.float64]:
    """Uniform support positions (m) relative to the excitation point, symmetric about it."""
    if excitation == "midspan":
        n = count + count % 2
        return (np.arange(n) - (n - 1) / 2) * spacing
    n = count + (1 - count % 2)
    return (np.arange(n) - (n - 1) // 2) * spacing


def check_not_random(track_node: Mapping[str, Any], reader: str = "this study", realises: bool = False) -> None:
    """Refuse ``track.random.*`` settings a study would ignore: all outside the random_track study,
    except, where the study computes one realisation (``realises``), with ``track.random.sample`` set."""
    node = track_node.get("random")
    if node is None:
        return
    if not isinstance(node, Mapping):
        raise ConfigError("track.random", node, "must be a mapping (spacing, ballast_factor, ...)")
    from railfw.assembly.random_layout import realisation_sample

    if realises and realisation_sample(track_node) is not None:
        return
    if node.get("sample") is not None:
        raise ConfigError("track.random.sample", node.get("sample"),
                          f"{reader} computes no realisation of a random track (receptance, train_noise and "
                          "pass_by do); drop it")
    for key in ("spacing", "ballast_factor", "pad_factor", "mass_factor"):
        if node.get(key) is not None:
            hint = ("set track.random.sample=<k> for one realisation, study=random_track for statistics over "
                    "many" if realises else "drop it or set study=random_track")
            raise ConfigError(f"track.random.{key}", node.get(key), f"is read only by study=random_track, not by "
                              f"{reader} alone; {hint}")
    from railfw.assembly.random_layout import sampling_settings

    sampling_settings(node)  # checked even where unused


def _layout(track_node: Mapping[str, Any], kind: str, spacing: float, count: int, excitation: str,
            far_field: str) -> tuple[NDArray, SupportValues, float]:
    """Positions, per-support values and mean spacing of the configured layout."""
    if kind == "uniform":
        positions = support_positions(count, spacing, excitation)
        return positions, build_support_values(track_node, positions.size), spacing
    if kind == "explicit":
        positions, columns = layouts.explicit_positions(track_node), {}
    else:
        path = track_node.get("layout_file")
        if not isinstance(path, str) or not path:
            raise ConfigError("track.layout_file", path, "needs the path of a CSV file (columns position, ...)")
        positions, columns = layouts.read_layout_file(path)
    values = build_support_values(track_node, positions.size)
    if columns:
        values = values.replace(**columns)
    mean_spacing = float(positions[-1] - positions[0]) / (positions.size - 1)
    if far_field == "periodic" and not layouts.is_regular(positions, values):
        positions, values = layouts.with_mean_far_field(positions, values, mean_spacing, values.mean())
    return positions, values, mean_spacing


def build_track(rail_node: Mapping[str, Any], track_node: Mapping[str, Any], excitation: str,
                far_field: str = "periodic", seed: int | None = None) -> TrackProblem:
    """Validate the rail and track config nodes and assemble the track problem.

    ``far_field``: the solver's (``solver.far_field``); ``periodic`` continues an irregular
    explicit or file layout with its mean uniform track. ``seed``: the configuration's seed, given
    by a study that computes one realisation of a random track (``track.random.sample``); without
    it ``track.random.*`` is refused.
    """
    if excitation not in EXCITATIONS:
        raise ConfigError("study.excitation", excitation, f"must be one of {', '.join(EXCITATIONS)}")
    rail = build_rail(rail_node)
    support = p.choice(track_node, "support", ("discrete", "continuous"), "track")
    kind = layouts.layout_kind(track_node)
    check_not_random(track_node, realises=seed is not None)
    if kind != "uniform" and support == "continuous":
        raise ConfigError("track.layout", kind, "a continuous foundation is uniform: use track.layout=uniform")
    spacing = p.positive(track_node, "spacing", "track")
    count = p.integer(track_node, "num_supports", "track")
    law_name = str(track_node.get("law", "pad_sleeper_ballast"))
    law_cls = registry.load("supports", law_name, config_key="track.law")
    law: SupportLaw = law_cls()
    positions, values, spacing = _layout(track_node, kind, spacing, count, excitation, far_field)
    rail = _with_pad_rotation(rail, track_node)
    problem = TrackProblem(rail, law, values, positions, support, spacing, None, build_damper(track_node, spacing))
    from railfw.assembly.random_layout import random_realisation, realisation_sample

    sample = None if seed is None else realisation_sample(track_node)
    if sample is None:
        return problem
    return random_realisation(problem, track_node, int(seed), sample, excitation, far_field)


def _with_pad_rotation(rail: Any, track_node: Mapping[str, Any]) -> Any:
    """The rail with its rotation port where ``track.pad.length`` or a positive
    ``track.pad.rotational_stiffness`` asks for the pad's rotational stiffness on a vertical rail
    (Appendix A); a lateral model, whose ports carry the rotation already, is unchanged."""
    pad = track_node.get("pad") or {}
    length, rotational = pad.get("length"), pad.get("rotational_stiffness")
    wanted = length is not None or bool(rotational)
    lateral = any(port.kind == "rotational" for port in rail.support_ports())
    if lateral:
        if length is not None:
            given = "unset" if rotational is None else f"{rotational:g} N m/rad per support"
            raise ConfigError("track.pad.length", length, f"the lateral rail model {rail.name!r} carries the pad "
                              f"rotation on its own port, stiffness track.pad.rotational_stiffness ({given}, from "
                              "the track preset or an override); track.pad.length applies to the vertical rails "
                              "only: drop it")
        return rail
    if length is not None and rotational:
        raise ConfigError("track.pad.length", length, f"track.pad.rotational_stiffness = {rotational:g} N m/rad is "
                          "set too (from the track preset or an override): set one of them, not both")
    if not wanted:
        return rail
    if rail.rotation_port() is None:
        key = "track.pad.length" if pad.get("length") is not None else "track.pad.rotational_stiffness"
        raise ConfigError(key, pad.get(key.rsplit(".", 1)[1]), f"rail model {rail.name!r} has no rotation port "
                          "for the pad's rotational stiffness (RailModel.rotation_port)")
    from railfw.models.rails.pad_rotation import PadRotationRail

    return PadRotationRail(rail)


def build_damper(track_node: Mapping[str, Any], spacing: float) -> Any:
    """The rail damper of ``track.damper`` (a ``railfw.dampers`` plugin), or None (no model; a damper
    value without one is refused); its offsets must fit the shortest span (:mod:`railfw.assembly.dampers`)."""
    from railfw.assembly.dampers import check_offsets_fit, damper_node
    from railfw.interfaces import DamperModel
    from railfw.registry import build_plugin

    node = damper_node(track_node)
    if node is None:
        return None
    damper = build_plugin("dampers", node, "track.damper", DamperModel)
    check_offsets_fit(damper.offsets, track_node, spacing)
    return damper
