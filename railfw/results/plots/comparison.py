"""The plot of the comparison study's result (ExcitationComparisonStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot"]

#: line style per excitation, in the order of the excitation axis
LINE_STYLES = ("-", ":", "--", "-.")


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Point receptances of every excitation overlaid (and foot / cross receptances), decay rates."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from railfw.results.plots.common import save_png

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
    rows = 3 + len(extra)
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.3 * rows + 0.8), sharex=True, constrained_layout=True)
    ax_mag, ax_phase, *ax_extra, ax_decay = axes
    for e in excitations:
        alpha = ds["receptance"].sel(excitation=e).values
        ax_mag.semilogy(f, np.abs(alpha), color="k", ls=styles[e], lw=1.0, label=e)
        ax_phase.plot(f, np.degrees(np.angle(alpha)), color="k", ls=styles[e], lw=1.0, label=e)
        decay = ds["decay_rate"].sel(excitation=e).values
        ax_decay.semilogy(f, decay, color="k", ls=styles[e], lw=1.0,
                          label=f"{e}: decay over {ds.attrs['decay_distance']:g} m")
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
        ax.legend(fontsize=6.5, ncol=2)
        ax.grid(True, which="both", alpha=0.3)
    ax_mag.set_ylabel("|point receptance| (m/N)", fontsize=8)
    ax_mag.legend(fontsize=7)
    ax_phase.set_ylabel("phase (deg)", fontsize=8)
    ax_phase.set_ylim(-185, 5)
    ax_decay.set_ylabel("decay (dB/m)", fontsize=8)
    ax_decay.set_xlabel("frequency (Hz)")
    ax_decay.legend(fontsize=6.5)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    supports = ", ".join(f"{e} {n}" for e, n in zip(excitations, ds["num_supports"].values, strict=True))
    names = {"-": "solid", ":": "dotted", "--": "dashed", "-.": "dash-dot"}
    keys = ", ".join(f"{names[styles[e]]} {e}" for e in excitations)
    fig.suptitle(f"{ds.attrs.get('rail_model')} rail, {ds.attrs.get('support')} supports ({supports}), "
                 f"d = {ds.attrs.get('spacing'):g} m; {keys}", fontsize=9)
    path = Path(path)
    save_png(fig, path, dpi=110)
    plt.close(fig)
    return path
