"""The plot of the train_noise study's result (TrainNoiseStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot", "train_noise_figure"]

#: roughness amplitude the per-unit-roughness levels are drawn for (m): 1 µm
ROUGHNESS = 1e-6


def train_noise_figure(ds: xr.Dataset):
    """Figs 8.3-8.6 and 8.15 on one figure: four narrow-band panels over frequency (receptance, receptance
    sum, contact force and velocity sums for 1 µm roughness) above the one-third-octave sound power; for a
    Monte Carlo run the A-weighted sound power per component with its spread below them (and a measure's
    paired difference: :func:`railfw.results.plots.uncertainty.level_panels`)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from railfw.results.plots.common import LEGEND_WIDTH, legend_outside, wrap_title
    from railfw.results.plots.uncertainty import (
        has_samples,
        level_panel_height,
        level_panels,
        quantile_range,
        with_notes,
    )

    width = 8.0 + LEGEND_WIDTH
    title = wrap_title(with_notes(f"train noise: {ds.attrs.get('rail_model')} rail, {ds.attrs.get('support')} "
                                  f"({ds.attrs.get('excitation')}), track type {ds.attrs.get('track_type')}, "
                                  f"{ds.attrs.get('wheel_load', 0) / 1e3:g} kN per wheel", ds), width)
    top = 0.55 + 0.16 * title.count("\n")
    rows = [(str(c).replace("_", " "), "sound_power_level_a", {"component": c}) for c in ds["component"].values
            ] if has_samples(ds) and "sound_power_level_a_quantiles" in ds else []
    below = level_panel_height(len(rows)) + 0.35 if rows else 0.0  # the A-weighted levels' panel, below the bands
    height = 14.2 + below + top - 0.55
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(6, 1, height_ratios=[1, 1, 1, 1, 0.32, 1.1], hspace=0.12)
    narrow = [fig.add_subplot(grid[0])]
    narrow += [fig.add_subplot(grid[i], sharex=narrow[0]) for i in (1, 2, 3)]
    ax_band = fig.add_subplot(grid[5])
    fig.subplots_adjust(left=0.95 / width, right=1 - (0.2 + LEGEND_WIDTH) / width, bottom=(0.55 + below) / height,
                        top=1 - top / height)
    f = ds["frequency"].values
    z = ds["wheel_position"].values
    ref = int(np.argmin(np.where(z > 0, z, np.inf))) if np.any(z > 0) else 0
    label = f"wheel at {z[ref]:g} m"
    narrow[0].loglog(f, np.abs(ds["receptance"].values[ref]), color="k", label=label)
    narrow[0].set_ylabel(r"rail $|\alpha_R|$ (m/N)")
    narrow[1].loglog(f, np.abs(ds["receptance_sum"].values[ref]), color="k",
                     label=r"sum $\alpha_W + \alpha_C + \alpha_R$")
    narrow[1].loglog(f, np.abs(ds["wheel_receptance"].values), ls="--", label=r"wheel $\alpha_W$")
    narrow[1].loglog(f, np.full(f.shape, float(ds["contact_receptance"].values)), ls="-.", label=r"contact $\alpha_C$")
    narrow[1].loglog(f, np.abs(ds["receptance"].values[ref]), ls=":", label=r"rail $\alpha_R$")
    narrow[1].set_ylabel("|receptance| (m/N)")
    narrow[2].semilogx(f, 20 * np.log10(np.abs(ds["contact_force"].values[ref]) * ROUGHNESS), color="k", label=label)
    narrow[2].set_ylabel("|F|, 1 µm roughness\n(dB re 1 N)")
    for name, values in zip(ds["rail_component"].values, ds["rail_velocity_sum"].values, strict=True):
        part = str(name).replace("rail_", "").replace("_", " ")
        narrow[3].semilogx(f, 10 * np.log10(values * ROUGHNESS**2), label=f"rail {part}: " + r"$\Sigma|v|^2\Delta z$")
    narrow[3].semilogx(f, 10 * np.log10(ds["sleeper_velocity_sum"].values * ROUGHNESS**2),
                       label=r"sleepers: $\Sigma|v_s|^2$")
    narrow[3].set_ylabel("velocity sums, 1 µm roughness\n(dB re 1 m³/s², sleepers 1 m²/s²)", fontsize=9)
    narrow[3].set_xlabel("frequency (Hz)")
    for ax in narrow[:3]:
        ax.tick_params(which="both", labelbottom=False)
    centre = ds["band"].values
    for c, level in zip(ds["component"].values, ds["sound_power_level"].values, strict=True):
        if c in ("rail", "sleeper", "wheel"):
            total = float(ds["sound_power_level_a"].sel(component=c))
            line = ax_band.semilogx(centre, level, marker="o", label=f"{c}: {total:.1f} dB(A)")[0]
            if "sound_power_level_quantiles" in ds:  # study.uncertainty: the outer quantiles as a band
                q = ds["sound_power_level_quantiles"].sel(component=c).values
                span = ds["sound_power_level_a_quantiles"].sel(component=c).values
                ax_band.fill_between(centre, q[0], q[-1], color=line.get_color(), alpha=0.2, lw=0,
                                     label=f"{c}, {quantile_range(ds)}: {span[0]:.1f}–{span[-1]:.1f} dB(A)")
    ax_band.set_ylabel("sound power $L_W$\n(dB re 10⁻¹² W)")
    ax_band.set_xlabel("one-third-octave band centre frequency (Hz)")
    for ax in [*narrow, ax_band]:
        legend_outside(ax)
        ax.grid(True, which="both", alpha=0.3)
    if rows:  # study.uncertainty: the A-weighted level of each component, its spread (and the measure's effect)
        level_panels(fig, (0.95, 0.15, width - 1.15, below - 0.35), ds, rows)
    fig.suptitle(title, fontsize=9)
    return fig


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Write :func:`train_noise_figure` as a PNG to ``path``."""
    from railfw.results.plots.common import save_png

    path = Path(path)
    save_png(train_noise_figure(ds), path)
    return path
