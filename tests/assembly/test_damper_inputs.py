"""Rail damper inputs (track.damper, issue 24's new-user try): a damper value without a model refused,
offsets against the shortest span of irregular and random layouts, the messages (list lengths, null,
the lateral rail's pad rotation), and the documented TDR change of the 1 kHz damper."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.assembly.track import build_damper, support_positions
from railfw.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]
DAMPER = ["track.damper.model=tuned_mass", "track.damper.masses=[5.0]", "track.damper.frequencies=[1000.0]",
          "track.damper.loss_factors=[0.3]", "track.damper.offsets=[0.3]"]
SHORT = ["n_jobs=1", "frequency.num=20", "study.tdr=false", "study.positions=[]", "track.num_supports=40"]


def _refusal(*overrides: str) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*SHORT, *overrides]))
    return info.value


@pytest.mark.parametrize("override", ["track.damper.masses=[5.0]", "track.damper.frequencies=[1000.0]",
                                      "track.damper.loss_factors=[0.3]", "track.damper.offsets=[0.3]"])
def test_a_damper_value_without_a_model_is_refused_naming_its_key(override):
    error = _refusal(override)
    assert error.key == override.split("=")[0]
    assert str(error) == (f"{override}: set track.damper.model (tuned_mass or a railfw.dampers plugin) for the "
                          "damper, or drop it")


@pytest.mark.parametrize("preset", sorted(p.stem for p in (ROOT / "conf" / "track").glob("*.yaml")))
def test_every_track_preset_and_a_plugin_node_of_nulls_build_no_damper(preset):
    rail = ["rail=uic60_lateral"] if "lateral" in preset else []
    track = railfw.compose([*SHORT, *rail, f"track={preset}"]).track
    assert set(track.damper) >= {"model", "masses", "offsets"}  # the preset names the keys, all null
    assert build_damper(track, 0.6) is None
    plugin_defaults = {"damper": {"model": None, "stiffness": None, "damping": None, "offsets": None}}
    assert build_damper(plugin_defaults, 0.6) is None


def test_an_explicit_layout_with_a_span_shorter_than_an_offset_is_refused_naming_the_shortest_span():
    z = support_positions(20, 0.6, "midspan")
    z[12] -= 0.36  # spans of 0.24 and 0.96 m: the mean spacing stays 0.6 m
    positions = "[" + ",".join(f"{v:.6f}" for v in z) + "]"
    error = _refusal(*DAMPER, "track.layout=explicit", f"track.positions={positions}")
    assert error.key == "track.damper.offsets"
    assert "the shortest span of track.positions is 0.24 m (between z = 0.9 and 1.14 m)" in str(error)
    fits = railfw.prepare(railfw.compose([*SHORT, *DAMPER, "track.layout=explicit", f"track.positions={positions}",
                                          "track.damper.offsets=[0.2]"])).plan.problem
    assert fits.positions.size == z.size + 2  # the mean far field's supports beyond each end
    assert fits.damper_positions().size == fits.positions.size - 1  # one damper in every span


def test_a_layout_file_with_a_short_span_is_refused(tmp_path):
    z = support_positions(20, 0.6, "midspan")
    z[3] += 0.35
    path = tmp_path / "survey.csv"
    path.write_text("position\n" + "\n".join(f"{float(v)!r}" for v in z) + "\n")
    error = _refusal(*DAMPER, "track.layout=file", f"track.layout_file={path}")
    assert error.key == "track.damper.offsets" and "the shortest span of track.layout_file is 0.25 m" in str(error)


RANDOM = ["track.random.spacing=[0.25,0.95]", "track.random.ballast_factor=null"]


@pytest.mark.parametrize("study", [[*SHORT, "track.random.sample=2"],
                                   ["+experiment=thesis/fig5_8", "study.samples=2", "frequency.num=20", "n_jobs=1"]],
                         ids=["realisation", "random_track"])
def test_a_random_spacing_reaching_below_an_offset_is_refused_before_computation(study):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*study, *DAMPER, *RANDOM]))
    error = info.value
    assert error.key == "track.damper.offsets"
    assert str(error) == ("track.damper.offsets=[0.3]: track.random.spacing (2 sin^2 on [0.25, 0.95]) draws spans "
                          "down to 0.25 m: every offset must be at most the shortest span, so that every span "
                          "carries every damper")


def test_a_random_spacing_above_the_offsets_keeps_a_damper_in_every_span_of_a_realisation():
    problem = railfw.prepare(railfw.compose([*SHORT, *DAMPER, "track.random.sample=4",
                                             "track.random.spacing=[0.3,0.9]"])).plan.problem
    gaps = np.diff(problem.positions)
    assert gaps.min() < 0.4 and gaps.max() > 0.8  # an irregular layout (the law's bound itself has probability 0)
    assert problem.damper_positions().size == problem.positions.size - 1


def test_lists_of_other_lengths_than_the_masses_say_what_to_give():
    error = _refusal(*DAMPER, "track.damper.masses=[5.0,2.0]")
    assert str(error) == ("track.damper.frequencies=[1000.0]: 1 value for 2 masses (track.damper.masses): give one "
                          "frequency per mass")
    error = _refusal(*DAMPER, "track.damper.frequencies=[1000.0,500.0]")
    assert str(error).startswith("track.damper.frequencies=[1000.0, 500.0]: 2 values for 1 mass (")
    error = _refusal(*DAMPER, "track.damper.masses=[5.0,2.0]", "track.damper.frequencies=[1000.0,500.0]",
                     "track.damper.loss_factors=[0.3,0.2,0.1]")
    assert str(error) == ("track.damper.loss_factors=[0.3, 0.2, 0.1]: 3 values for 2 masses (track.damper.masses): "
                          "give one loss factor per mass")


def test_null_and_booleans_are_quoted_as_the_configuration_writes_them():
    assert str(_refusal(*DAMPER, "track.damper.offsets=null")).startswith("track.damper.offsets=null: a list")
    assert str(ConfigError("k", [None, True, {"a": False}], "e")) == "k=[null, true, {'a': false}]: e"
    assert str(ConfigError("k", "None", "e")) == "k='None': e"  # a string stays a quoted string


def test_pad_length_on_the_lateral_rail_says_the_preset_sets_its_rotational_stiffness():
    error = _refusal("rail=uic60_lateral", "track=ch3_lateral", "track.pad.length=0.15")
    assert error.key == "track.pad.length"
    assert str(error) == ("track.pad.length=0.15: the lateral rail model 'multi_beam' carries the pad rotation "
                          "on its own port, stiffness track.pad.rotational_stiffness (654000 N m/rad per support, "
                          "from the track preset or an override); track.pad.length applies to the vertical rails "
                          "only: drop it")
    both = _refusal("track.pad.length=0.15", "track.pad.rotational_stiffness=1e5")
    assert both.key == "track.pad.length" and "not both" in str(both)


def test_the_documented_tdr_rise_of_the_1_khz_damper():
    bare = railfw.run_study(railfw.compose(["n_jobs=1"]))
    damped = railfw.run_study(railfw.compose(["n_jobs=1", *DAMPER]))
    labels = list(bare["band_label"].values)
    doc = (ROOT / "docs" / "theory" / "dampers.md").read_text()
    for band, before, after in (("800", 0.44, 3.15), ("1000", 0.42, 4.36), ("1250", 0.40, 1.96)):
        k = labels.index(band)
        assert float(bare["tdr"].values[k]) == pytest.approx(before, abs=0.006), band
        assert float(damped["tdr"].values[k]) == pytest.approx(after, abs=0.006), band
        assert re.search(rf"\| {band} \| {before:.2f} \| {after:.2f} \|", doc), band  # the table states them


PLUGIN = '''
import numpy as np
from railfw.interfaces import DamperModel
from railfw.parameter_tables import check_keys


class MassOnly(DamperModel):
    """A rigid mass clamped to the rail: Z = -m omega^2 (kg)."""

    name = "mass_only"
    description = "a rigid mass on the rail"
    parameter_names = ("mass",)

    def __init__(self, params, prefix="track.damper"):
        super().__init__(params, prefix)
        check_keys(params, (*self.parameter_names, "offsets"), prefix)
        self.mass = float(params["mass"])

    def dynamic_stiffness(self, omega):
        return -self.mass * np.asarray(omega, dtype=float) ** 2 + 0j
'''


def test_a_plugin_damper_is_set_with_its_own_dotted_keys(tmp_path):
    """The presets' null tuned_mass keys (masses, frequencies, loss_factors) do not stand in the way."""
    from railfw.testing.distribution import temporary_plugin

    with temporary_plugin(tmp_path, "mass-damper", {"mass_damper.py": PLUGIN},
                          {"railfw.dampers": {"mass_only": "mass_damper:MassOnly"}}):
        prepared = railfw.prepare(railfw.compose(["n_jobs=1", "frequency.num=20", "track.damper.model=mass_only",
                                                  "+track.damper.mass=5.0", "track.damper.offsets=[0.3]"]))
        damper = prepared.plan.problem.damper
        assert type(damper).__name__ == "MassOnly" and damper.mass == 5.0
        with pytest.raises(ConfigError) as info:  # a key the model does not read, given a value: refused
            railfw.prepare(railfw.compose(["n_jobs=1", "frequency.num=20", "track.damper.model=mass_only",
                                           "+track.damper.mass=5.0", "track.damper.offsets=[0.3]",
                                           "track.damper.masses=[5.0]"]))
        assert info.value.key == "track.damper.masses"
