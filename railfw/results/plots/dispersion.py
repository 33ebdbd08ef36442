"""The plot of the dispersion study's result (DispersionStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot"]


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Re k (solid) and -Im k (dotted) per wave vs frequency; decay rate per wave below."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from railfw.results.plots.common import save_png

    f = ds["frequency"].values
    k = ds["wavenumber"].values
    decay = ds["decay_rate_per_wave"].values
    labels = ds["wave_label"].values
    fig, (ax_k, ax_d) = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True, constrained_layout=True)
    for j, label in enumerate(labels):
        color = f"C{j}"
        ax_k.plot(f, k[:, j].real, color=color, lw=1.2, label=f"wave {label}")
        ax_k.plot(f, -k[:, j].imag, color=color, lw=1.0, ls=":")
        positive = np.where(decay[:, j] > 0, decay[:, j], np.nan)
        ax_d.plot(f, positive, color=color, lw=1.2, label=f"wave {label}")
    top = float(np.nanmax(np.abs(k.real)))
    ax_k.set_ylim(min(-0.05 * top, float(np.nanmin(k.real)) * 1.05), 1.15 * max(top, 1e-3))
    ax_k.axhline(0.0, color="0.6", lw=0.6)
    ax_k.set_ylabel("wavenumber (rad/m)\nRe k solid, -Im k dotted")
    ax_k.legend(fontsize=7, ncol=2)
    ax_k.grid(True, alpha=0.3)
    cuts = ds["cuton_frequency"].values
    for cut in cuts[(cuts > f[0]) & (cuts < f[-1])]:
        ax_k.axvline(cut, color="0.5", lw=0.6, ls="--")
    if np.any(decay > 0):
        ax_d.set_yscale("log")  # undamped propagating waves (decay 0) fall below the axis
        top = float(decay.max())
        ax_d.set_ylim(max(float(decay[decay > 0].min()), 1e-4 * top, 1e-3) * 0.8, top * 1.5)
    ax_d.set_ylabel("decay rate (dB/m)")
    ax_d.set_xlabel("frequency (Hz)")
    ax_d.legend(fontsize=7, ncol=2)
    ax_d.grid(True, which="both", alpha=0.3)
    attrs = ds.attrs
    state = "damped" if attrs.get("damped") else "undamped"
    where = "free rail" if attrs.get("support") == "free" else "continuously supported rail"
    fig.suptitle(f"{attrs.get('rail_model')} model, {where}, {state}: dispersion (dashed: free-rail cut-ons)",
                 fontsize=9)
    path = Path(path)
    save_png(fig, path, dpi=110)
    plt.close(fig)
    return path
