"""The static beam takes the configured rail (issue 20, item 8).

The preload study checks the rail and support values like every other study (it builds them through
:func:`railfw.assembly.track.build_track`), and the static beam's bending stiffness is the rail's
(:meth:`vertical_bending_stiffness` of the rail model; ``track.preload.bending_stiffness`` sets it),
for the preload study and for the loaded track of the other studies alike.
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.assembly.preload import RAIL_BENDING_STIFFNESS, static_bending_stiffness
from railfw.assembly.track import build_rail
from railfw.errors import ConfigError
from railfw.kernels.static_beam import support_preloads
from railfw.studies.preload import layout

PRELOAD = ["study=preload", "vehicle=single_75kN", "n_jobs=1"]


def _prepare(*overrides):
    return railfw.prepare(railfw.compose([*PRELOAD, *overrides]))


def _run(*overrides):
    return railfw.run_study(railfw.compose([*PRELOAD, *overrides]))


def test_cli_refuses_a_bad_rail_value(tmp_path):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    env.pop("MLFLOW_TRACKING_URI", None)
    proc = subprocess.run([sys.executable, "-m", "railfw", *PRELOAD, "rail.E=abc"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 2, proc.stderr[-2000:]
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("railfw: error: rail.E="), proc.stderr[-2000:]


@pytest.mark.parametrize("override,key", [
    ("rail.E=abc", "rail.E"),
    ("track.pad.stiffness=-5", "track.pad.stiffness"),
    ("rail.density=nan", "rail.density"),
    ("rail.shear_coefficient=0.002", "rail.shear_coefficient"),
    ("rail.G=1.5e11", "rail.G"),  # Poisson's ratio below 0
    ("track.ballast.loss_factor=7", "track.ballast.loss_factor"),
    ("+track.preload.bending_stiffness=-1", "track.preload.bending_stiffness"),
])
def test_preload_study_checks_rail_and_support_values(override, key):
    with pytest.raises(ConfigError) as info:
        _prepare(override)
    assert info.value.key == key


def test_static_beam_takes_the_rails_bending_stiffness():
    base = _run()
    soft = _run("rail.E=1e11", "rail.G=3.85e10")
    E, second_moment = 2.1e11, 30.55e-6  # rail ch5_timoshenko
    assert base.attrs["bending_stiffness"] == pytest.approx(E * second_moment, rel=1e-15)
    assert soft.attrs["bending_stiffness"] == pytest.approx(1e11 * second_moment, rel=1e-15)
    # a softer rail deflects more under the wheel and spreads the load over fewer supports
    assert soft["deflection"].max() > base["deflection"].max() * 1.1
    assert soft["pad_preload"].max() > base["pad_preload"].max()
    # the beam of the kernel with that EI, exactly
    plan = _prepare().plan
    law = plan.settings.law(plan.ballast_classes[0])
    state = support_preloads(plan.wheels.positions, plan.wheels.loads, layout("sleeper", plan.count, plan.spacing),
                             law.foundation, plan.spacing, plan.settings.method, plan.settings.domain_length,
                             E * second_moment)
    np.testing.assert_array_equal(base["pad_preload"].values[0, 0], state.pad_preload)


def test_bending_stiffness_key_sets_the_static_beam():
    pinned = _run("+track.preload.bending_stiffness=6.4e6")
    assert pinned.attrs["bending_stiffness"] == 6.4e6
    plan = _prepare("+track.preload.bending_stiffness=6.4e6").plan
    law = plan.settings.law(plan.ballast_classes[0])
    state = support_preloads(plan.wheels.positions, plan.wheels.loads, layout("sleeper", plan.count, plan.spacing),
                             law.foundation, plan.spacing, plan.settings.method, plan.settings.domain_length)
    np.testing.assert_array_equal(pinned["pad_preload"].values[0, 0], state.pad_preload)  # the kernel default
    assert RAIL_BENDING_STIFFNESS == 6.4e6


def test_rail_models_state_their_vertical_bending_stiffness(caplog):
    cfg = railfw.compose([])
    assert build_rail(cfg.rail).vertical_bending_stiffness() == pytest.approx(2.1e11 * 30.55e-6, rel=1e-15)
    double = railfw.compose(["rail=uic60_double"]).rail
    ei = build_rail(double).vertical_bending_stiffness()
    assert ei == pytest.approx(2.1e11 * (30.40e-6 + 0.118e-6), rel=1e-15)  # head and foot bending together
    lateral = build_rail(railfw.compose(["rail=uic60_lateral", "track=ch3_lateral"]).rail)
    assert lateral.vertical_bending_stiffness() is None  # a lateral model: no vertical bending
    settings = railfw.prepare(railfw.compose(PRELOAD)).plan.settings
    with caplog.at_level(logging.WARNING):
        assert static_bending_stiffness(lateral, settings) == RAIL_BENDING_STIFFNESS
    assert "track.preload.bending_stiffness" in caplog.text and "multi_beam" in caplog.text

    class ThirdParty:  # a plugin rail without the method
        name = "plugin_rail"

    caplog.clear()
    with caplog.at_level(logging.WARNING):
        assert static_bending_stiffness(ThirdParty(), settings) == RAIL_BENDING_STIFFNESS
    assert "plugin_rail" in caplog.text

    class Broken:
        name = "broken"

        def vertical_bending_stiffness(self):
            return float("nan")

    with pytest.raises(ConfigError, match="vertical_bending_stiffness"):
        static_bending_stiffness(Broken(), settings)


def test_loaded_track_of_the_receptance_study_takes_the_rail():
    """The loaded track (vehicle.* with loads) of the other studies uses the same static beam."""
    common = ["vehicle=single_75kN", "vehicle.wheel.model=none", "frequency.num=5", "study.tdr=false", "n_jobs=1",
              "track.num_supports=80"]
    stiff = railfw.prepare(railfw.compose(common)).plan
    soft = railfw.prepare(railfw.compose([*common, "rail.E=1e11", "rail.G=3.85e10"])).plan
    pin = "+track.preload.bending_stiffness=6.4155e6"
    pinned = railfw.prepare(railfw.compose([*common, "rail.E=1e11", "rail.G=3.85e10", pin])).plan
    under = int(np.argmin(np.abs(stiff.problem.positions)))
    assert soft.preload.pad_preload[under] > stiff.preload.pad_preload[under] * 1.05
    np.testing.assert_allclose(pinned.preload.pad_preload, stiff.preload.pad_preload, rtol=1e-12)


def test_thesis_preload_presets_record_their_bending_stiffness():
    """The static beam of the thesis (ch. 4.3.2) has EI = 6.4e6 N m^2: the ch. 4 rail gives it exactly."""
    cfg = railfw.compose(["+experiment=thesis/fig4_11"])
    assert build_rail(cfg.rail).vertical_bending_stiffness() == pytest.approx(6.4e6, rel=1e-15)
    assert Path(railfw.__file__).parent.is_dir()
