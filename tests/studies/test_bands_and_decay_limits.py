"""Coarse grids and far decay positions (issue 20, items 9 and 10).

Item 9: a band holding no frequency of the grid is dropped by every study that reports bands (one
helper, :func:`railfw.kernels.bands.occupied_bands`), so band powers and the A-weighted totals stay
finite. Item 10: a decay position the numbers cannot resolve is refused with one line naming
``study.decay_spans`` -- farther than :data:`railfw.studies.receptance.MAX_DECAY_DISTANCE` before any
computation, or where the response underflows double precision after the solve.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError
from railfw.kernels.bands import band_counts, occupied_bands, third_octave_bands

NOISE = ["study=train_noise", "solver.far_field=free", "frequency.start=40", "frequency.stop=6000",
         "frequency.num=200", "n_jobs=1"]


def test_occupied_bands_drops_empty_bands():
    centre, lower, upper = third_octave_bands(50, 200)
    f = np.array([50.0, 51.0, 100.0, 160.0, 161.0, 162.0])
    kept, low, high, counts = occupied_bands(f, centre, lower, upper)
    assert [round(c) for c in kept] == [50, 100, 158]
    np.testing.assert_array_equal(counts, [2, 1, 3])
    np.testing.assert_array_equal(counts, band_counts(f, low, high))
    assert np.all(np.isin(low, lower)) and np.all(np.isin(high, upper))


def test_train_noise_drops_empty_bands_and_keeps_totals_finite(caplog):
    with caplog.at_level(logging.WARNING):
        ds = railfw.run_study(railfw.compose(NOISE))
    frequency = ds["frequency"].values
    _, lower, upper = third_octave_bands(50, 5000)
    assert ds.sizes["band"] < lower.size  # some of the 21 bands of study.bands hold no frequency of the grid
    exact = ds["band"].values
    counts = band_counts(frequency, exact * 10 ** (-1 / 20), exact * 10 ** (1 / 20))
    assert np.all(counts >= 1)
    power = ds["sound_power"].sel(component=["rail_head", "rail", "sleeper"]).values
    assert np.all(np.isfinite(power)) and np.all(power > 0)
    levels = ds["sound_power_level_a"].sel(component=["rail_head", "rail", "sleeper"]).values
    assert np.all(np.isfinite(levels)), levels
    assert not np.isnan(ds["sound_power_level"].values).any()
    message = " ".join(r.getMessage() for r in caplog.records if "train_noise" in r.getMessage())
    assert "hold no frequency (dropped)" in message and "frequency.num" in message


def test_train_noise_refuses_a_grid_without_any_band():
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*NOISE[:2], "frequency.start=40", "frequency.stop=6000", "frequency.num=2",
                                       "study.bands=[200,1000]"]))
    assert info.value.key == "frequency.num"


def test_random_track_bands_hold_frequencies():
    ds = railfw.run_study(railfw.compose(["study=random_track", "n_jobs=1", "progress=false", "track.num_supports=80",
                                          "frequency.num=4", "study.samples=2", "study.vibration=true",
                                          "track.random.ballast_factor=[0.5,1.5]"]))
    exact = ds["band"].values
    counts = band_counts(ds["frequency"].values, exact * 10 ** (-1 / 20), exact * 10 ** (1 / 20))
    assert np.all(counts >= 1)
    for name in ("receptance_band_level", "uniform_receptance_band_level", "rail_vibration_band_level"):
        assert np.all(np.isfinite(ds[name].values)), name


# --- item 10: decay positions ----------------------------------------------------------------------


def _cli(args, tmp_path):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    env.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.run([sys.executable, "-m", "railfw", *args], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=300, check=False)


def test_cli_refuses_a_decay_position_below_double_precision(tmp_path):
    """1000 spans (600 m): the response at 50 Hz underflows; refused, not a decay rate of inf."""
    proc = _cli(["study.decay_spans=1000", "frequency.num=3", "study.tdr=false", "n_jobs=1", "tracking.enabled=false"],
                tmp_path)
    assert proc.returncode == 2, proc.stderr[-2000:]
    lines = [ln for ln in proc.stderr.strip().splitlines() if "railfw: error" in ln]
    assert len(lines) == 1 and lines[0].startswith("railfw: error: study.decay_spans=1000"), proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize("study", ["receptance", "excitation_comparison", "random_track"])
def test_decay_position_beyond_the_limit_is_refused_before_computing(study):
    extra = ["track.random.ballast_factor=[0.5,1.5]"] if study == "random_track" else []
    cfg = railfw.compose([f"study={study}", "study.decay_spans=9447", "frequency.num=3", "n_jobs=1", *extra])
    with pytest.raises(ConfigError) as info:
        railfw.prepare(cfg)
    assert info.value.key == "study.decay_spans"
    assert "1000 m" in info.value.expected


def test_underflow_after_the_solve_names_decay_spans():
    with pytest.raises(ConfigError) as info:
        railfw.run_study(railfw.compose(["study.decay_spans=1000", "frequency.num=3", "study.tdr=false",
                                         "n_jobs=1"]))
    assert info.value.key == "study.decay_spans" and info.value.value == 1000
    assert "50" in info.value.expected  # the frequencies concerned


def test_far_but_resolvable_decay_positions_still_compute():
    ds = railfw.run_study(railfw.compose(["study.decay_spans=300", "frequency.num=3", "study.tdr=false", "n_jobs=1"]))
    assert np.all(np.isfinite(ds["decay_rate"].values))
    assert ds["decay_rate"].values[0] == pytest.approx(10.69, abs=0.05)  # converged far-field rate at 50 Hz


def test_random_track_underflow_names_decay_spans():
    cfg = railfw.compose(["study=random_track", "n_jobs=1", "progress=false", "track.num_supports=80",
                          "frequency.num=3", "study.samples=2", "study.decay_spans=1000",
                          "track.random.ballast_factor=[0.5,1.5]"])
    with pytest.raises(ConfigError) as info:
        railfw.run_study(cfg)
    assert info.value.key == "study.decay_spans"


def test_a_rail_without_a_foot_has_no_foot_component_and_finite_levels():
    """Issue 20 (the fuzzer's finding): a single-beam rail's zero foot power gave a -inf dB level."""
    ds = railfw.run_study(railfw.compose(["study=train_noise", "solver.far_field=free", "study.bands=[100,1000]",
                                          "frequency.num=10", "track.num_supports=105", "n_jobs=1",
                                          "progress=false"]))
    assert list(ds["component"].values) == ["rail_head", "rail", "sleeper"]
    assert np.all(np.isfinite(ds["sound_power_level"].values))
    assert np.all(np.isfinite(ds["sound_power_level_a"].values))
    np.testing.assert_array_equal(ds["sound_power"].sel(component="rail_head").values,
                                  ds["sound_power"].sel(component="rail").values)
