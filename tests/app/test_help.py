"""``railfw --help``: the config groups with their options and every key with its value, unit and meaning."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import railfw
from railfw.app.help import file_comments, flat_keys, key_comments, key_listing, meaning
from railfw.config.location import config_dirs

ROOT = Path(railfw.__file__).resolve().parents[1]


def _help(tmp_path: Path, *args: str) -> tuple[str, float]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "railfw", *args, "--help"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120, check=False)
    elapsed = time.perf_counter() - start
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout, elapsed


@pytest.fixture(scope="module")
def default_help(tmp_path_factory) -> tuple[str, float]:
    return _help(tmp_path_factory.mktemp("help"))


def _line(text: str, key: str) -> str:
    found = [ln for ln in text.splitlines() if ln.strip().startswith(f"{key} = ")]
    assert len(found) == 1, f"{key}: {found}"
    return found[0]


def test_help_lists_the_groups_and_their_options(default_help):
    text, _ = default_help
    assert "== Configuration groups" in text
    for group, option in [("experiment/thesis", "fig4_11"), ("track/preload", "medium_pad"), ("vehicle", "wagon"),
                          ("study", "train_noise"), ("rail", "ch5_timoshenko")]:
        line = next(ln for ln in text.splitlines() if ln.startswith(f"{group}: "))
        assert option in line.split(": ", 1)[1].split(", ")


def test_help_gives_keys_with_value_and_unit(default_help):
    text, elapsed = default_help
    assert "== Keys" in text
    assert _line(text, "track.pad.stiffness").split() == ["track.pad.stiffness", "=", "68800000.0", "N/m", "per",
                                                          "support"]
    assert _line(text, "rail.E").split()[-1] == "Pa"
    assert "kg" in _line(text, "track.sleeper.mass")
    assert "Hz" in _line(text, "frequency.values")
    assert "periodic" in _line(text, "solver.far_field")
    # an interpolation is shown as written (Hydra's help template would otherwise fail on its "$")
    assert "${oc.env:RAILFW_RUNS_DIR,runs}" in _line(text, "paths.runs_dir")
    assert elapsed < 10.0, f"railfw --help took {elapsed:.1f} s"


def test_help_shows_the_overridden_configuration(tmp_path):
    text, _ = _help(tmp_path, "rail=uic60_double", "track.pad.stiffness=344e6")
    assert _line(text, "track.pad.stiffness").split()[2] == "344000000.0"
    assert _line(text, "rail.model").split()[2] == "double_timoshenko"
    assert _line(text, "rail.head_area").split()[-1] == "m^2"


def test_every_default_key_has_a_meaning():
    """Each key of the default configuration gets a unit or meaning (a conf/ comment or a generic name)."""
    from omegaconf import OmegaConf

    plain = OmegaConf.to_container(railfw.compose([]), resolve=False)
    choices = {"rail": "ch5_timoshenko", "track": "ch5_ballasted", "study": "receptance", "vehicle": "none",
               "tracking": "default"}
    comments = key_comments(config_dirs(), choices)
    keys = [key for key, _ in flat_keys(plain) if not key.startswith("hydra.")]
    assert len(keys) > 80
    assert [key for key in keys if not meaning(key, comments)] == []


def test_file_comments_follow_nesting_and_package(tmp_path):
    path = tmp_path / "x.yaml"
    path.write_text("# @package track\n# title\ndefaults:\n  - a: b   # not a key\npad:          # the pad\n"
                    "  stiffness: 1e8   # N/m\n  loss: 0.2\nspacing: 0.6  # m\nhydra:\n  x: 1  # hidden\n")
    assert file_comments(path) == {"track.pad": "the pad", "track.pad.stiffness": "N/m", "track.spacing": "m"}
    path.write_text("rail:\n  E: 2e11   # Pa\n")
    assert file_comments(path, "") == {"rail.E": "Pa"}


def test_listing_heads_nodes_and_keeps_dollars():
    text = key_listing({"a": {"b": 1, "c": {"d": "${x}"}}, "n": 2}, {"a.c": "the c node", "a.b": "m"})
    lines = text.splitlines()
    assert lines[0] == "a:"
    assert lines[1].split() == ["a.b", "=", "1", "m"]
    assert lines[2] == "  a.c:  # the c node"
    assert lines[3].split() == ["a.c.d", "=", "${x}"]
    assert lines[4] == "top level:"
