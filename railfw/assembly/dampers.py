"""Reading ``track.damper`` and checking that its dampers fit every span (docs/theory/dampers.md).

``track.damper.model`` null means no dampers; a damper value given without a model
(``track.damper.masses=[5.0]`` alone) is refused, not ignored. The offsets (m from each support
in +z) must all lie below the shortest span the track can have, so that every span carries every
damper: ``track.spacing`` on a uniform layout, the shortest gap between supports on an explicit
or file layout; on a random track (``track.random.spacing``) at most the spacing law's lower bound,
the shortest span any realisation can draw, known before drawing (so no realisation loses a damper).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from railfw.assembly import layout as layouts
from railfw.assembly.random_layout import random_spec
from railfw.errors import ConfigError

__all__ = ["damper_node", "shortest_span", "check_offsets_fit", "check_random_spans"]


def damper_node(track_node: Mapping[str, Any]) -> Any:
    """``track.damper`` when it names a model, else None; a non-null value without a model is refused.

    A node that is not a mapping is returned as it is (the plugin builder refuses it).
    """
    node = track_node.get("damper")
    if not isinstance(node, Mapping):
        return node
    if node.get("model") is not None:
        return _without_foreign_nulls(node)
    given = [(key, value) for key, value in node.items() if key != "model" and value is not None]
    if given:
        key, value = given[0]
        raise ConfigError(f"track.damper.{key}", value, "set track.damper.model (tuned_mass or a railfw.dampers "
                          "plugin) for the damper, or drop it")
    return None


def _without_foreign_nulls(node: Mapping[str, Any]) -> Mapping[str, Any]:
    """``node`` without the null keys its model does not read: the presets' defaults for the built-in
    model (``masses: null``, ...), so that a plugin damper is set with ``+track.damper.<its key>=...``."""
    from railfw import registry

    try:
        declared = registry.load("dampers", str(node["model"])).parameter_names
    except Exception:  # an unknown model: the plugin builder refuses it, naming the key
        return node
    if declared is None:
        return node
    return {k: v for k, v in node.items() if k == "model" or v is not None or k in declared}


def shortest_span(track_node: Mapping[str, Any], spacing: float) -> tuple[float, bool, str]:
    """The shortest span (m) of the configured track, whether a span of that length occurs, and
    what sets it (for a message).

    ``spacing``: ``track.spacing`` (the uniform layout's). An explicit or file layout: its
    shortest gap (its periodic far field continues it at the mean spacing, never shorter). A random
    spacing: its law's lower bound, which a continuous law draws with probability zero (the table
    method leaves it out), so an offset equal to it still fits every span.
    """
    random = track_node.get("random")
    if isinstance(random, Mapping) and random.get("spacing") is not None:
        variable = random_spec(track_node, 0).get("spacing")  # the seed does not change the law
        low = float(variable.distribution.support()[0])
        return low, False, f"track.random.spacing ({variable.label}) draws spans down to {low:g} m"
    kind = layouts.layout_kind(track_node)
    if kind == "uniform":
        return float(spacing), True, f"track.spacing = {spacing:g} m"
    if kind == "explicit":
        positions, source = layouts.explicit_positions(track_node), "track.positions"
    else:
        positions, source = layouts.read_layout_file(str(track_node.get("layout_file")))[0], "track.layout_file"
    gaps = np.diff(np.asarray(positions, dtype=float))
    k = int(np.argmin(gaps))
    return float(gaps[k]), True, (f"the shortest span of {source} is {gaps[k]:g} m (between z = {positions[k]:g} and "
                            f"{positions[k + 1]:g} m)")


def check_offsets_fit(offsets: Any, track_node: Mapping[str, Any], spacing: float) -> None:
    """Refuse ``track.damper.offsets`` unless every offset (m) lies below the track's shortest span
    (at most a random spacing's lower bound: :func:`shortest_span`)."""
    offsets = np.asarray(offsets, dtype=float)
    span, reached, why = shortest_span(track_node, spacing)
    if offsets.size and (offsets.max() >= span if reached else offsets.max() > span):
        below = "below" if reached else "at most"
        raise ConfigError("track.damper.offsets", offsets.tolist(), f"{why}: every offset must be {below} "
                          "the shortest span, so that every span carries every damper")


def check_random_spans(track_node: Mapping[str, Any]) -> None:
    """:func:`check_offsets_fit` for a study that draws the random layouts itself (``random_track``)
    and builds its track without ``track.random``: a damper with a random spacing. Offsets that are
    not a list of numbers are left to the damper's own refusal."""
    node = damper_node(track_node)
    random = track_node.get("random")
    if not isinstance(node, Mapping) or not isinstance(random, Mapping) or random.get("spacing") is None:
        return
    raw = node.get("offsets")
    if not isinstance(raw, list | tuple) or not raw or not all(
            isinstance(a, int | float) and not isinstance(a, bool) for a in raw):
        return
    check_offsets_fit(raw, track_node, 0.0)
