"""The plot of the pass_by study's result (PassByStudy): levels at the microphone, CNOSSOS-EU transfer functions."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

__all__ = ["plot", "pass_by_figure", "RIGHT_AXIS"]

#: inches kept right of the axes for the right-hand axis's tick labels and label (L_R,TOT)
RIGHT_AXIS = 0.75


def pass_by_figure(ds: xr.Dataset):
    """L_pAeq,Tp per band of the train and of rail, sleepers and wheels; the sound power per wagon
    length of one rail per component; L_H,TR, L_H,VEH and L_R,TOT (CNOSSOS-EU); for a Monte Carlo
    run the A-weighted levels at the microphone with their spread (and a measure's paired difference)."""
    from railfw.results.plots.common import new_figure, wrap_title
    from railfw.results.plots.uncertainty import (
        has_samples,
        level_panel_height,
        level_panels,
        quantile_range,
        with_notes,
    )

    title = wrap_title(with_notes(
        f"pass-by at {ds.attrs['receiver_distance']:g} m, {ds.attrs['receiver_height']:g} m above the rail head: "
        f"{ds.attrs['vehicles']} wagons ({ds.attrs['train_length']:g} m) at {ds.attrs['speed']:g} m/s, "
        f"T_p = {ds.attrs['pass_by_time']:.2f} s; ground {ds.attrs['ground']}, directivity {ds.attrs['directivity']}",
        ds), 8.0 + RIGHT_AXIS, fontsize=8)
    rows = ([("train", "pass_by_level_a", {})] + [(str(c).replace("_", " "), "component_pass_by_level_a",
                                                   {"component": c}) for c in ds["component"].values]
            if has_samples(ds) and "pass_by_level_a_quantiles" in ds else [])
    below = level_panel_height(len(rows)) + 0.35 if rows else 0.0  # the A-weighted levels' panel
    fig, (ax_p, ax_w, ax_h) = new_figure(3, legend=RIGHT_AXIS, title_lines=title.count("\n") + 1, below=below)
    centre = ds["band"].values
    ax_p.semilogx(centre, ds["pass_by_level"].values, color="k", lw=1.6, marker="o", ms=3,
                  label=f"train: {float(ds['pass_by_level_a']):.1f} dB(A)")
    if "pass_by_level_quantiles" in ds:  # study.uncertainty: the outer quantiles as a band
        q, span = ds["pass_by_level_quantiles"].values, ds["pass_by_level_a_quantiles"].values
        ax_p.fill_between(centre, q[0], q[-1], color="k", alpha=0.15, lw=0,
                          label=f"train, {quantile_range(ds)}: {span[0]:.1f}–{span[-1]:.1f} dB(A)")
    for c in ("rail", "sleeper", "wheel"):
        if c in ds["component"].values:
            level = ds["component_pass_by_level"].sel(component=c).values
            total = float(ds["component_pass_by_level_a"].sel(component=c))
            ax_p.semilogx(centre, level, marker=".", label=f"{c}: {total:.1f} dB(A)")
            ax_w.semilogx(centre, ds["sound_power_level"].sel(component=c).values, marker=".",
                          label=f"{c}: {float(ds['sound_power_level_a'].sel(component=c)):.1f} dB(A)")
    ax_p.set_ylabel("$L_{pAeq,T_p}$ (dB)")
    ax_w.set_ylabel("$L_W$ per wagon, one rail\n(dB re 10⁻¹² W)")
    ax_h.semilogx(centre, ds["track_transfer_level"].values, marker=".", label="L_H,TR (track, per axle)")
    if "vehicle_transfer_level" in ds:
        ax_h.semilogx(centre, ds["vehicle_transfer_level"].values, marker=".", label="L_H,VEH (vehicle, per axle)")
    ax_r = ax_h.twinx()
    ax_r.semilogx(centre, ds["total_roughness_level"].values, color="0.5", ls="--", label="L_R,TOT (right)")
    ax_r.set_ylabel("$L_{R,TOT}$ (dB re 1 µm)")
    ax_h.set_ylabel("$L_H$ (dB re 1 pW/µm²)")
    ax_h.set_xlabel("one-third-octave band centre (Hz)")
    for ax in (ax_p, ax_w, ax_h):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    ax_r.legend(fontsize=7, loc="upper left")
    if rows:  # study.uncertainty: the A-weighted levels at the microphone, their spread (and the measure's effect)
        level_panels(fig, (0.9, 0.15, fig.get_size_inches()[0] - 1.1, below - 0.35), ds, rows)
    fig.suptitle(title, fontsize=8)
    return fig


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Write :func:`pass_by_figure` as a PNG to ``path``."""
    from railfw.results.plots.common import save_png

    path = Path(path)
    save_png(pass_by_figure(ds), path)
    return path
