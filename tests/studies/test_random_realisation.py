"""One realisation of a random track (``track.random.sample``) in the receptance, train-noise and pass-by
studies, and the random track as an uncertain input (``study.uncertainty.parameters.track.random.*``)."""

from __future__ import annotations

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError

LOADED = ["n_jobs=1", "frequency.num=80", "vehicle=single_75kN", "rail=ch5_timoshenko", "track.num_supports=80",
          "solver.far_field=free"]
RANDOM = ["track.random.spacing=[0.5,0.7]", "track.random.ballast_factor=[0.5,1.5]",
          "track.random.pad_factor=[0.8,1.2]"]
#: a Table 8.2 cell: soft pads, wheels above mid-span, track type IV (preload and passive wheels)
CELL = ["+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=IV", "n_jobs=1",
        "frequency.num=150"]


def _run(*overrides: str):
    return railfw.run_study(railfw.compose(list(overrides)))


def test_realisation_k_under_load_is_the_random_track_studys_sample_k():
    samples = _run(*LOADED, *RANDOM, "study=random_track", "study.samples=3", "study.decay_spans=10")
    for k in (0, 2):
        one = _run(*LOADED, *RANDOM, f"track.random.sample={k}", "study.tdr=false", "study.positions=[]",
                   "study.decay_spans=10")
        assert one.attrs["random_track_sample"] == k
        np.testing.assert_allclose(one["receptance"].values, samples["receptance"].values[k], rtol=1e-10)
        np.testing.assert_allclose(one["pad_stiffness"].values, samples["pad_stiffness"].values[k], rtol=1e-12)
        np.testing.assert_allclose(one["support_position"].values, samples["support_position"].values[k], atol=1e-12)
    assert not np.allclose(samples["receptance"].values[0], samples["receptance"].values[2], rtol=1e-3, atol=0)


def test_an_unloaded_realisation_on_the_periodic_far_field_is_the_random_track_studys_sample():
    common = ["n_jobs=1", "frequency.num=60", "rail=ch5_timoshenko", "track.num_supports=40", *RANDOM]
    samples = _run(*common, "study=random_track", "study.samples=2", "study.decay_spans=10")
    one = _run(*common, "track.random.sample=1", "study.tdr=false", "study.positions=[]", "study.decay_spans=10")
    np.testing.assert_allclose(one["receptance"].values, samples["receptance"].values[1], rtol=1e-10)


def test_a_loaded_random_track_on_the_periodic_far_field():
    """The far field's continuing supports carry the mean factors (the sample's layout is two supports shorter)."""
    common = [*LOADED[:-1], "solver.far_field=periodic", *RANDOM, "study.decay_spans=10"]
    samples = _run(*common, "study=random_track", "study.samples=2")
    one = _run(*common, "track.random.sample=1", "study.tdr=false", "study.positions=[]")
    np.testing.assert_allclose(one["receptance"].values, samples["receptance"].values[1], rtol=1e-10)
    assert np.all(np.isfinite(samples["receptance"].values))


@pytest.fixture(scope="module")
def cell():
    return _run(*CELL)


def test_a_zero_width_random_train_track_is_the_uniform_one(cell):
    zero = _run(*CELL, "track.random.spacing=[0.6,0.6]", "track.random.sample=0")
    np.testing.assert_allclose(zero["sound_power_level_a"].values, cell["sound_power_level_a"].values, atol=1e-9)


def test_a_random_train_track_solves_every_wheel_and_changes_the_levels(cell):
    one = _run(*CELL, "track.random.spacing=[0.5,0.7]", "track.random.ballast_factor=[0.5,1.5]",
               "track.random.sample=3")
    assert one.attrs["random_track_sample"] == 3
    assert one.attrs["cases_solved"] == 2 * cell.attrs["cases_solved"]  # no mirror image on an irregular track
    change = one["sound_power_level_a"].values - cell["sound_power_level_a"].values
    assert np.all(np.isfinite(change)) and 1e-3 < np.max(np.abs(change)) < 1.0  # irregular, not another track
    again = _run(*CELL, "track.random.spacing=[0.5,0.7]", "track.random.ballast_factor=[0.5,1.5]",
                 "track.random.sample=3")
    np.testing.assert_array_equal(again["sound_power_level_a"].values, one["sound_power_level_a"].values)


def test_a_pass_by_on_a_random_track():
    base = ["study=pass_by", "n_jobs=1", "study.points_per_band=4"]
    uniform = _run(*base)
    one = _run(*base, "track.random.spacing=[0.5,0.7]", "track.random.sample=1")
    change = one["pass_by_level_a"].item() - uniform["pass_by_level_a"].item()
    assert np.isfinite(change) and 1e-4 < abs(change) < 1.0


def test_the_random_track_as_an_uncertain_input_samples_its_realisations():
    spec = ("study.uncertainty={samples: 4, parameters: {track.random.spacing: [0.55, 0.65], "
            "track.random.pad_factor: [0.8, 1.2]}}")
    ds = _run(*CELL, spec)
    keys = list(ds["uncertain_parameter"].values)
    assert keys == ["track.random.sample"]
    np.testing.assert_array_equal(ds["uncertainty_value"].values[:, 0], np.arange(4))
    direct = _run(*CELL, "track.random.spacing=[0.55,0.65]", "track.random.pad_factor=[0.8,1.2]",
                  "track.random.sample=2")
    np.testing.assert_array_equal(ds["sound_power_level_a_samples"].values[2], direct["sound_power_level_a"].values)
    assert np.ptp(ds["sound_power_level_a_samples"].sel(component="rail").values) > 1e-3
    assert "random track" in ds.attrs["uncertainty_parameters"]


@pytest.mark.parametrize(("overrides", "key"), [
    (["study=train_noise", "track.random.spacing=[0.5,0.7]"], "track.random.spacing"),  # no realisation chosen
    (["study=preload", "track.random.spacing=[0.5,0.7]", "track.random.sample=0"], "track.random.sample"),
    (["track.random.spacing=[0.5,0.7]", "track.random.sample=-1"], "track.random.sample"),
    (["track.random.sample=0"], "track.random.spacing"),  # a realisation of nothing random
    (["study.uncertainty={samples: 3, parameters: {track.random.spacing: [0.7, 0.5]}}"],
     "study.uncertainty.parameters.track.random.spacing"),
    (["study.uncertainty={samples: 3, parameters: {track.random.method: table}}"],
     "study.uncertainty.parameters.track.random.method"),
])
def test_bad_random_realisations_are_refused_naming_the_key(overrides, key):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose(["n_jobs=1", "frequency.num=20", *overrides]))
    assert info.value.key == key
