"""Plots of study results: matplotlib's object API on the Agg canvas (no pyplot, no layout engine).

Imported only when a plot is written. Margins are fixed in inches, which costs nothing, where
matplotlib's constrained layout is slow (see docs/performance.md, "Small fixed costs quoted in
the code").
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["new_figure", "receptance_figure", "plot_receptance", "import_matplotlib", "warm_up",
           "save_png", "wrap_title", "legend_outside", "LEGEND_WIDTH", "config_value"]

#: resolution of written plots
DPI = 100
#: zlib level of the PNG files (0-9; Pillow's default 6): 1, the fastest, for slightly larger
#: files (the PNG ends the command line's critical path; see docs/performance.md, "The results
#: figure (2026-12-17, second stop)")
PNG_COMPRESS_LEVEL = 1


#: minor ticks (and grid lines) per decade of a logarithmic axis: 2 and 5 times the power of ten
#: (matplotlib's default 2..9 makes each tick an object of its own; see docs/performance.md, "The
#: results figure (2026-12-17, second stop)")
LOG_MINOR_SUBS = (2.0, 5.0)


#: a logarithmic y axis within these limits is labelled in plain numbers (decay rates in dB/m:
#: 0.5, 1, 2, 5, 10); outside them (receptances in m/N) in powers of ten
PLAIN_LOG_RANGE = (1e-2, 1e5)

#: width (inches) kept right of the axes for legends placed outside them (:func:`legend_outside`)
LEGEND_WIDTH = 2.7

_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075\u2076\u2077\u2078\u2079")


def _plain_number(value: float, _position: object = None) -> str:
    return f"{value:g}"


def _power_of_ten(value: float, _position: object = None) -> str:
    """``10⁻⁹`` for 1e-9, ``2×10⁻⁹`` for 2e-9: Unicode superscripts, which the tick text draws
    directly, where matplotlib's default label is mathtext (parsed and laid out per label, about
    a sixth of a results figure's drawing time)."""
    if not np.isfinite(value) or value <= 0:
        return ""
    exponent = int(np.floor(np.log10(value) + 1e-9))
    mantissa = value / 10.0**exponent
    power = "10" + str(exponent).translate(_SUPERSCRIPT)
    return power if abs(mantissa - 1) < 1e-6 else f"{mantissa:.3g}\u00d7{power}"


def _label_log_axes(ax) -> None:
    """Minor ticks at :data:`LOG_MINOR_SUBS` on the logarithmic axes of ``ax``; x (frequency):
    every tick labelled as a plain number (50, 100, 200, 500 Hz); y: plain numbers at every tick
    within :data:`PLAIN_LOG_RANGE`, else powers of ten (minor ticks labelled too when the axis
    spans under a decade)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    plain, powers = FuncFormatter(_plain_number), FuncFormatter(_power_of_ten)
    for axis, limits in ((ax.xaxis, ax.get_xlim), (ax.yaxis, ax.get_ylim)):
        if axis.get_scale() != "log":
            continue
        axis.set_minor_locator(LogLocator(subs=LOG_MINOR_SUBS))
        low, high = sorted(limits())
        if axis is ax.xaxis or (PLAIN_LOG_RANGE[0] <= low and high <= PLAIN_LOG_RANGE[1]):
            axis.set_major_formatter(plain)
            axis.set_minor_formatter(plain)
        else:
            axis.set_major_formatter(powers)
            axis.set_minor_formatter(powers if low > 0 and _major_ticks(low, high) < 2 else NullFormatter())
        _align_minor_labels(axis, "x" if axis is ax.xaxis else "y")


def _major_ticks(low: float, high: float) -> int:
    """The powers of ten within [low, high] (> 0): fewer than two, and the minor ticks are labelled too."""
    return int(np.floor(np.log10(high) + 1e-9) - np.ceil(np.log10(low) - 1e-9) + 1)


def _align_minor_labels(axis, name: str) -> None:
    """Minor tick labels as far from the axis as the major ones (their ticks are shorter)."""
    from matplotlib import rcParams

    offset = rcParams[f"{name}tick.major.size"] - rcParams[f"{name}tick.minor.size"]
    axis.set_tick_params(which="minor", pad=rcParams[f"{name}tick.minor.pad"] + offset)


def save_png(fig, path, dpi: float = DPI) -> None:
    """Write ``fig`` as a PNG to ``path`` (a file name or a binary file object), its logarithmic
    axes labelled as :func:`_label_log_axes` says."""
    for ax in fig.axes:
        _label_log_axes(ax)
    fig.savefig(path, dpi=dpi, format="png", pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})


def new_figure(rows: int, width: float = 8.0, row_height: float = 2.6, legend: float = 0.0, title_lines: int = 1,
               below: float = 0.0):
    """A figure on an Agg canvas with ``rows`` stacked axes sharing x; returns (figure, axes array).

    ``legend``: inches kept free right of the axes (the figure is that much wider) for legends placed
    outside them by :func:`legend_outside` (or a right-hand axis's labels); ``title_lines``: lines of
    the title above the axes; ``below``: inches kept free below the axes (the figure is that much
    taller) for panels the caller places there.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    top = 0.4 + 0.16 * (title_lines - 1)
    height = row_height * rows + 0.5 + top + below
    width = width + legend
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(rows, 1, sharex=True))
    fig.subplots_adjust(left=0.9 / width, right=1 - (0.2 + legend) / width, bottom=(0.55 + below) / height,
                        top=1 - top / height, hspace=0.12)
    return fig, axes


