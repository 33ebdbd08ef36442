"""railfw: railway track vibration and rolling noise as a plugin framework.

Public API (README, "Python API")::

    cfg = railfw.compose(["+experiment=thesis/ch6_discrete", "study.excitation=sleeper"])
    prepared = railfw.prepare(cfg)      # validated, plan assembled, nothing computed
    ds = railfw.run_study(prepared)     # xarray.Dataset, no tracking side effects

The names are imported on first use, so that importing a submodule (e.g. in a worker process
that only solves a track) does not pull in xarray, Hydra or matplotlib.
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

__all__ = ["compose", "prepare", "run_study", "open_result", "PreparedStudy", "CONFIG_DIR", "__version__"]

_LAZY = {
    "compose": "railfw.api", "prepare": "railfw.api", "run_study": "railfw.api", "PreparedStudy": "railfw.api",
    "CONFIG_DIR": "railfw.api", "open_result": "railfw.results.netcdf",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'railfw' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
