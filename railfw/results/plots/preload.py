"""The plot of the preload study's result (PreloadStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot", "preload_figure"]

#: per-support panels: variable, axis label, scale (N -> kN, N/m -> MN/m)
SUPPORT_PANELS = (
    ("pad_preload", "pad preload (kN)", 1e-3),
    ("ballast_preload", "ballast preload (kN)", 1e-3),
    ("pad_stiffness", "pad stiffness (MN/m)", 1e-6),
    ("ballast_stiffness", "ballast stiffness (MN/m)", 1e-6),
)


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Write :func:`preload_figure` as a PNG to ``path``."""
    from railfw.results.plots.common import save_png

    path = Path(path)
    save_png(preload_figure(ds), path)
    return path


def preload_figure(ds: xr.Dataset):
    """Deflection (mm) and reaction (kN/m), each beside the linear foundation's (Fig. 4.7, 7.2-7.3);
    per support the pad and ballast preloads (kN, Tables 4.3-4.4, Fig. 7.4) and the preloaded pad and
    ballast stiffnesses (MN/m, Tables 4.5-4.6, Fig. 7.5); legends right of the axes."""
    from railfw.results.plots.common import LEGEND_WIDTH, legend_outside, new_figure

    panels = [panel for panel in SUPPORT_PANELS if panel[0] in ds]
    fig, axes = new_figure(2 + len(panels), row_height=2.2, legend=LEGEND_WIDTH + 0.3)
    ax_u, ax_r, *ax_s = axes
    z = ds["position"].values
    markers = dict(zip([str(e) for e in ds["excitation"].values], "os^v", strict=False))
    method = ds.attrs["preload_method"].replace("_", " ")
    for i, cls in enumerate(ds["ballast_class"].values):
        part = ds.sel(ballast_class=cls)
        k = float(part["linear_modulus"]) / 1e6
        ax_u.plot(z, 1e3 * part["deflection"].values, color=f"C{i}", label=f"{cls}: {method}")
        ax_u.plot(z, 1e3 * part["linear_deflection"].values, color=f"C{i}", ls="--", lw=0.8,
                  label=f"{cls}: linear, k = {k:.2f} MN/m²")
        ax_r.plot(z, part["foundation_reaction"].values / 1e3, color=f"C{i}", label=f"{cls}: {method}")
        ax_r.plot(z, part["mixed_reaction"].values / 1e3, color=f"C{i}", ls="--", lw=0.8,
                  label=f"{cls}: non-linear law at the\nlinear deflection")
        ax_r.plot(z, part["linear_reaction"].values / 1e3, color=f"C{i}", ls=":", lw=0.8,
                  label=f"{cls}: linear k u")
        for exc, marker in markers.items():
            sub = part.sel(excitation=exc)
            zs = sub["support_position"].values
            where = "above a sleeper" if exc == "sleeper" else exc.replace("midspan", "at mid-span")
            for ax, (var, _, scale) in zip(ax_s, panels, strict=True):
                ax.plot(zs, sub[var].values * scale, color=f"C{i}", marker=marker, ms=3, lw=0.8,
                        ls="-" if exc == "sleeper" else "--", label=f"{cls} ballast, load {where}")
    ax_u.invert_yaxis()
    ax_u.set_ylabel("deflection (mm)")
    ax_r.set_ylabel("reaction (kN/m)")
    for ax, (_, label, _) in zip(ax_s, panels, strict=True):
        ax.set_ylabel(label)
    axes[-1].set_xlabel("position (m)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        legend_outside(ax, fontsize=6.5)
    for zw in np.atleast_1d(ds.attrs["wheel_positions"]):
        for ax in axes:
            ax.axvline(float(zw), color="0.5", lw=0.6, ls=":")
    loads = ", ".join(f"{f / 1e3:g}" for f in np.atleast_1d(ds.attrs["wheel_loads"]))
    where = ", ".join(f"{float(z):g}" for z in np.atleast_1d(ds.attrs["wheel_positions"]))
    fig.suptitle(f"static preload: wheel loads {loads} kN at {where} m, {method}", fontsize=9)
    return fig