def config_value(ds: xr.Dataset, key: str):
    """The value of the dotted configuration ``key`` recorded with ``ds`` (its ``config`` attribute), or None."""
    import json

    try:
        node = json.loads(str(ds.attrs["config"]))
        for part in key.split("."):
            node = node[part]
    except (KeyError, TypeError, ValueError):
        return None
    return node


def wrap_title(text: str, width: float, fontsize: float = 9.0) -> str:
    """``text`` broken into lines that fit a figure ``width`` inches wide at ``fontsize`` points."""
    import textwrap

    chars = max(40, int(0.92 * width * 72.0 / (0.55 * fontsize)))  # ~0.55 em per character of DejaVu Sans
    return "\n".join(textwrap.wrap(text, chars, break_on_hyphens=False)) or text


def legend_outside(ax, fontsize: float = 7.0, **kwargs):
    """The legend of ``ax`` right of it, outside the axes (it covers no curve); see ``new_figure(legend=...)``."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=fontsize,
                     **kwargs)


def receptance_figure(ds: xr.Dataset, title: str | None = None):
    """Magnitude and phase of the point receptance (and further point outputs), decay rates.

    Cross receptances (multiple beam) get a panel of their own, one curve per output; passive wheels
    a panel of |α_w/α| (point receptance with / without the wheels, Fig. 6.8) and |P/F| per wheel
    (the interaction force, Fig. 6.7). Such figures keep their legends right of the axes.
    """
    cross = "cross_receptance" in ds
    wheels = "receptance_unloaded" in ds
    ratios = "receptance_ratio" in ds or "interaction_force" in ds
    legend = LEGEND_WIDTH if cross or wheels or ratios else 0.0
    text = wrap_title(title or _title(ds), 8.0 + legend)
    fig, axes = new_figure(3 + cross + ratios, legend=legend, title_lines=text.count("\n") + 1)
    ax_mag, ax_phase, ax_decay = axes[0], axes[1], axes[-1]

    def put_legend(ax, **kwargs):
        return legend_outside(ax) if legend else ax.legend(fontsize=7, **kwargs)

    f = ds["frequency"].values
    if cross:
        ax_cross = axes[2]
        for name, units in zip(ds["output"].values, ds["output_units"].values, strict=True):
            ax_cross.loglog(
                f,
                np.abs(ds["cross_receptance"].sel(output=name).values),
                lw=0.9,
                label=f"{name.replace('_', ' ')} ({units})",
            )
        ax_cross.set_ylabel("|cross receptance|")
        put_legend(ax_cross, ncol=2)
        ax_cross.grid(True, which="both", alpha=0.3)
    if ratios:
        _wheel_ratios(ds, axes[2 + cross])
        put_legend(axes[2 + cross])
    ax_mag.loglog(f, np.abs(ds["receptance"].values), label="point receptance" + (", with wheels" if wheels else ""),
                  color="k")
    if wheels:
        ax_mag.loglog(f, np.abs(ds["receptance_unloaded"].values), label="point receptance, without wheels",
                      color="0.5", ls=":")
    for name in ("foot_response", "sleeper_receptance"):
        if name in ds:
            ax_mag.loglog(f, np.abs(ds[name].values), label=name.replace("_", " "), lw=0.9)
    shown = [x for x in (0.9, 1.8, 3.6) if x in ds["position"].values]
    for x in shown:
        ax_mag.loglog(
            f, np.abs(ds["transfer_receptance"].sel(position=x).values), lw=0.8, ls="--", label=f"transfer {x:g} m"
        )
    ax_mag.set_ylabel("|receptance| (m/N)")
    put_legend(ax_mag, ncol=2)
    ax_mag.grid(True, which="both", alpha=0.3)
    ax_phase.semilogx(f, np.degrees(np.angle(ds["receptance"].values)), color="k", label="point receptance")
    if wheels:
        ax_phase.semilogx(f, np.degrees(np.angle(ds["receptance_unloaded"].values)), color="0.5", ls=":",
                          label="without wheels")
        put_legend(ax_phase)
    ax_phase.set_ylabel("phase (deg)")
    ax_phase.set_ylim(-185, 5)
    ax_phase.grid(True, which="both", alpha=0.3)
    ax_decay.semilogx(f, ds["decay_rate"].values, color="k", label=ds["decay_rate"].attrs["long_name"])
    band = _quantile_band(ds)
    if "decay_rate_quantiles" in ds:  # study.uncertainty: the outer quantiles of the samples
        q = ds["decay_rate_quantiles"].values
        ax_decay.fill_between(f, q[0], q[-1], color="k", alpha=0.15, lw=0, label=f"decay rate, {band}")
    if "decay_rate_unloaded" in ds:
        ax_decay.semilogx(f, ds["decay_rate_unloaded"].values, color="0.5", ls=":", label="without wheels")
    if "tdr" in ds:
        ax_decay.step(ds["band"].values, ds["tdr"].values, where="mid", color="C3", label="TDR, one-third octaves")
        if "tdr_quantiles" in ds:
            q = ds["tdr_quantiles"].values
            ax_decay.fill_between(ds["band"].values, q[0], q[-1], step="mid", color="C3", alpha=0.2, lw=0,
                                  label=f"TDR, {band}")
    ax_decay.set_yscale("log")
    ax_decay.set_xlim(f[0], f[-1])  # the axes end where the computed frequencies do (shared x)
    ax_decay.set_ylabel("decay (dB/m)")
    ax_decay.set_xlabel("frequency (Hz)")
    put_legend(ax_decay)
    ax_decay.grid(True, which="both", alpha=0.3)
    fig.suptitle(text, fontsize=9)
    return fig


#: passive wheels whose |P/F| the wheel panel shows: the nearest to the excitation
NEAREST_WHEELS = 4


def _wheel_ratios(ds: xr.Dataset, ax) -> None:
    """|α_w/α| (``receptance_ratio``) and |P/F| per passive wheel (``interaction_force``) on ``ax``."""
    f = ds["frequency"].values
    if "receptance_ratio" in ds:
        ax.semilogx(f, np.abs(ds["receptance_ratio"].values), color="k",
                    label=r"$|\alpha_w / \alpha|$, point receptance"
                    "\nwith / without the wheels")
    if "interaction_force" in ds:
        force = ds["interaction_force"]
        where = np.atleast_1d(ds["wheel_position"].values if "wheel_position" in ds.coords
                              else np.arange(force.sizes["wheel"], dtype=float))
        for j in sorted(np.argsort(np.abs(where), kind="stable")[:NEAREST_WHEELS]):  # the nearest wheels
            z = where[j]
            ax.semilogx(f, np.abs(force.isel(wheel=j).values), color=f"C{j}", ls="--", lw=1.0,
                        label=f"$|P/F|$, wheel at {float(z):g} m")
    ax.axhline(1.0, color="0.6", lw=0.6)
    ax.set_ylabel("ratio (–)")
    ax.grid(True, which="both", alpha=0.3)


def plot_receptance(ds: xr.Dataset, path: str | Path, title: str | None = None) -> Path:
    """Write :func:`receptance_figure` as a PNG to ``path``."""
    path = Path(path)
    save_png(receptance_figure(ds, title), path)
    return path


def _quantile_band(ds: xr.Dataset) -> str:
    """``5–95 % of 200 samples``: the band a Monte Carlo run's shading spans."""
    from railfw.results.plots.uncertainty import quantile_range

    return (f"{quantile_range(ds)} of {int(ds.attrs.get('uncertainty_samples', 0))} samples"
            if "quantile" in ds.coords else "")


