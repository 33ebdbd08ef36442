"""The configuration tree's location and the plugin config folders on Hydra's search path
(railfw.config.location): found through the ``railfw.config`` entry points, after ``conf/``,
never replacing a built-in preset, only on railfw's own search path."""

from __future__ import annotations

import warnings
from pathlib import Path
from types import SimpleNamespace

import pytest

import railfw
from railfw.config import location
from railfw.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]


def test_a_checkout_reads_its_own_conf():
    assert not (ROOT / "railfw" / "conf").exists()  # the single source is conf/: no copy in the package
    assert location.config_dir() == ROOT / "conf" == railfw.CONFIG_DIR == railfw.api.CONFIG_DIR


def test_the_packaged_copy_comes_first(tmp_path, monkeypatch):
    monkeypatch.setattr(location, "PACKAGE_CONFIG", tmp_path / "conf")
    assert location.config_dir() == location.CHECKOUT_CONFIG  # no railfw/conf/config.yaml
    (tmp_path / "conf").mkdir()
    (tmp_path / "conf" / "config.yaml").write_text("{}\n")
    assert location.config_dir() == tmp_path / "conf"


class _Installed:
    """What importlib.metadata.entry_points() returns, as far as location reads it."""

    def __init__(self, entries):
        self.entries = entries

    def select(self, group):
        return [ep for ep in self.entries if ep.group == group]


def _entry(name, value, dist="railfw-fake", group=location.ENTRY_POINT_GROUP):
    return SimpleNamespace(name=name, value=value, group=group, dist=SimpleNamespace(name=dist))


@pytest.fixture
def fake_plugin(tmp_path, monkeypatch):
    """An importable package ``fakecfg`` (never imported here) with a config folder, registered as the
    only ``railfw.config`` entry point, beside two broken entries."""
    conf = tmp_path / "fakecfg" / "conf"
    (conf / "rail").mkdir(parents=True)
    (conf / "experiment" / "demo").mkdir(parents=True)
    (tmp_path / "fakecfg" / "__init__.py").write_text("raise RuntimeError('the config lookup imported the plugin')\n")
    (conf / "rail" / "fake_rail.yaml").write_text(
        "model: timoshenko\nE: 2.0e11\nG: 0.77e11\ndensity: 7850.0\narea: 7.69e-3\nsecond_moment: 30.55e-6\n"
        "shear_coefficient: 0.4\nloss_factor: 0.02\n")
    (conf / "rail" / "ch5_timoshenko.yaml").write_text("model: timoshenko\nE: 1.0\n")  # tries to replace a built-in
    (conf / "experiment" / "demo" / "one.yaml").write_text("# @package _global_\nfrequency:\n  num: 7\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    entries = [
        _entry("fake", "fakecfg.conf"),
        _entry("attr", "fakecfg:conf", dist="railfw-broken"),
        _entry("missing", "no_such_package_xyz.conf", dist="railfw-missing"),
        _entry("timoshenko", "x:y", group="railfw.rails"),  # another group: not read
    ]
    monkeypatch.setattr(location, "entry_points", lambda: _Installed(entries))
    location.refresh()
    yield conf.resolve()
    location.refresh()


def test_plugin_folders_are_found_and_broken_entries_skipped(fake_plugin):
    with pytest.warns(RuntimeWarning) as caught:
        found = location.plugin_configs()
    assert [(p.name, p.distribution, p.folder) for p in found] == [("fake", "railfw-fake", fake_plugin)]
    messages = [str(w.message) for w in caught]
    assert any("railfw-broken" in m and "not a dotted package name" in m for m in messages)
    assert any("railfw-missing" in m and "no such package folder" in m for m in messages)
    assert any("rail/ch5_timoshenko.yaml is ignored: the built-in conf/rail/ch5_timoshenko.yaml" in m for m in messages)
    assert location.config_dirs() == [location.config_dir(), fake_plugin]
    assert location.search_path() == [("railfw.config:railfw-fake:fake", f"file://{fake_plugin}")]


def test_compose_reads_plugin_options_and_keeps_the_built_ins(fake_plugin):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        assert railfw.compose(["rail=fake_rail"]).rail.loss_factor == 0.02
        assert railfw.compose([]).rail.E == 2.1e11  # conf/rail/ch5_timoshenko.yaml, not the plugin's
        assert railfw.compose(["+experiment=demo/one"]).frequency.num == 7


def test_an_unknown_option_lists_the_plugin_options(fake_plugin):
    from railfw.app.precheck import check_composition

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        with pytest.raises(ConfigError, match="did you mean demo/one") as nested:
            check_composition(["+experiment=demo/onr"])
        with pytest.raises(ConfigError, match="fake_rail") as flat:
            check_composition(["rail=fake_rai"])
    assert "\n" not in str(nested.value) and "ch5_timoshenko" in str(flat.value)


def test_the_command_line_still_cannot_add_a_search_path(fake_plugin, tmp_path):
    with pytest.raises(ConfigError, match="refused"):
        railfw.compose([f"hydra.searchpath=[file://{tmp_path}]"])


def test_other_hydra_applications_keep_their_search_path(fake_plugin, tmp_path):
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    location.register_search_path()
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "config.yaml").write_text("x: 1\n")
    with initialize_config_dir(config_dir=str(tmp_path / "other"), version_base="1.3"):
        other = [e.provider for e in GlobalHydra.instance().config_loader().get_search_path().get_path()]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        with initialize_config_dir(config_dir=str(location.config_dir()), version_base="1.3"):
            own = [e.provider for e in GlobalHydra.instance().config_loader().get_search_path().get_path()]
    assert "railfw.config:railfw-fake:fake" not in other
    assert own.index("main") < own.index("railfw.config:railfw-fake:fake")


@pytest.mark.parametrize(("path", "expected"), [
    (lambda: f"file://{location.config_dir()}", True),
    (lambda: str(location.config_dir()), True),
    (lambda: f"file://{location.config_dir() / 'rail'}", False),
    (lambda: "pkg://railfw.conf", False),
])
def test_is_config_dir(path, expected):
    assert location.is_config_dir(path()) is expected
