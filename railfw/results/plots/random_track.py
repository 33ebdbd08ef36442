"""The plot of the random_track study's result (RandomTrackStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from railfw.kernels.peaks import level_db

__all__ = ["plot"]


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Like thesis Figs 5.6-5.11: mean ± std with the uniform track; the plotted sample beside it."""
    from railfw.results.plots.common import new_figure, save_png

    vibration = "rail_vibration" in ds
    fig, axes = new_figure(6 if vibration else 4)
    f = ds["frequency"].values
    k = int(ds.attrs.get("plot_sample", 0))

    def band(ax, name, uniform, ylabel, scale="linear"):
        mean, std = ds[f"{name}_mean"].values, ds[f"{name}_std"].values
        ax.plot(f, mean, color="k", lw=1.1, label="mean")
        ax.plot(f, mean + std, color="k", lw=0.7, ls=":", label="mean ± std")
        ax.plot(f, mean - std, color="k", lw=0.7, ls=":")
        if uniform is not None:
            ax.plot(f, uniform, color="C3", lw=0.8, ls="--", label="uniform track")
        ax.set_yscale(scale)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.legend(fontsize=7)

    band(axes[0], "receptance_level", level_db(ds["uniform_receptance"].values), "level (dB re 1 m/N)")
    band(axes[1], "decay_rate", ds["uniform_decay_rate"].values, "decay (dB/m)", "log")
    band(axes[2], "receptance_phase", np.degrees(np.angle(ds["uniform_receptance"].values)), "phase (deg)")
    axes[3].plot(f, level_db(ds["receptance"].isel(sample=k).values), color="k", lw=0.9, label=f"sample {k}")
    axes[3].plot(f, level_db(ds["uniform_receptance"].values), color="C3", lw=0.8, ls="--", label="uniform track")
    axes[3].set_ylabel("level (dB re 1 m/N)", fontsize=8)
    axes[3].legend(fontsize=7)
    if vibration:
        rough = "rail_roughness_vibration" in ds  # the thesis's Fig. 5.11: for the roughness
        for ax, kind in zip(axes[4:], ("rail", "sleeper"), strict=True):
            name = f"{kind}_roughness_vibration" if rough else f"{kind}_vibration"
            band(ax, f"{name}_level", 10 * np.log10(ds[f"uniform_{name}"].values),
                 f"{kind} (dB, {ds.attrs.get('roughness', 0):g} m roughness)" if rough else f"{kind} (dB, per N²)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[-1].set_xlabel("frequency (Hz)")
    variables = "; ".join(f"{k.removeprefix('random_')}: {v}" for k, v in ds.attrs.items()
                          if k.startswith("random_"))
    fig.suptitle(f"{ds.attrs.get('samples')} random tracks, {ds.attrs.get('num_supports')} supports, "
                 f"{ds.attrs.get('excitation')}; {variables}", fontsize=8)
    path = Path(path)
    save_png(fig, path)
    return path
