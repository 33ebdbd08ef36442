"""Whole-config validation: unknown keys, strict switches, run settings, plausibility, provenance."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import pytest

import railfw
import railfw.parallel.policy
import railfw.parallel.sweep
from railfw import params as p
from railfw import plausibility, registry
from railfw.api import resolved_config
from railfw.config import validation
from railfw.errors import ConfigError
from railfw.interfaces import Study
from railfw.results.netcdf import config_hash

SMALL = ["n_jobs=1", "frequency.num=5", "study.tdr=false", "track.num_supports=80"]
DOCS = Path(__file__).resolve().parents[2] / "docs"


@pytest.fixture
def no_computation(monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("computation started before validation")

    monkeypatch.setattr(railfw.parallel.policy, "map_planned", forbidden)  # every study's map
    monkeypatch.setattr(railfw.parallel.sweep, "map_chunks", forbidden)
    monkeypatch.setattr("railfw.studies.dispersion.waveguide_modes", forbidden)


def _refused(overrides: list[str]) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        railfw.run_study(railfw.compose(overrides))
    return info.value


# --- unknown keys -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("override", "key", "suggestion"),
    [
        ("+track.pad.stifness=1e8", "track.pad.stifness", "track.pad.stiffness"),
        ("+track.spaceing=0.6", "track.spaceing", "track.spacing"),
        ("+rail.densty=7850", "rail.densty", "rail.density"),
        ("+study.decay_span=25", "study.decay_span", "study.decay_spans"),
        ("+frequency.nun=10", "frequency.nun", "frequency.num"),
        ("+solver.farfield=free", "solver.farfield", "solver.far_field"),
        ("+tracking.enable=false", "tracking.enable", "tracking.enabled"),
        ("+paths.run_dir=x", "paths.run_dir", "paths.runs_dir"),
        ("+n_job=2", "n_job", "n_jobs"),
        ("+track.sleeper.mas=150", "track.sleeper.mas", "track.sleeper.mass"),
    ],
)
def test_unknown_keys_are_refused_with_the_closest_valid_one(override, key, suggestion, no_computation):
    error = _refused([override])
    assert error.key == key and f"did you mean {suggestion}?" in str(error)


def test_a_key_of_another_rail_model_is_refused():
    error = _refused(["rail=ch5_timoshenko", "+rail.foot_stiffness=5e9"])
    assert error.key == "rail.foot_stiffness" and "timoshenko" in str(error)


def test_keys_of_the_dispersion_and_comparison_studies(no_computation):
    assert _refused(["+experiment=thesis/fig2_4", "+study.tdr=false"]).key == "study.tdr"
    assert _refused(["+experiment=thesis/fig2_12", "+study.excitation_s=[midspan]"]).key == "study.excitation_s"


def test_every_builtin_plugin_declares_its_keys():
    for kind, attribute in (("rails", "parameter_names"), ("supports", "parameter_names"), ("studies", "config_keys")):
        for name in registry.available(kind):
            cls = registry.load(kind, name)
            if cls.__module__.startswith("railfw."):
                assert getattr(cls, attribute) is not None, f"{kind} {name} declares no {attribute}"


def test_the_solver_keys_are_the_configs(monkeypatch):
    plain = resolved_config(railfw.compose())
    assert tuple(plain["solver"]) == validation.SOLVER_KEYS
    assert tuple(plain["tracking"]) == validation.TRACKING_KEYS and tuple(plain["paths"]) == validation.PATHS_KEYS


def test_an_undeclared_study_is_not_checked_below_its_node(monkeypatch, caplog):
    class Undeclared(Study):
        name = "undeclared"
        description = "a third-party study that declares no keys"

        def run(self, cfg, progress=False):
            raise NotImplementedError

    real = registry.load
    monkeypatch.setattr(registry, "load", lambda kind, name, config_key=None: Undeclared
                        if (kind, name) == ("studies", "undeclared") else real(kind, name, config_key))
    plain = resolved_config(railfw.compose())
    plain["study"] = {"name": "undeclared", "whatever": 1}
    with caplog.at_level(logging.DEBUG, logger="railfw.config.validation"):
        validation.validate_keys(plain)
    assert any("does not declare config_keys" in r.getMessage() for r in caplog.records)
    plain["rail"]["stifness"] = 1.0  # the rail is still checked
    with pytest.raises(ConfigError, match=r"^rail\.stifness="):
        validation.validate_keys(plain)


# --- missing nodes, interpolation, messages -------------------------------------------------------------


@pytest.mark.parametrize("node", ["frequency", "rail", "track", "study"])
def test_a_missing_node_is_named(node):
    if node == "study":
        with pytest.raises(ConfigError, match=r"^study\.name="):
            railfw.run_study(railfw.compose([f"~{node}"]))
        return
    error = _refused([f"~{node}"])
    assert error.key == node and "missing config node" in str(error)


@pytest.mark.parametrize("overrides", [["rail.E=${oc.env:RAILFW_NO_SUCH_VARIABLE}"],
                                       ["rail.E=${rail.G}", "rail.G=${rail.E}"], ["rail.E=???"]])
def test_interpolation_errors_name_the_key(overrides, monkeypatch):
    monkeypatch.delenv("RAILFW_NO_SUCH_VARIABLE", raising=False)
    with pytest.raises(ConfigError) as info:
        resolved_config(railfw.compose(overrides))
    assert info.value.key == "rail.E" and "cannot be resolved" in str(info.value)


def test_nested_positions_are_a_config_error(no_computation):
    assert _refused(["study.positions=[[1,2]]"]).key == "study.positions"


def test_integers_print_as_integers_and_units_only_where_they_apply():
    message = str(_refused(["track.num_supports=0"]))
    assert message.startswith("track.num_supports=0:") and "0.0" not in message and "SI units" not in message
    assert "SI units" not in str(_refused(["track.pad.loss_factor=5"]))
    assert "m^2); values are SI units" in str(_refused(["rail.area=1"]))


# --- switches and run settings ----------------------------------------------------------------------------


@pytest.mark.parametrize(("value", "expected"), [(True, True), (False, False), ("true", True), ("FALSE", False)])
def test_boolean_accepts_booleans_and_true_false_strings(value, expected):
    assert p.boolean({"x": value}, "x", "study") is expected


@pytest.mark.parametrize("value", ["yes", "no", "1", "0", "on", "maybe", "", 1, 0, 0.0])
def test_boolean_refuses_everything_else(value):
    with pytest.raises(ConfigError, match=r"^study\.x=.*must be true or false"):
        p.boolean({"x": value}, "x", "study")


def test_tracking_and_progress_settings_for_the_cli():
    assert validation.tracking_enabled({"tracking": {"enabled": "false"}}) is False
    assert validation.tracking_enabled({}) is True
    with pytest.raises(ConfigError, match=r"^tracking\.enabled='maybe'"):
        validation.tracking_enabled({"tracking": {"enabled": "maybe"}})
    assert validation.progress_setting({"progress": "auto"}) == "auto"
    assert validation.progress_setting({"progress": "false"}) is False
    assert validation.progress_setting({"progress": True}) is True
    with pytest.raises(ConfigError, match=r"^progress='foo': must be one of auto, true, false"):
        validation.progress_setting({"progress": "foo"})


@pytest.mark.parametrize(("override", "key"), [
    ("tracking.enabled=maybe", "tracking.enabled"), ("progress=foo", "progress"),
    ("track.pad.loss_factor=false", "track.pad.loss_factor"), ("rail.E=true", "rail.E"),
    ("study.tdr=maybe", "study.tdr"), ("n_jobs=0", "n_jobs"), ("seed=abc", "seed"), ("seed=-1", "seed"),
    ("seed=1.5", "seed"),
])
def test_bad_switches_and_run_settings_are_refused(override, key, no_computation):
    assert _refused([override]).key == key


def test_a_quoted_false_switches_the_tdr_off():
    ds = railfw.run_study(railfw.compose([*SMALL, "study.tdr='false'"]))
    assert "tdr" not in ds


def test_web_torsion_switch_is_strict():
    error = _refused(["rail=uic60_lateral", "track=ch3_lateral", "rail.include_web_torsion=yes"])
    assert error.key == "rail.include_web_torsion"


# --- plausibility -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(("override", "key"), [
    ("track.pad.loss_factor=5", "track.pad.loss_factor"),
    ("track.ballast.loss_factor=2.5", "track.ballast.loss_factor"),
    ("rail.shear_coefficient=1e-9", "rail.shear_coefficient"),
    ("rail.G=3e11", "rail.G"),  # G > E: Poisson's ratio < 0
    ("rail.G=0.6e11", "rail.G"),  # G < E/3: Poisson's ratio > 0.5
    ("rail.area=1", "rail.area"),
    ("frequency.stop=50", "frequency.stop"),  # = start with num > 1
])
def test_impossible_values_are_refused(override, key, no_computation):
    assert _refused([override]).key == key


def test_unusual_values_warn_once_and_run(caplog):
    with caplog.at_level(logging.WARNING, logger="railfw.plausibility"):
        railfw.run_study(railfw.compose([*SMALL, "rail.area=0.05"]))
    lines = [r.getMessage() for r in caplog.records if r.name == "railfw.plausibility"]
    assert len(lines) == 1 and lines[0].startswith("rail.area=0.05 is unusual") and "\n" not in lines[0]


def test_a_single_frequency_may_repeat_start():
    ds = railfw.run_study(railfw.compose([*SMALL, "frequency.num=1", "frequency.stop=50"]))
    assert ds.sizes["frequency"] == 1


def _documented_limits() -> dict[str, tuple[str, str, str]]:
    rows = {}
    for line in (DOCS / "plausibility.md").read_text().splitlines():
        match = re.match(r"^\| `([a-z_.A-Z]+)` \| ([^|]*) \| ([^|]*) \| ([^|]*) \|$", line)
        if match:
            rows[match.group(1)] = tuple(cell.strip() for cell in match.groups()[1:])
    return rows


def test_the_plausibility_page_documents_the_table():
    documented = _documented_limits()
    assert set(documented) == set(plausibility.LIMITS)
    for key, limit in plausibility.LIMITS.items():
        assert documented[key] == plausibility.table_row(limit), key


# --- coverage, validity range, provenance ------------------------------------------------------------------


def test_too_few_supports_names_decay_spans_as_the_cause(no_computation):
    message = str(_refused(["study.decay_spans=10000", "solver.far_field=free"]))
    assert message.startswith("track.num_supports=200:") and "study.decay_spans" in message
    assert "EN 15461" not in message
    assert "EN 15461" in str(_refused(["track.num_supports=100", "study.decay_spans=5", "solver.far_field=free"]))


def test_the_dispersion_study_warns_outside_the_models_range(caplog):
    with caplog.at_level(logging.WARNING):
        railfw.run_study(railfw.compose(["+experiment=thesis/fig2_4", "frequency.num=6"]))
    assert any("meant for 0-6500 Hz" in r.getMessage() for r in caplog.records)


def test_config_hash_covers_what_changes_the_numbers():
    base = resolved_config(railfw.compose())
    same = {**base, "n_jobs": 7, "progress": True, "paths": {"runs_dir": "/elsewhere"},
            "tracking": {"enabled": False, "uri": "http://x", "experiment": "y"}}
    assert config_hash(same) == config_hash(base)
    for key, value in (("seed", 3), ("solver", {**base["solver"], "name": "dense"}),
                       ("rail", {**base["rail"], "E": 2.0e11}), ("frequency", {**base["frequency"], "num": 3})):
        assert config_hash({**base, key: value}) != config_hash(base), key


def test_config_hash_ignores_the_runs_dir_environment(monkeypatch):
    monkeypatch.setenv("RAILFW_RUNS_DIR", "/tmp/a")
    first = config_hash(resolved_config(railfw.compose()))
    monkeypatch.setenv("RAILFW_RUNS_DIR", "/tmp/b")
    assert config_hash(resolved_config(railfw.compose())) == first


def test_results_record_the_source_revision():
    ds = railfw.run_study(railfw.compose(SMALL))
    assert re.match(r"^(git \S+|railfw \S+)$", ds.attrs["source_revision"])


def test_config_hash_covers_the_excited_wheel_of_roughness_studies():
    rough = resolved_config(railfw.compose(["study=roughness_response"]))
    heavier = {**rough, "vehicle": {**rough["vehicle"], "wheel": {**rough["vehicle"]["wheel"], "mass": 900.0}}}
    assert config_hash(heavier) != config_hash(rough)
    plain = resolved_config(railfw.compose())  # no wheels: the wheel model does not change the numbers
    other = {**plain, "vehicle": {**plain["vehicle"], "wheel": {**plain["vehicle"]["wheel"], "mass": 900.0}}}
    assert config_hash(other) == config_hash(plain)


def test_the_api_and_the_command_line_resolve_with_one_implementation():
    from railfw.app import cli
    from railfw.config import resolve

    assert railfw.api.resolved_config is resolve.resolved_config is cli.resolved_config
