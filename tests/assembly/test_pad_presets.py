"""Soft, medium and stiff pad presets (conf/track/preload/*_pad.yaml): the numbers the thesis text gives."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

import railfw
from railfw.kernels.preload_laws import TABLE_4_1_LOADS, TABLE_4_1_STATIC_STIFFNESS, PreloadPad

PRESETS = Path(__file__).resolve().parents[2] / "conf" / "track" / "preload"
UNLOADED_PRELOAD = 20.36e3  # N: clip 20 kN + rail weight 0.36 kN (eq. 4.10)
#: thesis ch. 8.4.3: unloaded dynamic stiffness (N/m) and dynamic/static ratio
TEXT = {"soft": (68.8e6, 3.6), "medium": (270e6, 3.6), "stiff": (1191e6, 2.3)}


def preset(name: str) -> dict:
    return OmegaConf.to_container(OmegaConf.load(PRESETS / f"{name}_pad.yaml"))


def pad(name: str) -> PreloadPad:
    node = preset(name)["preload"]
    return PreloadPad(node["pad_table"]["loads"], node["pad_table"]["static_stiffness"], node["pad_dynamic_ratio"])


def test_soft_preset_is_table_4_1():
    node = preset("soft")["preload"]
    np.testing.assert_array_equal(node["pad_table"]["loads"], TABLE_4_1_LOADS)
    np.testing.assert_array_equal(node["pad_table"]["static_stiffness"], TABLE_4_1_STATIC_STIFFNESS)


@pytest.mark.parametrize("name", ["soft", "medium", "stiff"])
def test_unloaded_dynamic_stiffness_and_ratio_as_the_text(name):
    stiffness, ratio = TEXT[name]
    node = preset(name)
    assert node["pad"]["stiffness"] == stiffness
    assert node["preload"]["pad_dynamic_ratio"] == ratio
    assert float(pad(name).dynamic_stiffness(UNLOADED_PRELOAD)) == pytest.approx(stiffness, rel=5e-3)
    assert np.all(np.diff(node["preload"]["pad_table"]["static_stiffness"]) > 0)


def test_presets_compose_through_hydra():
    cfg = railfw.compose(["+track/preload=stiff_pad"])
    assert cfg.track.pad.stiffness == 1191e6
    assert cfg.track.preload.pad_dynamic_ratio == 2.3
    assert list(cfg.track.preload.pad_table.loads) == list(TABLE_4_1_LOADS)


def _loaded_track(name: str) -> tuple[float, float]:
    cfg = railfw.compose(["study=preload", "vehicle=wagon", f"+track/preload={name}_pad",
                          "study.excitations=[midspan]", "study.ballast_classes=[medium]"])
    ds = railfw.run_study(cfg)
    return float(np.nanmax(ds["pad_stiffness"].values)), float(np.nanmax(ds["pad_preload"].values))


def test_loaded_area_maxima_as_the_text():
    # four 75 kN wheels: maximum pad preloads near 50 kN for all three pads; maximum dynamic stiffness
    # medium about 2.5 x soft, stiff about 3 x medium (thesis ch. 8.4.3)
    soft, medium, stiff = (_loaded_track(n) for n in ("soft", "medium", "stiff"))
    for _, preload in (soft, medium, stiff):
        assert 45e3 < preload < 52e3
    assert medium[0] / soft[0] == pytest.approx(2.5, rel=0.02)
    assert stiff[0] / medium[0] == pytest.approx(3.0, rel=0.02)


def test_fig8_9_preset_shows_each_pad_under_the_wheels():
    import railfw

    under = {}
    for pad in ("soft_pad", "medium_pad", "stiff_pad"):
        cfg = railfw.compose(["+experiment=thesis/fig8_9", f"track/preload@track={pad}"])
        ds = railfw.run_study(cfg)
        under[pad] = float(ds["pad_stiffness"].max())
    # the reconstruction's loaded maxima: ~2.5 x soft (medium), ~3 x medium (stiff), docs/theory/noise.md
    assert 2.2 < under["medium_pad"] / under["soft_pad"] < 2.8
    assert 2.6 < under["stiff_pad"] / under["medium_pad"] < 3.4
