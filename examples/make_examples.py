"""Write the example input files of this folder (examples/README.md) from railfw's own models.

    python examples/make_examples.py [--folder DIR] [--seed 0]

- ``survey.csv``: a surveyed layout of 40 supports around the excitation point (mid-span), nominal
  spacing 0.6 m with 2 cm (sd) of scatter, per-support pad stiffness (68.8 MN/m x lognormal, sd 15 %),
  sleeper mass (150 kg, sd 3 kg) and ballast stiffness (151 MN/m x uniform 0.7-1.3): the chapter 5
  track as built (``track.layout=file``).
- ``wheel_modes.csv``: the simple wheel of eq. 6.9 (600 kg, K_M = 4.39e9 N/m) as modes for the modal
  wheel: the rigid-body mode (0 Hz, 600 kg) and a residual mode at 10 kHz whose stiffness m omega^2 is
  K_M (1.11 kg, loss factor 0.01); below 1.5 kHz it is the simple wheel within 3 %.
- ``pad_table.csv``: the static load-stiffness table of the medium pad (conf/track/preload/medium_pad.yaml),
  preload N and static stiffness N/m (``track.preload.pad_table_file``).
- ``rail_roughness.csv``: a "measured" rail roughness, CNOSSOS-EU condition M (average network) with
  1 dB (sd) of measurement scatter, one-third-octave wavelengths 0.4 m - 3.15 mm (tabulated roughness).
- ``rail_radiation.csv``: the rail's radiation per metre for 1 m/s rms from the cylinder model (radius
  0.08 m), one-third-octave centres 50-5000 Hz, dB re 1e-12 W (tabulated radiation).

The measured receptances and TDR for the calibration guide are docs/examples/calibration/ (its own
make_data.py); they are not repeated here.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
#: the simple wheel of the vehicle presets (eq. 6.9) and the residual mode standing in for its spring
WHEEL_MASS, MODAL_STIFFNESS, RESIDUAL_FREQUENCY, RESIDUAL_LOSS = 600.0, 4.39e9, 10_000.0, 0.01
#: sd of the "measured" roughness levels about the CNOSSOS-EU M spectrum, dB
ROUGHNESS_SCATTER_DB = 1.0


def survey(rng: np.random.Generator) -> str:
    n = np.arange(-20, 20)
    position = (n + 0.5) * 0.6 + rng.normal(0.0, 0.02, n.size)
    pad = 68.8e6 * rng.lognormal(0.0, 0.15, n.size)
    mass = 150.0 + rng.normal(0.0, 3.0, n.size)
    ballast = 151e6 * rng.uniform(0.7, 1.3, n.size)
    lines = ["# surveyed layout (examples/make_examples.py): m from the excitation point, N/m, kg, N/m per support",
             "position,pad_stiffness,sleeper_mass,ballast_stiffness"]
    lines += [f"{z:.4f},{k:.4g},{m:.1f},{b:.4g}" for z, k, m, b in zip(position, pad, mass, ballast, strict=True)]
    return "\n".join(lines) + "\n"


def wheel_modes() -> str:
    residual_mass = MODAL_STIFFNESS / (2 * np.pi * RESIDUAL_FREQUENCY) ** 2
    return ("# the simple wheel (600 kg, K_M = 4.39e9 N/m) as modes: rigid body + residual "
            "(examples/make_examples.py)\n"
            "frequency,modal_mass,damping\n"
            f"0,{WHEEL_MASS:g},0\n{RESIDUAL_FREQUENCY:g},{residual_mass:.6g},{RESIDUAL_LOSS:g}\n")


def pad_table() -> str:
    from omegaconf import OmegaConf

    node = OmegaConf.load(HERE.parent / "conf" / "track" / "preload" / "medium_pad.yaml")
    loads, stiffness = node.preload.pad_table.loads, node.preload.pad_table.static_stiffness
    lines = ["# medium pad of conf/track/preload/medium_pad.yaml: static preload N, static stiffness N/m",
             "preload_n,static_stiffness_n_per_m"]
    lines += [f"{float(p):g},{float(k):.6g}" for p, k in zip(loads, stiffness, strict=True)]
    return "\n".join(lines) + "\n"


def nominal_wavelengths() -> np.ndarray:
    """One-third-octave wavelengths 0.4 m ... 3.15 mm (nominal series 40, 31.5, ..., 0.315 cm)."""
    series = [40, 31.5, 25, 20, 16, 12.5, 10, 8, 6.3, 5, 4, 3.15, 2.5, 2, 1.6, 1.25, 1, 0.8, 0.63, 0.5, 0.4, 0.315]
    return np.array(series) / 100.0


def rail_roughness(rng: np.random.Generator) -> str:
    from railfw.interfaces import RoughnessModel
    from railfw.registry import build_plugin

    model = build_plugin("roughness", {"model": "cnossos_rail", "condition": "M"}, "roughness", RoughnessModel)
    wavelength = np.sort(nominal_wavelengths())  # shortest first
    level = model.spectrum(wavelength) + rng.normal(0.0, ROUGHNESS_SCATTER_DB, wavelength.size)
    lines = ["# rail roughness, CNOSSOS-EU M + 1 dB scatter (examples/make_examples.py): m, dB re 1 um",
             "wavelength_m,level_db"]
    lines += [f"{lam:.5g},{lv:.2f}" for lam, lv in zip(wavelength, level, strict=True)]
    return "\n".join(lines) + "\n"


def rail_radiation() -> str:
    from railfw.interfaces import RadiationModel
    from railfw.kernels.bands import third_octave_bands
    from railfw.kernels.weighting import REFERENCE_POWER
    from railfw.registry import build_plugin

    model = build_plugin("radiation", {"model": "cylinder"}, "radiation", RadiationModel)
    centre, _, _ = third_octave_bands(50.0, 5000.0)
    level = 10 * np.log10(model.sound_power_per_velocity(centre) / REFERENCE_POWER)
    lines = ["# rail radiation per metre for 1 m/s rms, cylinder model r = 0.08 m (examples/make_examples.py): "
             "Hz, dB re 1e-12 W", "frequency_hz,level_db"]
    lines += [f"{f:.6g},{lv:.3f}" for f, lv in zip(centre, level, strict=True)]
    return "\n".join(lines) + "\n"


def write(folder: Path = HERE, seed: int = 0) -> dict[str, Path]:
    """Every example file in ``folder``: name -> path."""
    rng = np.random.default_rng(seed)
    texts = {"survey.csv": survey(rng), "wheel_modes.csv": wheel_modes(), "pad_table.csv": pad_table(),
             "rail_roughness.csv": rail_roughness(rng), "rail_radiation.csv": rail_radiation()}
    folder.mkdir(parents=True, exist_ok=True)
    files = {}
    for name, text in texts.items():
        files[name] = folder / name
        files[name].write_text(text, encoding="utf-8")
    return files


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--folder", type=Path, default=HERE)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    for path in write(args.folder, args.seed).values():
        print(path)
