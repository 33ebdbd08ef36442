"""The ``preload`` study: Dataset schema, load balance, summary, plot, bad input; thesis presets tab4_3-tab4_6."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

import railfw
from railfw.api import compose
from railfw.errors import ConfigError
from railfw.results.netcdf import validate_dataset
from railfw.results.plots import plot_result
from railfw.studies.preload import PreloadStudy

ROOT = Path(__file__).resolve().parents[2]


def _plain(*overrides):
    return OmegaConf.to_container(compose(["study=preload", *overrides]), resolve=True)


def _run(*overrides):
    return PreloadStudy().run(_plain(*overrides))


def test_registered_in_pyproject():
    eps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"]["railfw.studies"]
    assert eps["preload"] == "railfw.studies.preload:PreloadStudy"


def test_single_wheel_dataset():
    ds = _run("vehicle=single_75kN")
    validate_dataset(ds)
    assert ds["deflection"].dims == ("ballast_class", "position")
    assert ds["pad_preload"].dims == ("ballast_class", "excitation", "support")
    assert ds["support_position"].dims == ("excitation", "support")
    assert ds["equivalent_modulus"].attrs["units"] == "N/m^2"
    assert abs(ds["load_balance"].item() - 1) < 0.005  # converged default L = 8 m
    u = ds["deflection"].values[0]
    assert 1.28e-3 < u.max() < 1.32e-3 and ds["position"].values[np.argmax(u)] == pytest.approx(0, abs=0.01)
    np.testing.assert_allclose(ds["equivalent_modulus"].item(), 30.36e6, rtol=0.01)  # docs/theory/preload.md 7
    metrics = PreloadStudy().summary(ds)
    assert metrics["linear_modulus"] == metrics["equivalent_modulus"]  # study.linear_modulus=fit
    assert 150e6 < metrics["pad_stiffness_under_wheel"] < 190e6
    assert metrics["load_balance"] == pytest.approx(ds["load_balance"].item())


def test_four_wheels_exact_and_equivalent_linear():
    exact = _run("vehicle=wagon", "track.preload.domain_length=6.0")
    linear = _run("vehicle=wagon", "track.preload.domain_length=6.0", "track.preload.method=equivalent_linear")
    assert abs(exact["load_balance"].item() - 1) < 0.005
    assert 0.95 < linear["load_balance"].item() < 0.97  # about 96 % (docs/theory/preload.md 8)
    z = exact["support_position"].values[0]
    near = np.abs(z) <= 4.2
    diff = np.abs(exact["pad_preload"].values[0, 0] - linear["pad_preload"].values[0, 0])[near]
    assert diff.max() < 1.6e3


def test_summary_prefixes_several_cases_and_plot(tmp_path):
    ds = _run("vehicle=single_75kN", "study.ballast_classes=[soft,stiff]", "study.excitations=[sleeper,midspan]")
    assert ds.sizes["ballast_class"] == 2 and ds.sizes["excitation"] == 2
    metrics = PreloadStudy().summary(ds)
    assert metrics["stiff_sleeper_pad_stiffness_under_wheel"] > metrics["soft_sleeper_pad_stiffness_under_wheel"]
    path = plot_result(ds, tmp_path / "preload.png")
    assert path.stat().st_size > 10_000


@pytest.mark.parametrize(("overrides", "key"), [
    ([], "vehicle.wheel_loads"),  # no wheels
    (["vehicle=single_75kN", "study.ballast_classes=[hard]"], "study.ballast_classes"),
    (["vehicle=single_75kN", "study.excitations=sleeper"], "study.excitations"),
    (["vehicle=single_75kN", "+study.wheel=1"], "study.wheel"),
    (["vehicle=single_75kN", "study.linear_modulus=mean"], "study.linear_modulus"),
    (["vehicle.wheel_positions=[0.0]", "vehicle.wheel_loads=[-1e4]"], "vehicle.wheel_loads"),
])
def test_bad_input_is_refused_before_computing(overrides, key):
    with pytest.raises(ConfigError) as err:
        railfw.prepare(_plain(*overrides))  # validated once, then the study's own checks
    assert err.value.key == key


# --- thesis presets: Tables 4.3-4.6 ---------------------------------------------------------------------

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "kernels"))  # also when run without tests/kernels
from test_preload_kernels import TABLES  # noqa: E402  (the thesis table data, with the Table 4.3 correction)

PRESET_LOADS = {"tab4_3": 75e3, "tab4_4": 125e3, "tab4_5": 75e3, "tab4_6": 125e3}
ROWS = {"sleeper": ("above", np.arange(6)), "midspan": ("mid", np.arange(1, 7))}


@pytest.fixture(scope="module")
def table_datasets():
    return {name: PreloadStudy().run(OmegaConf.to_container(compose([f"+experiment=thesis/{name}"]), resolve=True))
            for name in ("tab4_3", "tab4_4")}  # tab4_5 / tab4_6 compose to the same configs (checked below)


def _entries(ds, load, quantities):
    """(ours, thesis) for every table entry of ``quantities`` (in kN and MN/m)."""
    ours, thesis = [], []
    scale = {"pad": ("pad_preload", 1e3), "ballast": ("ballast_preload", 1e3),
             "pad_dyn": ("pad_stiffness", 1e6), "ballast_dyn": ("ballast_stiffness", 1e6)}
    for quantity in quantities:
        var, unit = scale[quantity]
        for exc, (where, rows) in ROWS.items():
            for cls in ("soft", "medium", "stiff"):
                ours.append(ds[var].sel(ballast_class=cls, excitation=exc, support=rows).values / unit)
                thesis.append(TABLES[load][where][quantity][cls])
    return np.concatenate(ours), np.concatenate(thesis)


def test_table_presets_describe_one_case_each():
    for name, load in PRESET_LOADS.items():
        cfg = OmegaConf.to_container(compose([f"+experiment=thesis/{name}"]), resolve=True)
        assert cfg["study"]["name"] == "preload" and cfg["vehicle"]["wheel_loads"] == [load]
        assert cfg["track"]["preload"]["domain_length"] == 4.0
        assert cfg["study"]["ballast_classes"] == ["soft", "medium", "stiff"]


@pytest.mark.parametrize(("name", "load"), [("tab4_3", 75e3), ("tab4_4", 125e3)])
def test_tables_4_3_4_4_pad_preloads_within_1kN(table_datasets, name, load):
    ours, thesis = _entries(table_datasets[name], load, ["pad", "ballast"])
    assert ours.size == 72
    assert np.max(np.abs(ours - thesis)) < 1.0


@pytest.mark.parametrize(("name", "load"), [("tab4_5", 75e3), ("tab4_6", 125e3)])
def test_tables_4_5_4_6_dynamic_stiffness(table_datasets, name, load):
    ds = table_datasets["tab4_3" if load == 75e3 else "tab4_4"]
    ours, thesis = _entries(ds, load, ["pad_dyn", "ballast_dyn"])
    error = np.abs(ours / thesis - 1)
    assert ours.size == 72
    assert error.max() < 0.07 and np.median(error) < 0.01