def _title(ds: xr.Dataset) -> str:
    from railfw.results.plots.uncertainty import with_notes

    return with_notes(_bare_title(ds), ds)


def _bare_title(ds: xr.Dataset) -> str:
    attrs = ds.attrs
    n = attrs.get("num_supports")
    discrete = attrs.get("support") == "discrete"
    supports = f"{n} discrete supports" if discrete else "continuous support"
    title = f"{attrs.get('rail_model')} rail, {supports}"
    if discrete and attrs.get("far_field"):
        title += f", {attrs['far_field']} far field"
    if discrete:
        title += f", excitation {attrs.get('excitation')}"
    positions = np.atleast_1d(np.asarray(attrs.get("wheel_positions", []), dtype=float))
    loads = np.atleast_1d(np.asarray(attrs.get("wheel_loads", []), dtype=float))
    if positions.size:
        where = ", ".join(f"{z:g}" for z in positions)
        title += f"; wheels at {where} m"
        if loads.size and str(attrs.get("wheel_preload", "true")) == "true":
            same = np.allclose(loads, loads[0])
            title += (f", {loads.size} × {loads[0] / 1e3:g} kN" if same and loads.size > 1
                      else f", loads {', '.join(f'{p / 1e3:g}' for p in loads)} kN")
        if attrs.get("wheel_model") not in (None, "none"):
            title += f" ({attrs.get('wheel_model')} wheel)"
    return title


def import_matplotlib() -> None:
    """Import the parts of matplotlib that :func:`new_figure` uses (the slow part of a first plot; see
    docs/performance.md, "Small fixed costs quoted in the code")."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: F401
    from matplotlib.figure import Figure  # noqa: F401


def warm_up() -> None:
    """Draw a throw-away log-log figure (fonts, tick text, PNG encoder loaded once per process)."""
    import io

    fig, axes = new_figure(1)
    axes[0].loglog([50.0, 1500.0], [1e-9, 1e-8], label="warm-up")
    axes[0].set_xlabel("frequency (Hz)")
    axes[0].legend()
    save_png(fig, io.BytesIO())
