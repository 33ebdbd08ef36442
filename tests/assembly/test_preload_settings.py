"""track.preload.* ballast constants and weights from config, the registered preloaded law, and the
WARNING when a loaded track's track.pad/ballast.stiffness go unused (docs/theory/preload.md)."""

from __future__ import annotations

import logging

import numpy as np
import pytest

import railfw
from railfw import registry
from railfw.assembly.preload import preload_settings
from railfw.errors import ConfigError
from railfw.kernels.preload_laws import ballast_dynamic, ballast_static
from railfw.models.supports.preloaded import PreloadedPadSleeperBallast

LOADED = ["vehicle=single_75kN", "vehicle.wheel.model=none", "frequency.num=12", "study.tdr=false",
          "track.num_supports=60", "n_jobs=1"]


def test_the_ballast_class_constant_given_explicitly_gives_the_class():
    medium = preload_settings({"preload": {"ballast": "medium"}}).law()
    explicit = preload_settings({"preload": {"ballast": "stiff",
                                             "ballast_static_coefficient": ballast_static("medium").coefficient}}).law()
    loads = np.linspace(1e3, 80e3, 9)
    assert np.allclose(explicit.foundation.ballast.stiffness(loads), medium.foundation.ballast.stiffness(loads),
                       rtol=1e-14)


def test_dynamic_coefficient_and_weights_set_the_unloaded_support():
    base = preload_settings({}).law()
    kp0, kb0 = base.unloaded_stiffnesses()
    doubled = preload_settings({"preload": {"ballast_dynamic_coefficient": 2 * ballast_dynamic().coefficient}}).law()
    assert doubled.unloaded_stiffnesses()[1] == pytest.approx(2 * kb0, rel=1e-12)
    assert doubled.unloaded_stiffnesses()[0] == pytest.approx(kp0, rel=1e-12)
    # the ballast carries rail + sleeper weight only when unloaded: k_b = a (W_r + W_s)^(1/3)
    heavier = preload_settings({"preload": {"sleeper_weight": 3000.0}}).law()
    expected = ballast_dynamic().stiffness(360.0 + 3000.0)
    assert heavier.unloaded_stiffnesses()[1] == pytest.approx(float(expected), rel=1e-12)
    no_clip = preload_settings({"preload": {"clip_load": 0.0}}).law()
    assert no_clip.unloaded_stiffnesses()[0] < kp0  # the pad table is stiffer at the 20 kN clip load


@pytest.mark.parametrize(("key", "value"), [
    ("ballast_static_coefficient", -1.0), ("ballast_dynamic_coefficient", 0.0), ("clip_load", -5.0),
    ("rail_weight", float("nan")), ("sleeper_weight", "heavy"),
])
def test_bad_constants_name_their_key(key, value):
    with pytest.raises(ConfigError, match=rf"track\.preload\.{key}"):
        preload_settings({"preload": {key: value}})


def test_the_preloaded_law_is_a_registered_support_plugin_equal_to_the_linear_one_unloaded():
    assert registry.load("supports", "preloaded_pad_sleeper_ballast") is PreloadedPadSleeperBallast
    base = railfw.run_study(railfw.compose(["frequency.num=20", "study.tdr=false", "n_jobs=1"]))
    law = railfw.run_study(railfw.compose(["frequency.num=20", "study.tdr=false", "n_jobs=1",
                                           "track.law=preloaded_pad_sleeper_ballast"]))
    assert np.allclose(law["receptance"].values, base["receptance"].values, rtol=1e-12, atol=0)


def test_unused_pad_stiffness_on_a_loaded_track_is_a_warning(caplog):
    with caplog.at_level(logging.WARNING, logger="railfw.assembly.preload"):
        railfw.run_study(railfw.compose([*LOADED, "track.pad.stiffness=344e6"]))
    assert any("track.pad.stiffness" in r.getMessage() and "not used" in r.getMessage() for r in caplog.records)
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="railfw.assembly.preload"):
        railfw.run_study(railfw.compose(LOADED))
    assert not any("not used" in r.getMessage() for r in caplog.records)


def test_a_loaded_receptance_run_logs_the_preload_under_the_wheel():
    cfg = railfw.compose(LOADED)
    ds = railfw.run_study(cfg)
    from railfw.registry import load

    metrics = load("studies", "receptance")().summary(ds)
    assert metrics["pad_preload_under_wheel"] == pytest.approx(float(ds["pad_preload"].max()), rel=1e-12)
    assert 30e3 < metrics["pad_preload_under_wheel"] < 75e3  # a 75 kN wheel spreads over a few supports
    assert metrics["pad_stiffness_under_wheel"] > 2 * float(ds["pad_stiffness"].min())


def test_a_lateral_rail_takes_the_relative_stiffening_of_the_vertical_laws():
    overrides = ["rail=uic60_lateral", "track=ch3_lateral", "frequency.num=8", "frequency.stop=1000",
                 "study.tdr=false", "n_jobs=1", "track.num_supports=60"]
    unloaded = railfw.compose(overrides)
    pad0 = float(unloaded.track.pad.stiffness)
    ds = railfw.run_study(railfw.compose([*overrides, "vehicle=single_75kN", "vehicle.wheel.model=none"]))
    law = PreloadedPadSleeperBallast()
    kp0 = law.unloaded_stiffnesses()[0]
    top = int(np.argmax(ds["pad_preload"].values))
    expected = pad0 * float(law.pad.dynamic_stiffness(ds["pad_preload"].values[top])) / kp0
    assert float(ds["pad_stiffness"].values[top]) == pytest.approx(expected, rel=1e-10)
    far = int(np.argmax(np.abs(ds["support_position"].values)))
    assert float(ds["pad_stiffness"].values[far]) == pytest.approx(pad0, rel=1e-3)  # unloaded: the lateral value
