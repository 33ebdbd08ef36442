"""What the study plots add for a Monte Carlo run, rail dampers and a random realisation.

The A-weighted levels of a Monte Carlo run (``study.uncertainty``) as one row per component: the
nominal value and the range between the outer quantiles; with a measure the same samples with it,
and the paired difference (``V_difference_quantiles``) in a panel of its own; and the notes the
titles carry (dampers, a random realisation, the samples). docs/uncertainty.md, "Plots".
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["has_samples", "quantile_range", "title_notes", "with_notes", "damper_text", "measure_name",
           "LevelRow", "level_panel_height", "level_panels"]

#: one row of the level panel: (label, variable, selection), e.g. ("rail", "sound_power_level_a", {"component": "rail"})
LevelRow = tuple[str, str, Mapping[str, Any]]

#: height (inches) of one row of the level panel, and what the panel keeps above (legend) and below (x label)
ROW_HEIGHT, ABOVE, BELOW = 0.36, 0.42, 0.5
#: widths (inches) in the level panels: the row labels, the numbers right of each panel, the gap between panels
LABELS, NUMBERS, DIFFERENCE_NUMBERS, GAP = 1.55, 1.05, 1.2, 0.25
#: colours: without the measure (the nominal run's samples), with it, the paired difference
WITHOUT, WITH, DIFFERENCE = "k", "C2", "C3"

#: a damper's keys that :func:`damper_text` writes in words; any other non-null key follows as ``key value``
_DAMPER_WORDS = {"masses": "{} kg", "frequencies": "tuned to {} Hz", "loss_factors": "η {}",
                 "offsets": "{} m from each support"}


def has_samples(ds: xr.Dataset) -> bool:
    """True if ``ds`` is a Monte Carlo run (``study.uncertainty``): it has quantiles of its outputs."""
    return "quantile" in ds.coords and "uncertainty_samples" in ds.attrs


def quantile_range(ds: xr.Dataset) -> str:
    """The outer quantiles of a Monte Carlo run in percent: ``5–95 %``."""
    q = np.asarray(ds["quantile"].values, dtype=float)
    return f"{100 * q[0]:g}–{100 * q[-1]:g} %"


def _join(values: Any) -> str:
    return ", ".join(f"{float(v):g}" for v in np.atleast_1d(np.asarray(values, dtype=float)))


def damper_text(node: Any) -> str | None:
    """``rail dampers (tuned_mass: 5 kg, tuned to 1000 Hz, η 0.3, 0.3 m from each support)`` for a
    ``track.damper`` node, or None where it has no model."""
    if not isinstance(node, Mapping) or node.get("model") in (None, "none"):
        return None
    parts = [words.format(_join(node[key])) for key, words in _DAMPER_WORDS.items() if node.get(key) is not None]
    parts += [f"{key} {value}" for key, value in node.items()
              if key not in _DAMPER_WORDS and key != "model" and value is not None]
    return f"rail dampers ({node['model']}{': ' if parts else ''}{', '.join(parts)})"


def _config(ds: xr.Dataset, key: str) -> Any:
    from railfw.results.plots.common import config_value

    return config_value(ds, key)


def _measure(ds: xr.Dataset) -> Mapping[str, Any] | None:
    measure = _config(ds, "study.uncertainty.measure")
    return measure if isinstance(measure, Mapping) and measure and "uncertainty_measure" in ds.attrs else None


def _damper_measure(measure: Mapping[str, Any]) -> tuple[str | None, dict[str, Any]]:
    """A measure's ``track.damper.*`` values in words, and its other values."""
    prefix = "track.damper."
    damper = {k[len(prefix):]: v for k, v in measure.items() if k.startswith(prefix)}
    return damper_text(damper), {k: v for k, v in measure.items() if not k.startswith(prefix)}


def measure_name(ds: xr.Dataset) -> str:
    """A short name of the run's measure: ``the dampers`` for a damper, else ``the measure``."""
    measure = _measure(ds)
    if measure is None:
        return "the measure"
    damper, others = _damper_measure(measure)
    return "the dampers" if damper is not None and not others else "the measure"


def title_notes(ds: xr.Dataset) -> list[str]:
    """What a title says besides the study's own text: the track's rail dampers (``track.damper`` of
    the recorded configuration), the random track's realisation (attribute ``random_track_sample``),
    the Monte Carlo samples and the band they draw, and the measure each sample is run with and without."""
    notes = []
    damper = damper_text(_config(ds, "track.damper"))
    if damper is not None:
        notes.append(damper)
    if "random_track_sample" in ds.attrs:
        notes.append(f"random track, realisation {int(ds.attrs['random_track_sample'])}")
    if has_samples(ds):
        keys = ", ".join("the random track's realisations" if str(k) == "track.random.sample" else str(k)
                         for k in ds["uncertain_parameter"].values) if "uncertain_parameter" in ds.coords else ""
        notes.append(f"{int(ds.attrs['uncertainty_samples'])} Monte Carlo samples{' over ' + keys if keys else ''}, "
                     f"bands {quantile_range(ds)}")
        measure = _measure(ds)
        if measure is not None:
            damper, others = _damper_measure(measure)
            words = [damper] if damper is not None else []
            words += [f"{k}={v}" for k, v in others.items()]
            notes.append("each with and without " + ", ".join(words))
    return notes


def with_notes(title: str, ds: xr.Dataset) -> str:
    """``title`` followed by :func:`title_notes`, joined by semicolons."""
    return "; ".join([title, *title_notes(ds)])


