"""railfw: railway track vibration and rolling noise as a plugin framework.

Public API (README, "Python API")::

    cfg = railfw.compose(["+experiment=thesis/ch6_discrete", "study.excitation=sleeper"])
    ds = railfw.run_study(cfg)          # xarray.Dataset, no tracking side effects
"""

from __future__ import annotations

from railfw.api import CONFIG_DIR, compose, run_study
from railfw.results import open_result

__version__ = "0.1.0"

__all__ = ["compose", "run_study", "open_result", "CONFIG_DIR", "__version__"]
