"""A whole plugin node on the command line (issue 20, item 12): ``study.roughness.wheel={model: tabulated,
file: x.csv}`` replaces the preset's node instead of being refused as an unknown key."""

from __future__ import annotations

import pytest

import railfw
from railfw.app.precheck import check_composition, replace_plugin_nodes
from railfw.errors import ConfigError

WHEEL = "study.roughness.wheel"


def test_another_model_with_its_own_keys_replaces_the_node():
    argv = ["study=train_noise", f"{WHEEL}={{model: tabulated, file: x.csv}}", "frequency.num=10"]
    rewritten = replace_plugin_nodes(argv)
    assert rewritten == ["study=train_noise", f"~{WHEEL}", f"+{WHEEL}={{model: tabulated, file: x.csv}}",
                         "frequency.num=10"]
    node = railfw.compose(rewritten).study.roughness.wheel
    assert dict(node) == {"model": "tabulated", "file": "x.csv"}  # no brake of cnossos_wheel left
    check_composition(rewritten)


def test_the_same_model_with_a_new_key_is_merged():
    argv = ["study=train_noise", "study.roughness.rail={model: iso3095_limit, offset: 3}"]
    rewritten = replace_plugin_nodes(argv)
    assert rewritten == ["study=train_noise", "++study.roughness.rail={model: iso3095_limit, offset: 3}"]
    assert railfw.compose(rewritten).study.roughness.rail.offset == 3


@pytest.mark.parametrize("argv", [
    ["study=roughness_response", "vehicle.wheel={model: rigid}"],  # Hydra merges it (the wheel keeps its mass)
    ["frequency={start: 10}"],  # no model: Hydra's merge
    ["study=train_noise", f"+{WHEEL}={{model: tabulated}}"],  # the user's own + or ~
    ["study=train_noise", f"{WHEEL}=" + "{model: tabulated, file: a.csv},{model: cnossos_wheel}"],  # a sweep
    [f"{WHEEL}={{model: tabulated, file: x.csv}}"],  # the default study has no such node
    ["--cfg", "job"],
])
def test_everything_else_is_left_as_it_is(argv):
    assert replace_plugin_nodes(argv) == argv


def test_a_mapping_with_a_key_the_node_lacks_names_that_key():
    with pytest.raises(ConfigError, match=r"^frequency\.foo=1: unknown key \(a mapping given to frequency may set "
                                          r"only the keys it has; to add one: \+frequency\.foo=\.\.\."):
        check_composition(["-m", "frequency={start: 10, foo: 1}"])
