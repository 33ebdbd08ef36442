"""The plugin's config group: rail/euler_bernoulli.yaml reaches railfw's Hydra search path through the
``railfw.config`` entry point, and composes and runs like the model switched on a Timoshenko preset."""

from __future__ import annotations

import numpy as np

import railfw
from railfw.config import location

FAST = ["frequency.num=6", "study.tdr=false", "track.num_supports=40", "n_jobs=1", "progress=false"]


def test_the_entry_point_names_the_packages_config_folder():
    location.refresh()
    [plugin] = [p for p in location.plugin_configs() if p.distribution == "railfw-euler-bernoulli"]
    assert plugin.package == "railfw_euler_bernoulli.conf"
    assert (plugin.folder / "rail" / "euler_bernoulli.yaml").is_file()


def test_the_preset_composes_and_runs_as_the_model_on_the_uic60_section():
    rail = railfw.compose(["rail=euler_bernoulli"]).rail
    assert rail.model == "euler_bernoulli" and "G" not in rail and "shear_coefficient" not in rail
    preset = railfw.run_study(railfw.compose(["rail=euler_bernoulli", *FAST]))
    switched = railfw.run_study(railfw.compose(["rail=uic60_timoshenko", "rail.model=euler_bernoulli", *FAST]))
    assert np.isfinite(preset["receptance"].values).all()
    np.testing.assert_array_equal(preset["receptance"].values, switched["receptance"].values)
