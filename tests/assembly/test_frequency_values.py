"""``frequency.values`` / ``frequency.file``: exact frequencies instead of the grid, checked, used by every study
that reads the ``frequency`` node, refused by the studies with a grid of their own."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import railfw
from railfw.assembly.frequency import OWN_GRID_STUDIES, frequency_axis, given_frequencies
from railfw.errors import ConfigError

SMALL = ["n_jobs=1", "study.tdr=false", "track.num_supports=80"]


def test_grid_unchanged_without_values():
    node = {"start": 50.0, "stop": 1500.0, "num": 1451, "spacing": "linear", "values": None, "file": None}
    np.testing.assert_array_equal(frequency_axis(node), np.linspace(50.0, 1500.0, 1451))
    assert given_frequencies(node) is None


def test_values_replace_the_grid_and_match_it_at_shared_points():
    """The receptance at given frequencies equals the grid's at the same frequencies (same solve)."""
    points = [100.0, 137.5, 512.0, 1000.0]
    ds = railfw.run_study(railfw.compose([*SMALL, f"frequency.values=[{','.join(map(str, points))}]"]))
    np.testing.assert_array_equal(ds["frequency"].values, points)
    grid = railfw.run_study(railfw.compose([*SMALL, "frequency.start=100", "frequency.stop=1000",
                                            "frequency.num=1801"]))  # 0.5 Hz steps: every point above on it
    expected = grid["receptance"].sel(frequency=points).values
    np.testing.assert_allclose(ds["receptance"].values, expected, rtol=1e-10)
    assert 1e-10 < abs(expected[0]) < 1e-7  # a real ballasted-track receptance, m/N


def test_unsorted_and_repeated_values_are_sorted_with_one_warning(caplog):
    caplog.set_level(logging.WARNING, logger="railfw")
    f = frequency_axis({"values": [300.0, 100.0, 200.0, 100.0]})
    np.testing.assert_array_equal(f, [100.0, 200.0, 300.0])
    notes = [r.getMessage() for r in caplog.records if "frequency.values" in r.getMessage()]
    assert notes == ["frequency.values: 4 frequencies sorted into increasing order, 1 repeated one(s) dropped"]


@pytest.mark.parametrize(("values", "expected"), [
    ([100.0, -5.0], "entry 1 is -5: frequencies must be finite and > 0 Hz"),
    ([100.0, 0.0], "entry 1 is 0"),
    ([100.0, float("nan")], "entry 1 is nan"),
    ([100.0, float("inf")], "entry 1 is inf"),
    ([], "an empty list"),
    ([100.0, "x"], "entry 1 ('x') is not a number"),
    ([100.0, True], "entry 1 (True) is not a number"),
    ("100,200", "a list of frequencies in Hz"),
])
def test_bad_values_name_the_key(values, expected):
    with pytest.raises(ConfigError) as info:
        frequency_axis({"values": values})
    assert info.value.key == "frequency.values"
    assert expected in str(info.value)
    assert "\n" not in str(info.value)


def test_values_and_file_together_refused(tmp_path):
    with pytest.raises(ConfigError, match="frequency.values or frequency.file, not both"):
        frequency_axis({"values": [100.0], "file": str(tmp_path / "f.csv")})


def test_file_with_a_frequency_column(tmp_path):
    """A measured receptance file (frequency,real,imag) gives its frequencies; comments skipped."""
    path = tmp_path / "measured.csv"
    path.write_text("# measured\nfrequency,real,imag\n100,1e-9,0\n250.5,2e-9,0\n\n1000,3e-9,0\n")
    np.testing.assert_array_equal(frequency_axis({"file": str(path)}), [100.0, 250.5, 1000.0])
    other = tmp_path / "hz.csv"
    other.write_text("level_db,frequency_hz\n1,63\n2,125\n")
    np.testing.assert_array_equal(frequency_axis({"file": str(other)}), [63.0, 125.0])
    bare = tmp_path / "bare.csv"
    bare.write_text("63\n125\n250\n")
    np.testing.assert_array_equal(frequency_axis({"file": str(bare)}), [63.0, 125.0, 250.0])


@pytest.mark.parametrize(("text", "expected"), [
    ("", "is empty"),
    ("band,level\n100,1\n", "line 1: no column frequency or frequency_hz"),
    ("frequency,real\n100,1\nabc,2\n", "line 3: not a number in column 1"),
    ("frequency\n100\n-3\n", "frequency number 2 is -3"),
    ("frequency\n", "a header and no frequencies"),
])
def test_bad_file_names_the_key_and_the_line(tmp_path, text, expected):
    path = tmp_path / "f.csv"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        frequency_axis({"file": str(path)})
    assert info.value.key == "frequency.file"
    assert expected in str(info.value)


def test_missing_file_refused_before_computing(tmp_path):
    missing = tmp_path / "nope.csv"
    with pytest.raises(ConfigError, match=r"frequency\.file=.*no such file"):
        railfw.prepare(railfw.compose([*SMALL, f"frequency.file={missing}"]))


@pytest.mark.parametrize("overrides", [
    ["study=dispersion", "rail=uic60_timoshenko", "track=ch5_ballasted"],
    ["study=excitation_comparison", "study.tdr=false"],
    ["study=random_track", "study.samples=2", "track.random.spacing=[0.55,0.65]", "track.num_supports=40"],
    ["study=roughness_response"],
])
def test_every_frequency_study_computes_at_the_given_points(overrides):
    ds = railfw.run_study(railfw.compose(["n_jobs=1", "track.num_supports=80", *overrides,
                                          "frequency.values=[150.0,400.0,1200.0]"]))
    np.testing.assert_array_equal(ds["frequency"].values, [150.0, 400.0, 1200.0])


@pytest.mark.parametrize("study", sorted(OWN_GRID_STUDIES))
def test_studies_with_their_own_grid_refuse_values(study):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([f"study={study}", "frequency.values=[100.0,200.0]"]))
    assert info.value.key == "frequency.values"
    assert f"not read by study={study}" in str(info.value)
