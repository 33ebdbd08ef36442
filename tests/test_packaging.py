"""The wheels: railfw's carries the whole ``conf/`` tree as ``railfw/conf/``; installed from them
(not from this checkout), ``railfw``, a thesis preset, the example plugin's config group and
``railfw-plugins`` run from an empty folder.

The working tree is copied to a temporary folder and both wheels are built there with ``pip
wheel --no-deps`` (its isolated build environment: setuptools from PyPI or pip's cache), then
installed into a fresh virtual environment that sees the system site's dependencies
(``--system-site-packages``, so nothing is downloaded but the build backend). That site holds
railfw in editable mode from this checkout too, so every check first proves which railfw runs:
the venv's copy, reading its own ``railfw/conf/``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PLUGIN = "plugins/railfw-euler-bernoulli"
#: what the copy of the working tree leaves out (none of it is built)
IGNORED = shutil.ignore_patterns(".git", "runs", "build", "dist", "*.egg-info", "__pycache__", ".venv*",
                                 ".pytest_cache", "*.nc", "*.png", "mlflow.db")
#: short runs: ten frequencies
FAST = ["frequency.num=10", "progress=false"]

pytestmark = pytest.mark.slow


def _run(args: list[str], cwd: Path, timeout: float = 300, env: dict[str, str] | None = None,
         check: bool = True) -> subprocess.CompletedProcess:
    proc = subprocess.run(args, cwd=cwd, env=env or _clean_env(), capture_output=True, text=True, timeout=timeout,
                          check=False)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, args))} failed ({proc.returncode}):\n"
                             f"{proc.stdout[-2000:]}\n{proc.stderr[-4000:]}")
    return proc


def _clean_env() -> dict[str, str]:
    """The environment without what could point the venv back at this checkout or at a store."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "MLFLOW_TRACKING_URI") and not k.startswith("RAILFW_")}
    return {**env, "PYTHONNOUSERSITE": "1", "MPLBACKEND": "Agg"}


def _wheel(source: Path, out: Path) -> Path:
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--disable-pip-version-check", "-q", "-w", str(out),
          str(source)], cwd=source)
    name = source.joinpath("pyproject.toml").read_text().split('name = "', 1)[1].split('"', 1)[0].replace("-", "_")
    [wheel] = out.glob(f"{name}-*.whl")
    return wheel


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> dict[str, Path]:
    """Both wheels, built from a copy of the working tree, and a venv with them installed."""
    base = tmp_path_factory.mktemp("packaging")
    source = base / "source"
    shutil.copytree(ROOT, source, ignore=IGNORED)
    dist = base / "dist"
    wheels = {"railfw": _wheel(source, dist), "plugin": _wheel(source / PLUGIN, dist)}
    venv = base / "venv"
    _run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], cwd=base)
    python = venv / "bin" / "python"
    # the system site's pip installs into the venv; --ignore-installed: the editable railfw stays outside
    _run([str(python), "-m", "pip", "install", "--no-deps", "--ignore-installed", "--no-index",
          "--disable-pip-version-check", "-q", *map(str, wheels.values())], cwd=base)
    return {**wheels, "venv": venv, "python": python, "base": base}


def _empty(built: dict[str, Path], name: str) -> Path:
    """A new empty folder outside the checkout to run a command in."""
    folder = built["base"] / "cwd" / name
    folder.mkdir(parents=True)
    return folder


def test_the_wheel_holds_the_whole_config_tree(built):
    with zipfile.ZipFile(built["railfw"]) as wheel:
        shipped = {n.removeprefix("railfw/conf/"): wheel.read(n) for n in wheel.namelist()
                   if n.startswith("railfw/conf/") and not n.endswith("/")}
        names = wheel.namelist()
    conf = ROOT / "conf"
    expected = {p.relative_to(conf).as_posix(): p.read_bytes() for p in conf.rglob("*")
                if p.is_file() and "__pycache__" not in p.parts and not p.name.startswith(".")}
    assert set(shipped) == set(expected)
    assert "experiment/thesis/fig2_12.yaml" in shipped and "config.yaml" in shipped
    assert [n for n in shipped if shipped[n] != expected[n]] == []
    assert not [n for n in names if n.startswith(("conf/", "plugins/", "tests/"))]  # only inside the package
    with zipfile.ZipFile(built["plugin"]) as wheel:
        assert "railfw_euler_bernoulli/conf/rail/euler_bernoulli.yaml" in wheel.namelist()
        [points] = [n for n in wheel.namelist() if n.endswith(".dist-info/entry_points.txt")]
        assert "[railfw.config]" in wheel.read(points).decode()


