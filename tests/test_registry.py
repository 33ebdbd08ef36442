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

    def fake(group):
        return table.get(group, [])

    monkeypatch.setattr(registry, "entry_points", fake)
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


def test_unknown_kind_is_rejected():
    with pytest.raises(PluginError, match="kinds: rails"):
        registry.available("bogies")


def test_broken_plugin_is_reported_not_fatal(fake_entry_points):
    fake_entry_points["railfw.rails"] = [
        EntryPoint("good", "railfw.rails.timoshenko:TimoshenkoRail", "railfw.rails"),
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
        EntryPoint("beam", "railfw.rails.timoshenko:TimoshenkoRail", "railfw.rails"),
        EntryPoint("beam", "railfw.rails.multi_beam:MultiBeamRail", "railfw.rails"),
    ]
    with pytest.warns(RuntimeWarning, match="registered by"):
        names = registry.available("rails")
    assert names == ["beam"]
    assert registry.load("rails", "beam").name == "timoshenko"
