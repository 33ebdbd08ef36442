"""The plot of the preload study's result (PreloadStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot"]


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Deflection (mm) and reaction (kN/m), each beside the linear foundation's (Fig. 4.7, 7.2-7.3),
    and the preloaded pad and ballast stiffnesses (MN/m) per support (Fig. 7.5)."""
    from railfw.results.plots.common import new_figure, save_png

    fig, (ax_u, ax_r, ax_p, ax_b) = new_figure(4)
    z = ds["position"].values
    markers = dict(zip([str(e) for e in ds["excitation"].values], "os", strict=False))
    method = ds.attrs["preload_method"].replace("_", " ")
    for i, cls in enumerate(ds["ballast_class"].values):
        part = ds.sel(ballast_class=cls)
        k = float(part["linear_modulus"]) / 1e6
        ax_u.plot(z, 1e3 * part["deflection"].values, color=f"C{i}", label=f"{cls}: {method}")
        ax_u.plot(z, 1e3 * part["linear_deflection"].values, color=f"C{i}", ls="--", lw=0.8,
                  label=f"{cls}: linear, k = {k:.2f} MN/m²")
        ax_r.plot(z, part["foundation_reaction"].values / 1e3, color=f"C{i}", label=f"{cls}: {method}")
        ax_r.plot(z, part["mixed_reaction"].values / 1e3, color=f"C{i}", ls="--", lw=0.8,
                  label=f"{cls}: non-linear law at the linear deflection")
        ax_r.plot(z, part["linear_reaction"].values / 1e3, color=f"C{i}", ls=":", lw=0.8,
                  label=f"{cls}: linear k u")
        for exc, marker in markers.items():
            sub = part.sel(excitation=exc)
            zs = sub["support_position"].values
            for ax, var in ((ax_p, "pad_stiffness"), (ax_b, "ballast_stiffness")):
                ax.plot(zs, sub[var].values / 1e6, color=f"C{i}", marker=marker, ms=3, lw=0.8,
                        label=f"{cls}, {exc}")
    ax_u.invert_yaxis()
    ax_u.set_ylabel("deflection (mm)")
    ax_r.set_ylabel("reaction (kN/m)")
    ax_p.set_ylabel("pad stiffness (MN/m)")
    ax_b.set_ylabel("ballast stiffness (MN/m)")
    ax_b.set_xlabel("position (m)")
    for ax in (ax_u, ax_r, ax_p, ax_b):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6, ncol=3)
    for zw in np.atleast_1d(ds.attrs["wheel_positions"]):
        for ax in (ax_u, ax_r):
            ax.axvline(float(zw), color="0.5", lw=0.6, ls=":")
    loads = ", ".join(f"{f / 1e3:g}" for f in np.atleast_1d(ds.attrs["wheel_loads"]))
    fig.suptitle(f"static preload: wheel loads {loads} kN, {method}", fontsize=9)
    path = Path(path)
    save_png(fig, path)
    return path
