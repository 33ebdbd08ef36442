"""One result variable of several runs in one figure, on their frequency (or band) axis.

A complex variable is drawn as its magnitude; the y axis is logarithmic for a complex variable, a
decay rate (``dB/m``, as the study plots draw it) and a positive variable spanning more than two
decades that is no level (``dB``) or angle; the x axis is logarithmic for frequencies and bands.
A further dimension gives one curve per entry, unless ``select`` picks one (the nearest value).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Line", "Overlay", "overlay", "x_dimension"]

#: x dimensions in order of preference
_X_DIMS = ("frequency", "band")


@dataclass(frozen=True)
class Line:
    """One drawn curve: its legend ``label``, ``x`` (Hz) and ``y`` (the plotted values, in ``units``)."""

    label: str
    x: np.ndarray
    y: np.ndarray


@dataclass
class Overlay:
    """The figure of :func:`overlay`, its curves, and the PNG written (None if no path was given)."""

    figure: Any
    lines: list[Line] = field(default_factory=list)
    path: Path | None = None
    log_y: bool = False


def x_dimension(da: Any) -> str:
    """The axis a variable is drawn over: ``frequency``, else ``band``, else its last dimension."""
    return next((d for d in _X_DIMS if d in da.dims), da.dims[-1] if da.dims else "")


def _log_y(values: np.ndarray, units: str, complex_: bool) -> bool:
    if complex_ or units == "dB/m":
        return True
    finite = values[np.isfinite(values)]
    if units.startswith("dB") or units == "deg" or finite.size == 0 or finite.min() <= 0:
        return False
    return bool(finite.max() / finite.min() > 100.0)


def _curves(da: Any, label: str, select: Mapping[str, Any]) -> list[tuple[str, np.ndarray, np.ndarray]]:
    axis = x_dimension(da)
    picks = {k: v for k, v in select.items() if k in da.dims and k != axis}
    if picks:
        da = da.sel(picks, method="nearest") if all(np.issubdtype(np.asarray(da[k].values).dtype, np.number)
                                                    for k in picks) else da.sel(picks)
    others = [d for d in da.dims if d != axis]
    x = np.asarray(da[axis].values, dtype=float)
    if not others:
        return [(label, x, np.asarray(da.values))]
    stacked = da.stack(_entry=others).transpose("_entry", axis)
    out = []
    for i in range(stacked.sizes["_entry"]):
        entry = stacked.isel(_entry=i)
        parts = [f"{d}={entry[d].values.item()}" for d in others]
        out.append((f"{label}, {', '.join(parts)}", x, np.asarray(entry.values)))
    return out


def overlay(datasets: Sequence[Any], variable: str, labels: Sequence[str], path: str | Path | None = None,
            title: str | None = None, select: Mapping[str, Any] | None = None) -> Overlay:
    """Draw ``variable`` of each Dataset in ``datasets`` (legend ``labels``) in one axes; write the
    PNG ``path`` if given. Raises KeyError naming the variable and the dataset lacking it."""
    from railfw.results.plots.common import new_figure, save_png

    if len(labels) != len(datasets):
        raise ValueError(f"{len(labels)} labels for {len(datasets)} datasets")
    curves, units, complex_ = [], "", False
    for ds, label in zip(datasets, labels, strict=True):
        if variable not in ds.data_vars:
            raise KeyError(f"{variable!r} is not in the result of {label} (it holds {', '.join(ds.data_vars)})")
        da = ds[variable]
        units = str(da.attrs.get("units", units))
        complex_ = complex_ or np.iscomplexobj(da.values)
        curves += _curves(da, label, select or {})
    lines = [Line(label, x, np.abs(y) if np.iscomplexobj(y) else y.astype(float)) for label, x, y in curves]
    log_y = _log_y(np.concatenate([line.y for line in lines]) if lines else np.array([]), units, complex_)
    fig, axes = new_figure(1, row_height=4.2)
    ax = axes[0]
    for line in lines:
        ax.plot(line.x, line.y, lw=0.9, label=line.label)
    first = datasets[0][variable] if datasets else None
    axis = x_dimension(first) if first is not None else "frequency"
    if axis in _X_DIMS:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    long_name = str(datasets[0][variable].attrs.get("long_name", variable)) if datasets else variable
    magnitude = "|" + long_name + "|" if complex_ else long_name
    ax.set_ylabel(f"{magnitude} ({units})" if units and units != "1" else magnitude)
    ax.set_xlabel("frequency (Hz)" if axis in _X_DIMS else axis)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2 if len(lines) > 6 else 1)
    fig.suptitle(title or f"{variable}: {len(datasets)} runs", fontsize=9)
    written = None
    if path is not None:
        written = Path(path)
        save_png(fig, written)
    return Overlay(fig, lines, written, log_y)
