"""The example input files (examples/, docs/examples/calibration/) with the commands and API calls the docs give
for them, on small grids; the README's Python API block and examples/api_quickstart.py run as written."""

from __future__ import annotations

import os
import re
import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw import registry
from railfw.interfaces import RoughnessModel
from railfw.registry import build_plugin
from railfw.results.netcdf import save_result

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
CALIBRATION = ROOT / "docs" / "examples" / "calibration"
SMALL = ["n_jobs=1", "study.tdr=false", "frequency.start=50", "frequency.stop=1500", "frequency.num=60"]


@pytest.fixture(autouse=True)
def _in_the_checkout(monkeypatch):
    """The docs' commands name the files relative to the checkout."""
    monkeypatch.chdir(ROOT)


def test_examples_are_what_the_script_writes(tmp_path):
    """examples/*.csv are the output of examples/make_examples.py (seed 0), so they can be made again."""
    make = runpy.run_path(str(EXAMPLES / "make_examples.py"))
    for name, path in make["write"](tmp_path).items():
        assert path.read_text() == (EXAMPLES / name).read_text(), name


def test_survey_layout():
    """``railfw track.layout=file track.layout_file=examples/survey.csv``: 40 surveyed supports."""
    layout = ["track.layout=file", "track.layout_file=examples/survey.csv"]
    ds = railfw.run_study(railfw.compose([*SMALL, *layout]))
    uniform = railfw.run_study(railfw.compose(SMALL))
    ratio_db = 20 * np.log10(np.abs(ds["receptance"].values / uniform["receptance"].values))
    # the same track on average (N(0, 2 cm) spacing, scattered pads and ballast): the levels stay close,
    # yet the surveyed support values do change them
    assert np.max(np.abs(ratio_db)) < 4.0
    assert np.max(np.abs(ratio_db)) > 0.05
    prepared = railfw.prepare(railfw.compose([*SMALL, *layout]))
    assert prepared.plan.problem.positions.size >= 40


def test_survey_layout_on_the_command_line(tmp_path):
    """The documented command, as a user types it (tracking off, a small grid)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    proc = subprocess.run([sys.executable, "-m", "railfw", "track.layout=file", "track.layout_file=examples/survey.csv",
                           "tracking.enabled=false", *SMALL], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    result = next((tmp_path / "runs").rglob("result.nc"))
    assert railfw.open_result(result)["receptance"].sizes["frequency"] == 60


def test_wheel_modes_are_the_simple_wheel():
    """examples/wheel_modes.csv (rigid body + residual mode) is the simple wheel below 1.5 kHz to 3 % of its
    spring's flexibility 1/K_M (relative errors are meaningless at its zero, 430 Hz)."""
    omega = 2 * np.pi * np.linspace(50.0, 1500.0, 200)
    modal = registry.load("wheels", "modal")({"modes_file": "examples/wheel_modes.csv"}).receptance(omega)
    simple = registry.load("wheels", "simple")({"mass": 600.0, "modal_stiffness": 4.39e9}).receptance(omega)
    error = np.abs(modal - simple) * 4.39e9
    assert error.max() < 0.03
    assert error.max() > 1e-4  # a real approximation, not the same formula


def test_wheel_modes_on_the_wagon():
    """``railfw vehicle=wagon vehicle.wheel.model=modal vehicle.wheel.modes_file=examples/wheel_modes.csv``."""
    modal = railfw.run_study(railfw.compose([*SMALL, "vehicle=wagon", "vehicle.wheel.model=modal",
                                             "vehicle.wheel.modes_file=examples/wheel_modes.csv"]))
    simple = railfw.run_study(railfw.compose([*SMALL, "vehicle=wagon"]))
    np.testing.assert_allclose(np.abs(modal["receptance"].values), np.abs(simple["receptance"].values), rtol=0.03)


def test_pad_table_file_is_the_medium_pad():
    """``track.preload.pad_table_file=examples/pad_table.csv`` gives the medium pad preset's table."""
    base = ["study=preload", "vehicle=single_75kN"]
    from_file = railfw.run_study(railfw.compose([*base, "track.preload.pad_table_file=examples/pad_table.csv"]))
    preset = railfw.run_study(railfw.compose([*base, "+track/preload=medium_pad"]))
    np.testing.assert_allclose(from_file["pad_stiffness"].values, preset["pad_stiffness"].values, rtol=1e-9)
    under = float(from_file["pad_stiffness"].sel(support=0).max())
    assert 300e6 < under < 700e6  # stiffer under the 75 kN wheel than the 270 MN/m unloaded pad