def test_the_venv_imports_the_wheels_railfw_and_its_config(built):
    probe = ("import json, railfw, railfw_euler_bernoulli; from railfw.config import location; "
             "print(json.dumps({'railfw': railfw.__file__, 'config': str(railfw.CONFIG_DIR), "
             "'plugin': railfw_euler_bernoulli.__file__, "
             "'plugin_config': [str(p.folder) for p in location.plugin_configs()]}))")
    found = json.loads(_run([str(built["python"]), "-c", probe], cwd=_empty(built, "probe")).stdout)
    site = built["venv"].resolve()
    assert Path(found["railfw"]).resolve().is_relative_to(site), found
    assert Path(found["config"]) == Path(found["railfw"]).parent / "conf"
    assert Path(found["config"], "config.yaml").is_file()
    assert Path(found["plugin"]).resolve().is_relative_to(site), found
    assert [Path(p).resolve() for p in found["plugin_config"]] == [Path(found["plugin"]).parent.resolve() / "conf"]


def _result(cwd: Path):
    """The one result of a run in ``cwd`` (read by this process's railfw: checksums verified) and its folder."""
    from railfw import open_result

    [path] = cwd.glob("runs/*/*/result.nc")
    return open_result(path), path.parent


def test_railfw_runs_tracked_from_an_empty_folder(built):
    cwd = _empty(built, "default")
    _run([str(built["venv"] / "bin" / "railfw"), *FAST], cwd=cwd)
    ds, run_dir = _result(cwd)
    assert ds.sizes["frequency"] == 10 and "receptance" in ds
    assert ds.attrs["source_revision"] == "railfw 0.1.0"  # not the checkout's git revision
    assert json.loads(ds.attrs["config"])["rail"]["model"] == "timoshenko"
    assert (run_dir / "result.png").is_file() and (run_dir / ".hydra" / "config.yaml").is_file()
    assert (cwd / "runs" / "mlflow.db").is_file()


def test_a_thesis_preset_runs_from_an_empty_folder(built):
    cwd = _empty(built, "fig2_12")
    _run([str(built["venv"] / "bin" / "railfw"), "+experiment=thesis/fig2_12", *FAST, "tracking.enabled=false"],
         cwd=cwd)
    ds, _ = _result(cwd)
    config = json.loads(ds.attrs["config"])
    assert config["rail"]["model"] == "double_timoshenko" and config["track"]["num_supports"] == 80
    assert ds.sizes["frequency"] == 10 and "receptance" in ds and ds.attrs["study"] == "excitation_comparison"
    assert not (cwd / "runs" / "mlflow.db").exists()


def test_the_plugins_config_group_reaches_hydra(built):
    cwd = _empty(built, "plugin")
    railfw = str(built["venv"] / "bin" / "railfw")
    _run([railfw, "rail=euler_bernoulli", *FAST, "tracking.enabled=false"], cwd=cwd)
    ds, _ = _result(cwd)
    rail = json.loads(ds.attrs["config"])["rail"]
    assert rail["model"] == "euler_bernoulli" and rail["second_moment"] == 30.55e-6 and "G" not in rail
    assert "railfw-euler-bernoulli" in json.loads(ds.attrs["plugins"])
    refused = _run([railfw, "rail=euler_bernouli", *FAST, "tracking.enabled=false"], cwd=cwd, check=False)
    assert refused.returncode == 2, refused.stderr
    [line] = refused.stderr.strip().splitlines()
    assert "did you mean euler_bernoulli?" in line and "ch5_timoshenko" in line
    info = _run([railfw, "--info", "searchpath"], cwd=cwd).stdout
    assert "railfw.config:railfw-euler-bernoulli:euler_bernoulli" in info


def test_railfw_plugins_lists_the_installed_plugins(built):
    out = _run([str(built["venv"] / "bin" / "railfw-plugins")], cwd=_empty(built, "plugins")).stdout
    assert "railfw-euler-bernoulli: railfw_euler_bernoulli.rail:EulerBernoulliRail" in out
    assert re.search(r"\[railfw: railfw\.[\w.]+:TimoshenkoRail\]", out), out  # the wheel's built-ins
    assert "not installed" not in out  # the wheel knows no checkout's plugins/ folder
