"""The ``vehicle`` config group: presets, key declaration, validation of wheel positions and loads."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf

from railfw.api import compose
from railfw.assembly.vehicle import Wheels, check_on_track, wheels
from railfw.config import validation
from railfw.errors import ConfigError


def _plain(*overrides):
    return OmegaConf.to_container(compose(list(overrides)), resolve=True)


def test_default_is_no_vehicle():
    cfg = _plain()
    assert cfg["vehicle"]["wheel_positions"] == [] and cfg["vehicle"]["wheel_loads"] == []
    assert cfg["vehicle"]["wheel"]["model"] == "simple"  # applies once wheel positions are given
    assert not wheels(cfg).loaded
    assert not wheels({}).loaded  # a config without the node is unloaded too


def test_presets():
    single = wheels(_plain("vehicle=single_75kN"))
    assert single.positions.tolist() == [0.0] and single.loads.tolist() == [75e3]
    wagon = wheels(_plain("vehicle=wagon"))
    np.testing.assert_allclose(np.diff(wagon.positions), [1.8, 3.6, 1.8])  # wheelbase, bogie gap
    np.testing.assert_allclose(wagon.loads, 75e3)


def test_vehicle_keys_are_declared():
    validation.validate_keys(_plain("vehicle=wagon"))
    cfg = _plain()
    cfg["vehicle"]["wheel_load"] = [1.0]
    with pytest.raises(ConfigError, match=r"vehicle.wheel_load=.*did you mean vehicle.wheel_loads"):
        validation.validate_keys(cfg)


@pytest.mark.parametrize(("node", "key", "match"), [
    ({"wheel_positions": [0.0, 1.8], "wheel_loads": [1e4]}, "vehicle.wheel_loads", "one per"),
    ({"wheel_positions": [0.0], "wheel_loads": [0.0]}, "vehicle.wheel_loads", "> 0"),
    ({"wheel_positions": [0.0], "wheel_loads": [-75e3]}, "vehicle.wheel_loads", "> 0"),
    ({"wheel_positions": [0.0], "wheel_loads": [75.0]}, "vehicle.wheel_loads", "plausible"),  # kN for N
    ({"wheel_positions": [0.0, 0.0], "wheel_loads": [1e4, 1e4]}, "vehicle.wheel_positions", "distinct"),
    ({"wheel_positions": [float("nan")], "wheel_loads": [1e4]}, "vehicle.wheel_positions", "finite"),
    ({"wheel_positions": 0.0, "wheel_loads": [1e4]}, "vehicle.wheel_positions", "list"),
    ({"wheel_positions": [True], "wheel_loads": [1e4]}, "vehicle.wheel_positions", "numbers"),
])
def test_bad_wheels_name_the_key(node, key, match):
    with pytest.raises(ConfigError, match=match) as err:
        wheels({"vehicle": node})
    assert err.value.key == key


def test_wheels_off_the_track_are_refused():
    supports = np.arange(-5, 6) * 0.6
    check_on_track(Wheels(np.array([3.2]), np.array([75e3])), supports, 0.6)
    with pytest.raises(ConfigError, match="on the modelled track") as err:
        check_on_track(Wheels(np.array([3.4]), np.array([75e3])), supports, 0.6)
    assert err.value.key == "vehicle.wheel_positions"
