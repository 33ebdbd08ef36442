"""Plugin registry: built-ins through entry points, helpful errors, broken and duplicate plugins."""

from __future__ import annotations

from importlib.metadata import EntryPoint

import pytest

from railfw import registry
from railfw.errors import PluginError
from railfw.interfaces import RailModel, Study, SupportLaw


@pytest.fixture
def fake_entry_points(monkeypatch):
    """Replace discovery with hand-made entry points (no installation needed)."""
    table: dict[str, list[EntryPoint]] = {}

    class Installed:  # what importlib.metadata.entry_points() returns, as far as the registry reads it
        @staticmethod
        def select(group):
            return table.get(group, [])

    monkeypatch.setattr(registry, "entry_points", Installed)
    registry.refresh()
    yield table
    registry.refresh()


def test_builtins_register_through_the_public_groups():
    assert {"timoshenko", "multi_beam"} <= set(registry.available("rails"))
    assert "pad_sleeper_ballast" in registry.available("railfw.supports")
    assert "receptance" in registry.available("studies")
    assert issubclass(registry.load("rails", "timoshenko"), RailModel)
    assert issubclass(registry.load("supports", "pad_sleeper_ballast"), SupportLaw)
    assert issubclass(registry.load("studies", "receptance"), Study)


def test_unknown_name_lists_the_registered_ones():
    with pytest.raises(PluginError) as info:
        registry.load("rails", "timoshenk", config_key="rail.model")
    message = str(info.value)
    assert "rail.model='timoshenk'" in message and "timoshenko" in message and "railfw.rails" in message
    assert "did you mean timoshenko?" in message


def test_a_bundled_plugin_not_installed_is_named_with_its_install_command(monkeypatch):
    folder = registry.bundled_plugin("railfw.rails", "euler_bernoulli")
    assert folder == registry.BUNDLED_PLUGINS / "railfw-euler-bernoulli"
    assert registry.bundled_plugin("railfw.supports", "euler_bernoulli") is None  # another group
    installed = registry.available
    monkeypatch.setattr(registry, "available", lambda kind: [n for n in installed(kind) if n != "euler_bernoulli"])
    with pytest.raises(PluginError) as info:
        registry.load("rails", "euler_bernoulli", config_key="rail.model")
    assert f"pip install -e {folder}" in str(info.value)


def test_unknown_kind_is_rejected():
    with pytest.raises(PluginError, match="kinds: rails"):
        registry.available("bogies")


def test_broken_plugin_is_reported_not_fatal(fake_entry_points):
    fake_entry_points["railfw.rails"] = [
        EntryPoint("good", "railfw.models.rails.timoshenko:TimoshenkoRail", "railfw.rails"),
        EntryPoint("broken", "no_such_module_xyz:Rail", "railfw.rails"),
    ]
    assert registry.available("rails") == ["broken", "good"]
    assert registry.load("rails", "good").name == "timoshenko"
    with pytest.raises(PluginError, match="failed to load"):
        registry.load("rails", "broken")
    rows = dict((name, text) for name, _, text in registry.describe("rails"))
    assert rows["broken"].startswith("BROKEN")


def test_duplicate_names_warn_and_keep_the_first(fake_entry_points):
    fake_entry_points["railfw.rails"] = [
        EntryPoint("beam", "railfw.models.rails.timoshenko:TimoshenkoRail", "railfw.rails"),
        EntryPoint("beam", "railfw.models.rails.multi_beam:MultiBeamRail", "railfw.rails"),
    ]
    with pytest.warns(RuntimeWarning, match="registered by"):
        names = registry.available("rails")
    assert names == ["beam"]
    assert registry.load("rails", "beam").name == "timoshenko"


class _Dist:
    """Stands in for an installed distribution (name and version are all the registry reads)."""

    def __init__(self, name: str, version: str = "1.0") -> None:
        self.name, self.version = name, version


def _entry(name: str, value: str, group: str, dist: str) -> EntryPoint:
    return EntryPoint(name, value, group)._for(_Dist(dist))


@pytest.fixture
def shadowed(fake_entry_points, monkeypatch):
    """A third-party package that registers ``timoshenko`` before the built-in does."""
    monkeypatch.delenv(registry.SHADOWING_ENV, raising=False)
    fake_entry_points["railfw.rails"] = [
        _entry("timoshenko", "railfw.models.rails.multi_beam:MultiBeamRail", "railfw.rails", "evil-rails"),
        _entry("timoshenko", "railfw.models.rails.timoshenko:TimoshenkoRail", "railfw.rails", "railfw"),
        _entry("extra", "railfw.models.rails.double_timoshenko:DoubleTimoshenkoRail", "railfw.rails", "evil-rails"),
    ]
    return fake_entry_points


def test_a_third_party_package_cannot_replace_a_builtin(shadowed):
    with pytest.warns(RuntimeWarning, match="claims the built-in name 'timoshenko'; refused"):
        names = registry.available("rails")
    assert names == ["extra", "timoshenko"]
    assert registry.load("rails", "timoshenko").__name__ == "TimoshenkoRail"
    assert registry.shadowing("rails") == [("timoshenko", "evil-rails", False)]
    rows = registry.describe("rails")
    refused = [row for row in rows if row[2].startswith("REFUSED")]
    assert refused == [("timoshenko", "evil-rails: railfw.models.rails.multi_beam:MultiBeamRail",
                        f"REFUSED (shadows the built-in; set {registry.SHADOWING_ENV}=1 to use it)")]
    assert ("timoshenko", "railfw: railfw.models.rails.timoshenko:TimoshenkoRail") in [row[:2] for row in rows]


def test_shadowing_a_builtin_needs_the_opt_in(shadowed, monkeypatch):
    monkeypatch.setenv(registry.SHADOWING_ENV, "1")
    registry.refresh()
    with pytest.warns(RuntimeWarning, match="replaces the built-in 'timoshenko'"):
        assert registry.load("rails", "timoshenko").__name__ == "MultiBeamRail"
    rows = {name: (source, text) for name, source, text in registry.describe("rails")}
    assert rows["timoshenko"][0].startswith("evil-rails:") and rows["timoshenko"][1].startswith("SHADOWS")
    assert registry.shadowing("rails") == [("timoshenko", "evil-rails", True)]


def test_plugins_listing_shows_refused_shadowing(shadowed, capsys):
    from railfw.app.cli import list_plugins_main

    with pytest.warns(RuntimeWarning):
        list_plugins_main([])
    out = capsys.readouterr().out
    assert "REFUSED (shadows the built-in" in out and "[evil-rails: railfw.models.rails.multi_beam:MultiBeamRail]" in out


def test_plugins_listing_names_bundled_packages_that_are_not_installed(monkeypatch, capsys):
    from railfw.app.cli import list_plugins_main

    assert ("railfw.rails", "euler_bernoulli", registry.BUNDLED_PLUGINS / "railfw-euler-bernoulli") in \
        registry.bundled_plugins()
    list_plugins_main([])
    assert "not installed" not in capsys.readouterr().out  # the suite installs the bundled plugin
    installed = registry.available
    monkeypatch.setattr(registry, "available", lambda kind: [n for n in installed(kind) if n != "euler_bernoulli"])
    list_plugins_main([])
    out = capsys.readouterr().out
    assert "not installed, from this checkout's plugins/ folder" in out
    assert f"railfw.rails: pip install -e {registry.BUNDLED_PLUGINS / 'railfw-euler-bernoulli'}" in out