def test_roughness_and_radiation_files_in_train_noise():
    """Tabulated rail roughness and rail radiation from examples/ against the models they were made from
    (CNOSSOS-EU M with 1 dB scatter, the cylinder): the A-weighted levels agree within 0.3 dB."""
    base = ["study=train_noise", "solver.far_field=free", "n_jobs=1", "study.bands=[250,2000]", "frequency.start=200",
            "frequency.stop=2300", "frequency.num=120", "frequency.spacing=log", "track.num_supports=90"]
    models = railfw.run_study(railfw.compose([*base, "study.roughness.rail.model=cnossos_rail",
                                              "+study.roughness.rail.condition=M"]))
    files = railfw.run_study(railfw.compose([
        *base, "~study.roughness.rail", "+study.roughness.rail={model: tabulated, file: examples/rail_roughness.csv}",
        "~study.radiation.rail", "+study.radiation.rail={model: tabulated, file: examples/rail_radiation.csv}"]))
    study = railfw.prepare(railfw.compose(base)).study
    ours, reference = study.summary(files), study.summary(models)
    for key in ("sound_power_level_a_rail", "sound_power_level_a_sleeper"):
        assert abs(ours[key] - reference[key]) < 0.3, key
        assert 90 < ours[key] < 140, key  # dB(A) re 1e-12 W over a wagon length


def test_roughness_file_levels():
    table = build_plugin("roughness", {"model": "tabulated", "file": "examples/rail_roughness.csv"}, "roughness.rail",
                         RoughnessModel)
    model = build_plugin("roughness", {"model": "cnossos_rail", "condition": "M"}, "roughness.rail", RoughnessModel)
    wavelength = np.loadtxt(EXAMPLES / "rail_roughness.csv", delimiter=",", skiprows=2)[:, 0]
    scatter = table.spectrum(wavelength) - model.spectrum(wavelength)
    assert np.max(np.abs(scatter)) < 3.5 and abs(scatter.mean()) < 0.6  # 1 dB sd about the spectrum


def test_calibration_data_at_its_own_frequencies():
    """``frequency.file=docs/examples/calibration/midspan.csv``: the chapter 5 track with the values the data
    were made with reproduces the measurement at its 300 points within its 0.5 dB error."""
    truth = ["track.pad.stiffness=2e8", "track.pad.loss_factor=0.2", "track.ballast.stiffness=8e7",
             "track.ballast.loss_factor=1.0"]
    ds = railfw.run_study(railfw.compose(["n_jobs=1", "study.tdr=false", "study.positions=[]", *truth,
                                          "frequency.file=docs/examples/calibration/midspan.csv"]))
    measured = np.loadtxt(CALIBRATION / "midspan.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(ds["frequency"].values, measured[:, 0])
    error_db = 20 * np.log10(np.abs(ds["receptance"].values) / np.abs(measured[:, 1] + 1j * measured[:, 2]))
    assert 0.35 < np.sqrt(np.mean(error_db**2)) < 0.65


def _readme_python_api() -> str:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Python API", 1)[1]
    return re.search(r"```python\n(.*?)```", section, flags=re.S).group(1)


def test_readme_api_block_runs(tmp_path):
    """README.md's Python API block, executed; its placeholder run folder is a result saved here."""
    code = _readme_python_api()
    assert "railfw.compose" in code and "railfw.run_study" in code
    saved = save_result(railfw.run_study(railfw.compose(SMALL)), tmp_path / "result.nc")
    code = code.replace("runs/<date>/<time>/result.nc", str(saved))
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102 - the project's own documentation
    assert namespace["ds"]["receptance"].sizes["frequency"] == 60
    assert namespace["prepared"].name == "receptance"


def test_api_quickstart_runs_as_written(capsys):
    runpy.run_path(str(EXAMPLES / "api_quickstart.py"), run_name="__main__")
    out = capsys.readouterr().out
    first = float(re.search(r"at 1000 Hz: (\S+) m/N", out).group(1))
    assert 1e-10 < first < 1e-8
    assert "reopened: 4951 frequencies" in out


def _documented_commands() -> list[list[str]]:
    """Every `railfw ...` command of examples/README.md's table, split as a shell would."""
    import shlex

    text = (EXAMPLES / "README.md").read_text()
    return [shlex.split(cmd)[1:] for cmd in re.findall(r"`(railfw [^`]+)`", text)]


def test_every_command_of_the_examples_readme_runs_as_written(tmp_path):
    """Each documented command, untouched but for tracking off and one process; all in one railfw call
    per command (the train-noise ones on their documented grid)."""
    commands = _documented_commands()
    assert len(commands) >= 6
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    started = [subprocess.Popen([sys.executable, "-m", "railfw", *args, "tracking.enabled=false", "n_jobs=1"],
                                cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
               for args in commands]
    for args, proc in zip(commands, started, strict=True):
        out, _ = proc.communicate(timeout=300)
        assert proc.returncode == 0, (args, out[-2000:])
