"""The plot of the comparison study's result (ExcitationComparisonStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot", "comparison_figure"]

#: line style per excitation, in the order of the excitation axis
LINE_STYLES = ("-", ":", "--", "-.")


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Write :func:`comparison_figure` as a PNG to ``path``."""
    import matplotlib.pyplot as plt

    from railfw.results.plots.common import save_png

    fig = comparison_figure(ds)
    path = Path(path)
    save_png(fig, path, dpi=110)
    plt.close(fig)
    return path


def comparison_figure(ds: xr.Dataset):
    """Point receptances of every excitation overlaid (and foot / cross receptances), decay rates;
    with passive wheels also the wheel-free curves (grey) and a panel of |α_w/α| and |P/F|."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from railfw.results.plots.common import LEGEND_WIDTH, config_value, legend_outside, wrap_title

    f = ds["frequency"].values
    excitations = [str(e) for e in ds["excitation"].values]
    styles = dict(zip(excitations, LINE_STYLES, strict=False))
    extra = []
    if "foot_response" in ds:
        extra.append(("foot response |u_f / F| (m/N)", [("foot_response", None)]))
    if "cross_receptance" in ds:
        units = ds["output_units"].values if "output_units" in ds.coords else ["m/N"] * ds.sizes["output"]
        for unit in dict.fromkeys(str(u) for u in units):
            outs = [str(o) for o, u in zip(ds["output"].values, units, strict=True) if str(u) == unit]
            extra.append((f"cross receptance ({unit})", [("cross_receptance", o) for o in outs]))
    wheels = "receptance_unloaded" in ds
    ratios = "receptance_ratio" in ds or "interaction_force" in ds
    rows = 3 + len(extra) + ratios
    fig, axes = plt.subplots(rows, 1, figsize=(8 + LEGEND_WIDTH, 2.3 * rows + 0.8), sharex=True,
                             constrained_layout=True)
    ax_mag, ax_phase, *ax_extra, ax_decay = axes
    if ratios:
        *ax_extra, ax_ratio = ax_extra
    for e in excitations:
        alpha = ds["receptance"].sel(excitation=e).values
        with_wheels = ", with wheels" if wheels else ""
        ax_mag.semilogy(f, np.abs(alpha), color="k", ls=styles[e], lw=1.0, label=e + with_wheels)
        ax_phase.plot(f, np.degrees(np.angle(alpha)), color="k", ls=styles[e], lw=1.0, label=e + with_wheels)
        decay = ds["decay_rate"].sel(excitation=e).values
        ax_decay.semilogy(f, decay, color="k", ls=styles[e], lw=1.0,
                          label=f"{e}: decay over {ds.attrs['decay_distance']:g} m")
        if wheels:
            bare = ds["receptance_unloaded"].sel(excitation=e).values
            ax_mag.semilogy(f, np.abs(bare), color="0.55", ls=styles[e], lw=0.8, label=f"{e}, without wheels")
            ax_phase.plot(f, np.degrees(np.angle(bare)), color="0.55", ls=styles[e], lw=0.8,
                          label=f"{e}, without wheels")
            if "decay_rate_unloaded" in ds:
                ax_decay.semilogy(f, ds["decay_rate_unloaded"].sel(excitation=e).values, color="0.55", ls=styles[e],
                                  lw=0.8, label=f"{e}: without wheels")
        if ratios:
            _ratios(ds.sel(excitation=e), ax_ratio, e, styles[e])
        if "tdr" in ds:
            ax_decay.step(ds["band"].values, ds["tdr"].sel(excitation=e).values, where="mid", color="C3",
                          ls=styles[e], label=f"{e}: TDR, one-third octaves")
    for ax, (ylabel, series) in zip(ax_extra, extra, strict=True):
        for c, (var, output) in enumerate(series):
            for e in excitations:
                values = ds[var].sel(excitation=e)
                if output is not None:
                    values = values.sel(output=output)
                label = f"{output.replace('_', ' ') if output else var.replace('_', ' ')}, {e}"
                ax.semilogy(f, np.abs(values.values), color=f"C{c}", ls=styles[e], lw=1.0, label=label)
        ax.set_ylabel(ylabel, fontsize=8)
        legend_outside(ax, fontsize=6.5)
        ax.grid(True, which="both", alpha=0.3)
    ax_mag.set_ylabel("|point receptance| (m/N)", fontsize=8)
    legend_outside(ax_mag)
    ax_phase.set_ylabel("phase (deg)", fontsize=8)
    ax_phase.set_ylim(-185, 5)
    if wheels:
        legend_outside(ax_phase)
    if ratios:
        ax_ratio.axhline(1.0, color="0.6", lw=0.6)
        ax_ratio.set_ylabel("ratio (–)", fontsize=8)
        legend_outside(ax_ratio, fontsize=6.5)
    ax_decay.set_ylabel("decay (dB/m)", fontsize=8)
    ax_decay.set_xlabel("frequency (Hz)")
    legend_outside(ax_decay, fontsize=6.5)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    supports = ", ".join(f"{e} {n}" for e, n in zip(excitations, ds["num_supports"].values, strict=True))
    names = {"-": "solid", ":": "dotted", "--": "dashed", "-.": "dash-dot"}
    keys = ", ".join(f"{names[styles[e]]} {e}" for e in excitations)
    title = (f"{ds.attrs.get('rail_model')} rail, {ds.attrs.get('support')} supports ({supports}), "
             f"d = {ds.attrs.get('spacing'):g} m; {keys}")
    loads = np.atleast_1d(np.asarray(ds.attrs.get("wheel_loads", []), dtype=float))
    positions = np.atleast_1d(np.asarray(ds.attrs.get("wheel_positions", []), dtype=float))
    if positions.size and ds.attrs.get("wheel_model") not in (None, "none"):
        title += f"; {ds.attrs['wheel_model']} wheels at {', '.join(f'{z:g}' for z in positions)} m"
    if loads.size and str(ds.attrs.get("wheel_preload", "true")) == "true":
        title += f"; {loads.size} × {loads[0] / 1e3:g} kN" if np.allclose(loads, loads[0]) else \
            f"; loads {', '.join(f'{p / 1e3:g}' for p in loads)} kN"
    foundation = config_value(ds, "track.preload.foundation") if loads.size else None
    if foundation:
        title += f", {str(foundation).replace('_', ' ')} foundation"
    fig.suptitle(wrap_title(title, 8 + LEGEND_WIDTH), fontsize=9)
    return fig


def _ratios(part: xr.Dataset, ax, excitation: str, style: str) -> None:
    """|α_w/α| and |P/F| of the nearest passive wheels for one excitation on ``ax``."""
    from railfw.results.plots.common import NEAREST_WHEELS

    f = part["frequency"].values
    if "receptance_ratio" in part:
        ax.plot(f, np.abs(part["receptance_ratio"].values), color="k", ls=style, lw=1.0,
                label=rf"$|\alpha_w/\alpha|$, {excitation}")
    if "interaction_force" in part:
        where = np.atleast_1d(part["wheel_position"].values) if "wheel_position" in part.coords else \
            np.arange(part.sizes["wheel"], dtype=float)
        for c, j in enumerate(sorted(np.argsort(np.abs(where), kind="stable")[:NEAREST_WHEELS])):
            ax.plot(f, np.abs(part["interaction_force"].isel(wheel=j).values), color=f"C{c}", ls=style, lw=0.9,
                    label=f"$|P/F|$, wheel at {float(where[j]):g} m, {excitation}")