def level_panel_height(rows: int) -> float:
    """Height (inches) :func:`level_panels` takes for ``rows`` rows."""
    return ABOVE + ROW_HEIGHT * rows + 0.25 + BELOW


def _cell(ds: xr.Dataset, name: str, select: Mapping[str, Any]) -> np.ndarray:
    return np.asarray(ds[name].sel(dict(select)).values, dtype=float)


def level_panels(fig, box: Sequence[float], ds: xr.Dataset, rows: Sequence[LevelRow], unit: str = "dB(A)") -> list:
    """Draw the levels of ``rows`` of a Monte Carlo run into ``box`` (left, bottom, width, height in
    inches of ``fig``); returns the axes (levels, and with a measure the paired difference).

    Level panel: per row the level minus the nominal one (the nominal run: 0) with the range between
    the outer quantiles of the samples as a bar (``<variable>_quantiles``), the row labelled with its
    nominal level, the range's ends written right of the panel; with a measure also the samples with
    it (their median as the marker). Difference panel: the paired difference's median and outer
    quantiles (``<variable>_difference_quantiles``), written in numbers beside it.
    """
    width_in, height_in = fig.get_size_inches()
    left, bottom, width, height = box
    measure = all(f"{name}_difference_quantiles" in ds for _, name, _ in rows)
    panel_w = width - LABELS - NUMBERS - (GAP + DIFFERENCE_NUMBERS if measure else 0.0)
    level_w = panel_w * (0.6 if measure else 1.0)

    def axes_at(x0: float, w: float):
        return fig.add_axes((x0 / width_in, (bottom + BELOW) / height_in, w / width_in,
                             (height - ABOVE - BELOW) / height_in))

    ax = axes_at(left + LABELS, level_w)
    q = np.asarray(ds["quantile"].values, dtype=float)
    middle = int(np.argmin(np.abs(q - 0.5)))
    n = len(rows)
    y = np.arange(n, dtype=float)[::-1]  # the first row on top
    shift = 0.17 if measure else 0.0
    nominal = np.array([float(_cell(ds, name, sel)) for _, name, sel in rows])
    spread = np.array([_cell(ds, f"{name}_quantiles", sel)[[0, -1]] for _, name, sel in rows])
    band = quantile_range(ds)
    samples = int(ds.attrs.get("uncertainty_samples", 0))
    ax.axvline(0.0, color="0.6", lw=0.6)
    ax.hlines(y + shift, spread[:, 0] - nominal, spread[:, 1] - nominal, color=WITHOUT, lw=5, alpha=0.3,
              label=f"{band} of {samples} samples")
    ax.plot(np.zeros(n), y + shift, "o", color=WITHOUT, ms=5, ls="none", label="nominal run")
    numbers = [(y + shift, spread, WITHOUT)]
    axes = [ax]
    if measure:
        name_of = measure_name(ds)
        with_q = np.array([_cell(ds, f"{name}_measure_quantiles", sel) for _, name, sel in rows])
        ax.hlines(y - shift, with_q[:, 0] - nominal, with_q[:, -1] - nominal, color=WITH, lw=5, alpha=0.35,
                  label=f"with {name_of}: {band}")
        ax.plot(with_q[:, middle] - nominal, y - shift, "D", color=WITH, ms=4.5, ls="none",
                label=f"with {name_of}: median")
        numbers.append((y - shift, with_q[:, [0, -1]], WITH))
    for where, ranges, colour in numbers:
        for yy, (lo, hi) in zip(where, ranges, strict=True):
            ax.annotate(f"{lo:.1f}–{hi:.1f}", xy=(1.0, yy), xycoords=("axes fraction", "data"), xytext=(4, 0),
                        textcoords="offset points", va="center", ha="left", fontsize=7, color=colour)
    ax.set_yticks(y, [f"{label}\n{value:.1f} {unit}" for (label, _, _), value in zip(rows, nominal, strict=True)],
                  fontsize=8)
    ax.set_ylim(-0.6, n - 0.4)
    ax.set_xlabel(f"level − nominal ({unit})", fontsize=8)
    ax.tick_params(axis="x", labelsize=8)
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, fontsize=7, frameon=False, borderaxespad=0.2)
    if measure:
        dx = axes_at(left + LABELS + level_w + NUMBERS + GAP, panel_w - level_w)
        diff = np.array([_cell(ds, f"{name}_difference_quantiles", sel) for _, name, sel in rows])
        dx.axvline(0.0, color="0.6", lw=0.6)
        dx.hlines(y, diff[:, 0], diff[:, -1], color=DIFFERENCE, lw=5, alpha=0.35)
        dx.plot(diff[:, middle], y, "|", color=DIFFERENCE, ms=12, mew=2)
        for yy, d in zip(y, diff, strict=True):
            dx.annotate(f"{d[middle]:+.2f} [{d[0]:+.2f}, {d[-1]:+.2f}]", xy=(1.0, yy),
                        xycoords=("axes fraction", "data"), xytext=(4, 0), textcoords="offset points", va="center",
                        ha="left", fontsize=7, color=DIFFERENCE)
        low, high = min(diff.min(), 0.0), max(diff.max(), 0.0)
        pad = 0.08 * (high - low) + 0.05
        dx.set_xlim(low - pad, high + pad)
        dx.set_yticks(y, [])
        dx.set_ylim(ax.get_ylim())
        dx.set_xlabel(f"with − without ({unit})", fontsize=8)
        dx.tick_params(axis="x", labelsize=8)
        dx.grid(True, axis="x", alpha=0.3)
        dx.set_title(f"paired difference: median [{band}]", fontsize=8, loc="left")
        axes.append(dx)
    return axes
