"""Several runs of one study overlaid, laid out as the thesis's figure: one curve per case.

A thesis figure that compares cases (Fig. 4.11: three foundations; Fig. A2: pads with and without
their rotational stiffness; Fig. 8.9: three pads) overlays the runs of one multirun. The panels
follow the study: receptance level, phase and decay rate over frequency (an excitation comparison
in two columns, (a) mid-span and (b) above a sleeper), per-support preloads and stiffnesses for
the preload study, rail receptance, contact force and band sound power for train noise.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["Panel", "panels_for", "cases_figure", "plot_cases"]

#: a panel: the variable it needs, its y label, its values (x, y) from a Dataset, log y axis
Panel = tuple[str, str, Callable[[xr.Dataset], tuple[np.ndarray, np.ndarray]], bool]

#: studies drawn over a logarithmic frequency axis (as their own plots)
LOG_FREQUENCY = ("receptance", "train_noise")

#: line styles cycled with the colours, so that overlaid cases stay apart in grey print too
STYLES = ("-", "--", ":", "-.")


def _over_f(var: str, fn: Callable[[np.ndarray], np.ndarray]) -> Callable[[xr.Dataset], tuple[np.ndarray, np.ndarray]]:
    return lambda ds: (ds["frequency"].values, fn(ds[var].values))


def _nearest_wheel(var: str, fn: Callable[[np.ndarray], np.ndarray]):
    def values(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
        z = np.atleast_1d(ds["wheel_position"].values)
        ref = int(np.argmin(np.where(z > 0, z, np.inf))) if np.any(z > 0) else 0
        return ds["frequency"].values, fn(np.atleast_2d(ds[var].values)[ref])
    return values


def _per_support(var: str, scale: float):
    return lambda ds: (ds["support_position"].values, ds[var].values * scale)


def _band(component: str):
    def values(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
        return ds["band"].values, ds["sound_power_level"].sel(component=component).values
    return values


def _degrees(values: np.ndarray) -> np.ndarray:
    return np.degrees(np.angle(values))


def panels_for(ds: xr.Dataset) -> list[Panel]:
    """The panels of the study of ``ds`` (the variables it holds)."""
    study = str(ds.attrs.get("study", "receptance"))
    if study == "preload":
        candidates: list[Panel] = [
            ("pad_preload", "pad preload (kN)", _per_support("pad_preload", 1e-3), False),
            ("pad_stiffness", "pad stiffness (MN/m)", _per_support("pad_stiffness", 1e-6), False),
            ("ballast_stiffness", "ballast stiffness (MN/m)", _per_support("ballast_stiffness", 1e-6), False),
        ]
    elif study == "train_noise":
        candidates = [
            ("receptance", r"rail $|\alpha_R|$ (m/N)", _nearest_wheel("receptance", np.abs), True),
            ("contact_force", "|F|, 1 µm roughness (dB re 1 N)",
             _nearest_wheel("contact_force", lambda v: 20 * np.log10(np.abs(v) * 1e-6)), False),
            ("sound_power_level", "rail $L_W$ (dB re 10⁻¹² W)", _band("rail"), False),
            ("sound_power_level", "sleeper $L_W$ (dB re 10⁻¹² W)", _band("sleeper"), False),
        ]
    elif study == "random_track":
        candidates = [
            ("receptance_level_mean", "mean level (dB re 1 m/N)", _over_f("receptance_level_mean", np.asarray), False),
            ("decay_rate_mean", "mean decay (dB/m)", _over_f("decay_rate_mean", np.asarray), True),
        ]
    else:
        candidates = [
            ("receptance", "|point receptance| (m/N)", _over_f("receptance", np.abs), True),
            ("receptance", "phase (deg)", _over_f("receptance", _degrees), False),
            ("receptance_ratio", r"$|\alpha_w/\alpha|$ (–)", _over_f("receptance_ratio", np.abs), False),
            ("decay_rate", "decay rate (dB/m)", _over_f("decay_rate", np.asarray), True),
        ]
    return [panel for panel in candidates if panel[0] in ds]


def _columns(ds: xr.Dataset) -> list[str | None]:
    """One column per excitation of an excitation comparison or preload layout, else one."""
    return [str(e) for e in ds["excitation"].values] if "excitation" in ds.dims else [None]


_COLUMN_TITLES = {"midspan": "(a) excitation at mid-span", "sleeper": "(b) excitation above a sleeper"}


def cases_figure(cases: Sequence[tuple[str, xr.Dataset]], title: str = ""):
    """The figure of ``cases`` ((label, Dataset) of one study each): :func:`panels_for` the first's study,
    one column per excitation, one curve per case in every panel; legend below the figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from railfw.results.plots.common import wrap_title

    first = cases[0][1]
    panels, columns = panels_for(first), _columns(first)
    width = max(9.0, 6.0 * len(columns) + 1.2)
    legend_rows = (len(cases) + 1) // 2
    height = 2.4 * len(panels) + 1.5 + 0.24 * legend_rows
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    axes = np.atleast_2d(fig.subplots(len(panels), len(columns), sharex="col", squeeze=False))
    bottom = (0.85 + 0.24 * legend_rows) / height  # the x label, then the legend rows below it
    fig.subplots_adjust(left=0.9 / width, right=1 - 0.25 / width, bottom=bottom, top=1 - 0.8 / height,
                        hspace=0.12, wspace=0.28)
    study = str(first.attrs.get("study", "receptance"))
    positive = np.ones(len(panels), dtype=bool)  # a log y axis only where every plotted value is > 0
    for k, (label, case) in enumerate(cases):
        ds = case.isel(ballast_class=0) if case.sizes.get("ballast_class") == 1 else case  # one class a run (fig8_9)
        style = {"color": f"C{k % 10}", "ls": STYLES[k % len(STYLES)], "lw": 1.1}
        for c, exc in enumerate(columns):
            part = ds.sel(excitation=exc) if exc is not None and "excitation" in ds.dims else ds
            for r, (var, _, values, _log) in enumerate(panels):
                if var not in part:
                    continue
                x, y = values(part)
                finite = np.asarray(y)[np.isfinite(y)]
                positive[r] &= bool(finite.size == 0 or finite.min() > 0)
                axes[r, c].plot(x, y, label=label if (r, c) == (0, 0) else None, **style)
    for c, exc in enumerate(columns):
        if exc is not None:
            axes[0, c].set_title(_COLUMN_TITLES.get(exc, exc), fontsize=9)
        for r, (_, ylabel, _, log) in enumerate(panels):
            ax = axes[r, c]
            if log and positive[r]:  # e.g. a decay rate that dips below 0 stays on a linear axis
                ax.set_yscale("log")
            if study in LOG_FREQUENCY:
                ax.set_xscale("log")
            ax.set_ylabel(ylabel, fontsize=8)
            ax.grid(True, which="both", alpha=0.3)
        last = axes[-1, c]
        last.set_xlabel("support position (m)" if study == "preload" else "frequency (Hz)")
    fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 0.02))
    if title:
        fig.suptitle(wrap_title(title, width), fontsize=9)
    return fig


def plot_cases(cases: Sequence[tuple[str, xr.Dataset]], path: str | Path, title: str = "") -> Path:
    """Write :func:`cases_figure` as a PNG to ``path``."""
    from railfw.results.plots.common import save_png

    path = Path(path)
    save_png(cases_figure(cases, title), path)
    return path
