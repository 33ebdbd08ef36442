"""pass_by study: the level at a microphone per component, the CNOSSOS-EU transfer functions (identity,
export read back), the speed law, distance laws between line and point source, and the command line."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError
from railfw.kernels.weighting import REFERENCE_POWER
from railfw.studies.pass_by import PassByStudy, read_transfer_table, transfer_table_text

COARSE = ["study=pass_by", "n_jobs=1", "study.points_per_band=8"]


def _run(*overrides: str):
    return railfw.run_study(railfw.compose([*COARSE, *overrides]))


@pytest.fixture(scope="module")
def default():
    return _run()


def test_the_default_pass_by_has_every_result_variable(default):
    ds = default
    assert ds.attrs["study"] == "pass_by" and ds.attrs["receiver_distance"] == 7.5 and ds.attrs["receiver_height"] == 1.2
    assert ds["pass_by_level"].dims == ("band",) and ds["pass_by_level_a"].dims == ()
    assert {"rail", "sleeper", "wheel"} <= set(ds["component"].values)
    assert ds["component_pass_by_level_a"].dims == ("component",)
    assert "wheel" in ds["sound_power_level"]["component"].values
    for name in ("track_transfer_level", "vehicle_transfer_level", "total_roughness_level"):
        assert ds[name].dims == ("band",)
    for name, var in ds.data_vars.items():
        if var.dtype.kind in "fc":
            assert np.all(np.isfinite(var.values)), name
    # the total is the energy sum of rail, sleepers and wheels (per band and A-weighted)
    parts = ds["component_pass_by_level"].sel(component=["rail", "sleeper", "wheel"]).values
    np.testing.assert_allclose(10 * np.log10((10 ** (parts / 10)).sum(axis=0)), ds["pass_by_level"].values, atol=1e-9)
    levels = dict(zip(ds["component"].values, ds["component_pass_by_level_a"].values, strict=True))
    assert levels["rail"] > levels["wheel"] > levels["sleeper"]
    assert 85 < float(ds["pass_by_level_a"]) < 110  # cast-iron wheels, ISO 3095 rail limit, 100 km/h
    assert float(ds["transit_exposure_level"]) >= float(ds["pass_by_level_a"]) - 1e-9  # TEL: the whole pass


def test_the_cnossos_relation_holds_and_the_export_reads_back(default, tmp_path):
    ds = default
    power = ds["sound_power"].sel(component=["rail", "sleeper", "wheel"]).sum("component").values
    own = 10 * np.log10(2 * power / REFERENCE_POWER)  # both rails, one vehicle
    axles = int(ds.attrs["axles_per_vehicle"])
    assert axles == 4
    lw0 = ds["total_roughness_level"].values + ds["track_transfer_level"].values + 10 * np.log10(axles)
    lw0 = 10 * np.log10(10 ** (lw0 / 10) + 10 ** ((ds["total_roughness_level"].values
                                                   + ds["vehicle_transfer_level"].values + 10 * np.log10(axles)) / 10))
    assert np.max(np.abs(lw0 - own)) < 0.5  # the bound; by construction it is round-off
    np.testing.assert_allclose(ds["cnossos_power_level"].values, own, atol=1e-9)
    path = tmp_path / "cnossos_transfer.csv"
    text = PassByStudy().result_files(ds)["cnossos_transfer.csv"]
    assert text == transfer_table_text(ds) and text.startswith("# railfw pass_by: CNOSSOS-EU")
    path.write_text(text)
    table = read_transfer_table(str(path))
    np.testing.assert_allclose(table["frequency_hz"], ds["band_label"].values.astype(float))
    for column, name in (("track_transfer_level_db", "track_transfer_level"),
                         ("vehicle_transfer_level_db", "vehicle_transfer_level"),
                         ("total_roughness_level_db", "total_roughness_level")):
        np.testing.assert_allclose(table[column], ds[name].values, atol=5e-5)


@pytest.mark.parametrize(("brake", "low", "high"), [("cast_iron", 4.5, 6.5), ("disc", 6.0, 12.0)])
def test_the_speed_law_from_100_to_200_km_h(brake, low, high):
    """L_pAeq,Tp follows the power per metre (T_p cancels the 1/v of the exposure), so the rise is the
    roughness moving to longer wavelengths: 5.4 dB(A) for the cast-iron block-braked wheel, whose
    roughness peaks at 4-5 cm (docs/theory/propagation.md), 7.4 dB(A) for a disc-braked one."""
    slow, fast = (_run(f"study.speed={v}", f"study.roughness.wheel.brake={brake}") for v in (27.78, 55.56))
    rise = float(fast["pass_by_level_a"] - slow["pass_by_level_a"])
    assert low < rise < high, rise


def test_7_5_m_against_25_m_lies_between_the_line_and_point_source_laws(default):
    far = _run("study.receiver.distance=25", "study.receiver.height=1.2")
    drop = float(default["pass_by_level_a"] - far["pass_by_level_a"])
    assert 10 * np.log10(25 / 7.5) - 0.5 < drop < 20 * np.log10(25 / 7.5), drop
    preset = railfw.compose([*COARSE, "+experiment=pass_by/iso3095_25m"])
    assert preset.study.receiver.distance == 25.0 and preset.study.receiver.height == 3.5


@pytest.mark.parametrize(("override", "key"), [
    ("study.vehicles=0", "study.vehicles"),
    ("study.receiver.distance=0.1", "study.receiver.distance"),
    ("study.ground=grass", "study.ground"),
    ("study.directivity=omni", "study.directivity"),
    ("+study.radiation.wheel.radius=5", "study.radiation.wheel.radius"),
])
def test_bad_pass_by_values_are_refused_naming_the_key(override, key):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*COARSE, override]))
    assert info.value.key == key


def test_a_speed_sweep_on_the_command_line(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "MLFLOW_TRACKING_URI"}
    env["RAILFW_RUNS_DIR"] = str(tmp_path / "runs")
    proc = subprocess.run([sys.executable, "-m", "railfw", "-m", "study=pass_by", "study.speed=16.7,44.4",
                           "study.points_per_band=6", "n_jobs=1", "tracking.enabled=false"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (proc.stdout + proc.stderr).count("pass_by_level_a_dba = ") == 2
    assert len(list(Path(tmp_path / "runs").rglob("cnossos_transfer.csv"))) == 2
