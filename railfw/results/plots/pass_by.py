"""The plot of the pass_by study's result (PassByStudy): levels at the microphone and the CNOSSOS-EU transfer functions."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

__all__ = ["plot"]


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """L_pAeq,Tp per band of the train and of rail, sleepers and wheels; the sound power per wagon
    length of one rail per component; L_H,TR, L_H,VEH and L_R,TOT (CNOSSOS-EU)."""
    from railfw.results.plots.common import new_figure, save_png

    fig, (ax_p, ax_w, ax_h) = new_figure(3)
    centre = ds["band"].values
    ax_p.semilogx(centre, ds["pass_by_level"].values, color="k", lw=1.6, marker="o", ms=3,
                  label=f"train: {float(ds['pass_by_level_a']):.1f} dB(A)")
    if "pass_by_level_quantiles" in ds:  # study.uncertainty: the outer quantiles as a band
        q, span = ds["pass_by_level_quantiles"].values, ds["pass_by_level_a_quantiles"].values
        ax_p.fill_between(centre, q[0], q[-1], color="k", alpha=0.15, lw=0,
                          label=f"train: {span[0]:.1f}-{span[-1]:.1f} dB(A), quantiles "
                                f"{ds['quantile'].values[0]:g}-{ds['quantile'].values[-1]:g}")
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
    fig.suptitle(f"pass-by at {ds.attrs['receiver_distance']:g} m, {ds.attrs['receiver_height']:g} m above the rail "
                 f"head: {ds.attrs['vehicles']} wagons ({ds.attrs['train_length']:g} m) at {ds.attrs['speed']:g} m/s, "
                 f"T_p = {ds.attrs['pass_by_time']:.2f} s; ground {ds.attrs['ground']}, directivity "
                 f"{ds.attrs['directivity']}", fontsize=8)
    path = Path(path)
    save_png(fig, path)
    return path
