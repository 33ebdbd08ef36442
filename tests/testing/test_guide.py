"""docs/plugins.md works as written: its blocks marked ``# file:`` become a temporary package, registered
through its own pyproject.toml's entry points, and the guide's conformance test module passes on it."""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

from railfw import registry
from railfw.testing import temporary_plugin

pytest_plugins = ("pytester",)

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "plugins.md"
BLOCK = re.compile(r"```(?:python|toml|yaml)\n# file: (\S+)\n(.*?)```", re.S)


def guide_files() -> dict[str, str]:
    return {path: text for path, text in BLOCK.findall(GUIDE.read_text(encoding="utf-8"))}


def test_the_guide_holds_a_plugin_of_every_group_and_its_tests():
    files = guide_files()
    points = tomllib.loads(files["pyproject.toml"])["project"]["entry-points"]
    assert set(points) == {*registry.GROUPS.values(), "railfw.config"}
    assert "tests/test_conformance.py" in files and "railfw_guide/conf/study/guide_free_rail.yaml" in files


def test_the_guides_plugins_pass_the_guides_conformance_tests(tmp_path, pytester, monkeypatch):
    files = guide_files()
    points = tomllib.loads(files.pop("pyproject.toml"))["project"]["entry-points"]
    tests = files.pop("tests/test_conformance.py")
    # the pytest run below is a subprocess (an in-process run would share this process's imports and metadata)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")]))
    with temporary_plugin(tmp_path / "site", "railfw-guide", files, points):
        listed = {group: registry.describe(group) for group in points if group != "railfw.config"}
        pytester.makepyfile(test_guide_conformance=tests)
        result = pytester.runpytest_subprocess("-q", "-p", "no:cacheprovider", "-rfEs", "--durations=6")
    for group, rows in listed.items():  # what railfw-plugins prints for the group
        assert any(source.startswith("railfw-guide: railfw_guide.") for _, source, _ in rows), (group, rows)
    outcomes = result.parseoutcomes()
    assert outcomes.get("failed", 0) == 0 and outcomes.get("errors", 0) == 0, result.stdout.str()[-4000:]
    # every check of the suite ran (92 tests), one skipped saying why: the engine comparison of a matrices-only rail
    assert outcomes["passed"] == 91 and outcomes.get("skipped", 0) == 1, outcomes
    assert "nothing to compare: the rail gives waveguide matrices only" in result.stdout.str()
    assert registry.available("rails") == sorted(n for n in registry.available("rails") if not n.startswith("guide"))
