"""The plot of the roughness study's result (RoughnessResponseStudy)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

__all__ = ["plot"]


def plot(ds: xr.Dataset, path: str | Path) -> Path:
    """Receptances alpha_W, alpha_C, alpha_R and their sum (Fig. 6.6); contact force and responses per roughness."""
    from railfw.results.plots.common import new_figure, save_png

    fig, (ax_r, ax_f, ax_u) = new_figure(3)
    f = ds["frequency"].values
    ax_r.loglog(f, np.abs(ds["receptance_sum"].values), color="k", label="sum")
    ax_r.loglog(f, np.abs(ds["wheel_receptance"].values), ls="--", label="wheel")
    ax_r.loglog(f, np.full(f.shape, abs(float(ds["contact_receptance"].values))), ls="-.", label="contact spring")
    ax_r.loglog(f, np.abs(ds["receptance"].values), ls=":", label="rail")
    ax_r.set_ylabel("|receptance| (m/N)")
    ax_f.loglog(f, np.abs(ds["contact_force"].values), color="k", label="contact force")
    ax_f.set_ylabel("|F/r| (N/m)")
    for name in ("rail_response", "wheel_response", "sleeper_response"):
        if name in ds:
            ax_u.loglog(f, np.abs(ds[name].values), label=name.replace("_", " "))
    ax_u.set_ylabel("|u/r|")
    ax_u.set_xlabel("frequency (Hz)")
    for ax in (ax_r, ax_f, ax_u):
        ax.legend(fontsize=7)
        ax.grid(True, which="both", alpha=0.3)
    passive = ds.sizes.get("wheel", 0)
    fig.suptitle(f"roughness response: {ds.attrs.get('rail_model')} rail, {ds.attrs.get('support')} support, "
                 f"{ds.attrs.get('wheel_model')} wheel, {passive} other wheel(s) on the rail", fontsize=9)
    path = Path(path)
    save_png(fig, path)
    return path
