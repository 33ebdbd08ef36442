"""The Python API in a few lines (README.md, "Python API"); runs as written, in about 3 s.

    python examples/api_quickstart.py
"""

import tempfile
from pathlib import Path

import railfw
from railfw.results.netcdf import save_result

cfg = railfw.compose(["+experiment=thesis/ch6_discrete", "study.excitation=sleeper"])
prepared = railfw.prepare(cfg)       # validated once, the study's plan assembled; nothing computed
ds = railfw.run_study(prepared)      # xarray.Dataset; no MLflow, no files (run_study(cfg) does both steps)
alpha = ds["receptance"]             # complex, m/N, dims (frequency,)
print(f"point receptance at 1000 Hz: {abs(complex(alpha.sel(frequency=1000.0))):.3e} m/N")

stiffer = prepared.with_values({"track.pad.stiffness": 2e8}).run()   # no new composing or validating
print(f"with 200 MN/m pads: {abs(complex(stiffer['receptance'].sel(frequency=1000.0))):.3e} m/N")

with tempfile.TemporaryDirectory() as folder:
    path = save_result(ds, Path(folder) / "result.nc")   # as the command line writes runs/<date>/<time>/result.nc
    again = railfw.open_result(path)                     # verify=True (default): checksums checked
    print(f"reopened: {again['receptance'].sizes['frequency']} frequencies, config_hash {again.attrs['config_hash']}")
