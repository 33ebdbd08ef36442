"""One-third-octave bands on coarse grids: empty bands are dropped, thin ones flagged, the user warned."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import railfw
from railfw.kernels.bands import MIN_BAND_POINTS, band_counts, third_octave_bands
from railfw.studies.receptance import ReceptanceStudy

COARSE = ["n_jobs=1", "track.num_supports=160", "frequency.start=50", "frequency.stop=1500"]


def test_band_counts_use_half_open_bands():
    centre, lower, upper = third_octave_bands(100, 125)
    f = np.array([lower[0], centre[0], 0.999999 * upper[0], upper[0], centre[1], upper[1]])
    np.testing.assert_array_equal(band_counts(f, lower, upper), [3, 1])  # upper edges excluded
    np.testing.assert_array_equal(band_counts([10.0], lower, upper), [0, 0])


def test_two_frequencies_give_only_bands_with_data_and_a_warning(caplog):
    cfg = railfw.compose([*COARSE, "frequency.num=2"])
    with caplog.at_level(logging.WARNING, logger="railfw.studies.receptance"):
        ds = railfw.run_study(cfg)
    # 50 Hz lies in the 50 Hz band; 1500 Hz in the 1600 Hz band, which is outside the range: 14 of 15 empty
    assert ds["band_label"].values.tolist() == ["50"]
    assert np.isfinite(ds["tdr"].values).all()
    assert ds["tdr_points"].values.tolist() == [1] and ds["tdr_points"].attrs["units"] == "1"
    (record,) = [r for r in caplog.records if "tdr:" in r.getMessage()]
    message = record.getMessage()
    assert "\n" not in message and "14 of 15 bands" in message and "frequency.num" in message
    metrics = ReceptanceStudy().summary(ds)
    assert all(np.isfinite(v) for v in metrics.values())
    assert "first_peak_frequency" not in metrics  # two points hold no peak: omitted, not NaN
    assert set(metrics) >= {"max_receptance_db", "mean_decay_rate", "tdr_50Hz"}


def test_fine_grid_keeps_every_band_without_warning(caplog):
    cfg = railfw.compose([*COARSE, "frequency.num=1451"])
    with caplog.at_level(logging.WARNING, logger="railfw.studies.receptance"):
        ds = railfw.run_study(cfg)
    assert not [r for r in caplog.records if "tdr:" in r.getMessage()]
    assert ds.sizes["band"] == 15 and (ds["tdr_points"].values >= MIN_BAND_POINTS).all()
    metrics = ReceptanceStudy().summary(ds)
    assert metrics["first_peak_frequency"] == pytest.approx(132.0, abs=1.5)
    assert sum(name.startswith("tdr_") for name in metrics) == 15


def test_summary_omits_non_finite_metrics():
    ds = railfw.run_study(railfw.compose([*COARSE, "frequency.num=40"]))
    ds["decay_rate"][:] = np.nan
    metrics = ReceptanceStudy().summary(ds)
    assert "mean_decay_rate" not in metrics and "max_decay_rate_frequency" not in metrics
    assert all(np.isfinite(v) for v in metrics.values())
