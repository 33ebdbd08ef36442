"""The valid name a mistyped one most likely meant, for the "did you mean ...?" of error messages."""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = ["closest_name", "closest_key", "SYNONYMS"]

#: names users write for a key under another name: a rail or support names its plugin by
#: ``model`` where a study or solver names it by ``name``
SYNONYMS: dict[str, tuple[str, ...]] = {
    "name": ("model",),
    "type": ("model", "name"),
    "kind": ("model", "name"),
    "plugin": ("model", "name"),
    "model": ("name",),
}

#: a spelling at least this similar (difflib's ratio) is a typo of the candidate, whatever else matches
TYPO_RATIO = 0.85
#: the similarity a last name needs to suggest a key of another node
ELSEWHERE_RATIO = 0.8


def closest_name(name: str, candidates: Iterable[str], cutoff: float = 0.6) -> str | None:
    """The candidate (names of one config node) that ``name`` most likely meant, or None.

    In this order: a near spelling (``stifness`` → ``stiffness``); a word of a compound name that
    is a candidate, its last word first (``support_spacing`` → ``spacing``: the spacing of the
    supports); a looser spelling (ratio ≥ ``cutoff``); a synonym (:data:`SYNONYMS`).
    """
    options = sorted({str(c) for c in candidates})
    if not options:
        return None
    typo = difflib.get_close_matches(name, options, n=1, cutoff=TYPO_RATIO)
    if typo:
        return typo[0]
    for word in reversed(name.split("_")):
        if word != name and word in options:
            return word
    loose = difflib.get_close_matches(name, options, n=1, cutoff=cutoff)
    if loose:
        return loose[0]
    return next((s for s in SYNONYMS.get(name, ()) if s in options), None)


def closest_key(key: str, keys: Iterable[str], elsewhere: Iterable[str] = (), separator: str = ".") -> str | None:
    """The dotted config key that ``key`` most likely meant, or None: one beside it in ``keys``
    (same parent node, :func:`closest_name` of the last name), else one of ``keys`` or
    ``elsewhere`` in another node whose last name is a near spelling (``track.mass`` →
    ``track.sleeper.mass``), those of the same top-level node first. Last names are compared, not
    whole keys, whose shared prefixes would make unrelated names look alike. ``separator="/"``
    does the same for config options in folders (``fig2_12`` → ``thesis/fig2_12``)."""
    keys = [str(k) for k in keys]
    parent, _, leaf = key.rpartition(separator)
    siblings = {k.rpartition(separator)[2]: k for k in keys if k.rpartition(separator)[0] == parent}
    match = closest_name(leaf, siblings)
    if match is not None:
        return siblings[match]
    head = key.partition(separator)[0]
    leaves: dict[str, str] = {}
    for other in sorted([*keys, *map(str, elsewhere)], key=lambda k: k.partition(separator)[0] != head):
        leaves.setdefault(other.rpartition(separator)[2], other)
    near = difflib.get_close_matches(leaf, list(leaves), n=1, cutoff=ELSEWHERE_RATIO)
    return leaves[near[0]] if near else None
