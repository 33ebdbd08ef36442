"""Radiation plugins: rail cylinder model, sleeper piston (eq. 8.7-8.8) with grouping, tables, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import h2vp, hankel2

from railfw import registry
from railfw.errors import ConfigError, ModelDomainError
from railfw.interfaces import RadiationModel
from railfw.kernels.radiation import (
    cylinder_efficiency,
    group_size,
    grouping_frequency,
    piston_cutoff,
    rail_power_per_velocity,
    sleeper_efficiency,
)
from railfw.registry import build_plugin

RHO, C = 1.21, 343.0
B, L_S, D = 0.2, 1.25, 0.6


def build(node, prefix="study.radiation.rail"):
    return build_plugin("radiation", node, prefix, RadiationModel)


def test_plugins_register_through_the_entry_points():
    assert {"cylinder", "sleeper_piston", "tabulated"} <= set(registry.available("radiation"))
    for name in ("cylinder", "sleeper_piston", "tabulated"):
        cls = registry.load("railfw.radiation", name)
        assert issubclass(cls, RadiationModel) and cls.name == name and cls.description
    assert registry.load("radiation", "cylinder").applies_to == ("rail",)
    assert registry.load("radiation", "sleeper_piston").applies_to == ("sleeper",)


def eq_8_7(frequency, length_of_track, mean_square, rho=RHO, c=C, b=B, l=L_S, d=D):
    """Thesis eq. 8.7 with eq. 8.8, written out independently."""
    f_cs = c / np.sqrt(2 * np.pi * b * l)
    return rho * c * b * l * length_of_track * mean_square / d / (1 + (f_cs / frequency) ** 2)


def test_sleeper_piston_equals_eq_8_7_above_the_grouping_frequency():
    model = build({"model": "sleeper_piston"}, "study.radiation.sleeper")
    assert model.cutoff == pytest.approx(273.67, abs=0.01)
    assert model.grouping_frequency == pytest.approx(C / (2 * D))
    f = np.geomspace(model.grouping_frequency, 10000.0, 40)
    wagon, msv = 19.8, 1e-6  # m of track, (m/s)^2
    sleepers = wagon / D
    np.testing.assert_allclose(model.sound_power_per_velocity(f) * msv * sleepers, eq_8_7(f, wagon, msv), rtol=1e-12)
    # without grouping: eq. 8.7 at every frequency
    single = build({"model": "sleeper_piston", "grouping": False}, "study.radiation.sleeper")
    f_all = np.geomspace(20.0, 10000.0, 50)
    np.testing.assert_allclose(single.sound_power_per_velocity(f_all) * sleepers, eq_8_7(f_all, wagon, 1.0), rtol=1e-12)


def test_sleeper_grouping_below_half_a_wavelength():
    fg = grouping_frequency(D)
    f = np.array([fg / 4, fg / 3, fg / 2])  # 4, 3, 2 sleepers within half a wavelength
    assert group_size(f, D) == pytest.approx([4.0, 3.0, 2.0])
    # N sleepers radiate as one piston of area N b l; the power is shared by the N sleepers
    for n, fi in zip((4, 3, 2), f, strict=True):
        assert sleeper_efficiency(fi, B, L_S, D) == pytest.approx(sleeper_efficiency(fi, B, n * L_S), rel=1e-12)
    grouped, single = sleeper_efficiency(f, B, L_S, D), sleeper_efficiency(f, B, L_S)
    assert np.all(grouped > single)
    # low frequency: a single piston rises as f^2, the group as f (N ~ 1/f)
    low = np.array([5.0, 10.0])
    assert np.diff(np.log(sleeper_efficiency(low, B, L_S))) / np.log(2) == pytest.approx(2.0, abs=0.01)
    lower = low / 10
    assert np.diff(np.log(sleeper_efficiency(lower, B, L_S, D))) / np.log(2) == pytest.approx(1.0, abs=0.01)
    # continuous across the grouping frequency
    assert sleeper_efficiency(fg * (1 - 1e-9), B, L_S, D) == pytest.approx(sleeper_efficiency(fg, B, L_S), rel=1e-6)


def test_cylinder_efficiency_dipole_rises_as_ka_cubed_and_tends_to_one():
    ka = np.array([1e-3, 2e-3])
    sigma1 = cylinder_efficiency(ka, 1)
    assert sigma1 == pytest.approx(np.pi / 2 * ka**3, rel=1e-4)
    assert np.diff(np.log(sigma1))[0] / np.log(2) == pytest.approx(3.0, abs=1e-3)
    sigma0 = cylinder_efficiency(ka, 0)
    assert np.diff(np.log(sigma0))[0] / np.log(2) == pytest.approx(1.0, abs=2e-3)  # monopole: ~ ka
    high = np.array([50.0, 200.0, 1000.0])
    for order in (0, 1):
        assert cylinder_efficiency(high, order) == pytest.approx(1.0, abs=3e-3)
    assert abs(cylinder_efficiency(1000.0, 1) - 1) < abs(cylinder_efficiency(50.0, 1) - 1)


@pytest.mark.parametrize("order", [0, 1])
def test_cylinder_efficiency_equals_the_surface_pressure_power(order):
    # sigma = Re(p v*) / (rho c |v|^2) at the surface: p = -i rho c V H_n(ka) / H_n'(ka) (exp(+i w t))
    ka = np.geomspace(0.05, 30, 25)
    surface = np.real(-1j * hankel2(order, ka) / h2vp(order, ka))
    np.testing.assert_allclose(cylinder_efficiency(ka, order), surface, rtol=1e-10)


def test_rail_cylinder_plugin_limits_and_air_properties():
    model = build({"model": "cylinder", "radius": 0.08})
    low, high = np.array([5.0, 10.0]), np.array([2e5])
    p_low = model.sound_power_per_velocity(low)
    assert np.diff(np.log(p_low))[0] / np.log(2) == pytest.approx(3.0, abs=0.01)  # dipole: f^3
    assert model.sound_power_per_velocity(high) == pytest.approx(RHO * C * np.pi * 0.08, rel=1e-3)
    wide = build({"model": "cylinder", "radius": 0.08, "perimeter": 0.4})
    assert wide.sound_power_per_velocity(high) == pytest.approx(RHO * C * 0.4, rel=1e-3)
    mixed = build({"model": "cylinder", "radius": 0.08, "monopole_fraction": 0.25})
    f = np.array([100.0, 1000.0])
    ka = 2 * np.pi * f * 0.08 / C
    expected = RHO * C * np.pi * 0.08 * (0.75 * cylinder_efficiency(ka, 1) + 0.25 * cylinder_efficiency(ka, 0))
    np.testing.assert_allclose(mixed.sound_power_per_velocity(f), expected, rtol=1e-12)
    dense = build({"model": "cylinder", "radius": 0.08, "air_density": 1.5 * RHO})
    np.testing.assert_allclose(dense.sound_power_per_velocity(f), 1.5 * model.sound_power_per_velocity(f), rtol=1e-12)
    slow = build({"model": "cylinder", "radius": 0.08, "sound_speed": 300.0})
    np.testing.assert_allclose(slow.sound_power_per_velocity(f),
                               rail_power_per_velocity(f, 0.08, sound_speed=300.0), rtol=1e-12)
    assert piston_cutoff(B * L_S, 300.0) == pytest.approx(300.0 / np.sqrt(2 * np.pi * B * L_S))


def test_tabulated_radiation_lists_csv_and_velocity_reference(tmp_path):
    freq = [50.0, 100.0, 200.0, 400.0]
    levels = [100.0, 110.0, 120.0, 125.0]
    rms = build({"model": "tabulated", "frequencies": freq, "levels": levels})
    peak = build({"model": "tabulated", "frequencies": freq, "levels": levels, "velocity": "peak"})
    f = np.array(freq)
    np.testing.assert_allclose(rms.sound_power_per_velocity(f), 1e-12 * 10 ** (np.array(levels) / 10), rtol=1e-12)
    # 1 m/s amplitude is 0.5 (m/s)^2 mean square: twice the power per unit mean square
    np.testing.assert_allclose(peak.sound_power_per_velocity(f), 2 * rms.sound_power_per_velocity(f), rtol=1e-12)
    assert rms.sound_power_per_velocity(np.sqrt(100.0 * 200.0)) == pytest.approx(1e-12 * 10 ** 11.5)
    powers = build({"model": "tabulated", "frequencies": freq, "powers": list(1e-12 * 10 ** (np.array(levels) / 10))})
    np.testing.assert_allclose(powers.sound_power_per_velocity(f), rms.sound_power_per_velocity(f), rtol=1e-12)
    file = tmp_path / "rail.csv"
    file.write_text("frequency_hz,level_db\n" + "".join(f"{a},{b}\n" for a, b in zip(freq, levels, strict=True)))
    from_file = build({"model": "tabulated", "file": str(file), "component": "sleeper"})
    assert from_file.component == "sleeper"
    np.testing.assert_allclose(from_file.sound_power_per_velocity(f), rms.sound_power_per_velocity(f), rtol=1e-12)
    # half a band beyond the table is accepted (end value held), further is refused
    assert rms.sound_power_per_velocity(np.array([45.0])) == pytest.approx(1e-2)
    with pytest.raises(ModelDomainError, match="covers 50-400 Hz"):
        rms.sound_power_per_velocity(np.array([40.0, 100.0]))


@pytest.mark.parametrize(
    ("node", "key"),
    [
        ({"model": "tabulated", "frequencies": [100.0, 50.0], "levels": [1.0, 2.0]}, "frequencies"),
        ({"model": "tabulated", "frequencies": [50.0, 100.0], "levels": [1.0, float("nan")]}, "levels"),
        ({"model": "tabulated", "frequencies": [50.0, 100.0], "levels": [1.0]}, "levels"),
        ({"model": "tabulated", "frequencies": [50.0, 100.0]}, "levels"),
        ({"model": "tabulated", "frequencies": [50.0, 100.0], "powers": [1.0, -1.0]}, "powers"),
        ({"model": "tabulated", "frequencies": [50.0, 100.0], "levels": [1.0, 2.0], "velocity": "amplitude"},
         "velocity"),
        ({"model": "cylinder", "radius": -0.08}, "radius"),
        ({"model": "cylinder", "radius": 80.0}, "radius"),  # mm as m
        ({"model": "cylinder", "radius": float("nan")}, "radius"),
        ({"model": "cylinder", "monopole_fraction": 1.5}, "monopole_fraction"),
        ({"model": "cylinder", "radius": 0.08, "radus": 0.08}, "radus"),
        ({"model": "cylinder", "sound_speed": -343.0}, "sound_speed"),
        ({"model": "cylinder", "air_density": 1210.0}, "air_density"),
        ({"model": "sleeper_piston", "spacing": 600.0}, "spacing"),
        ({"model": "sleeper_piston", "grouping": "yes"}, "grouping"),
        ({"model": "sleeper_piston", "width": 0.0}, "width"),
        ({"model": "piston"}, "model"),
        ({"model": 3}, "model"),
    ],
)
def test_bad_input_names_the_key(node, key):
    with pytest.raises(ConfigError) as info:
        build(node)
    assert info.value.key == f"study.radiation.rail.{key}"


def test_csv_errors_name_the_file_key(tmp_path):
    texts = ("frequency,level\n50,1\n100,2\n", "frequency_hz,level_db\n50,1\n", "frequency_hz,level_db\n50,x\n100,2\n")
    for text in texts:
        file = tmp_path / "r.csv"
        file.write_text(text)
        with pytest.raises(ConfigError) as info:
            build({"model": "tabulated", "file": str(file)})
        assert info.value.key == "study.radiation.rail.file"
    with pytest.raises(ConfigError, match="no such file"):
        build({"model": "tabulated", "file": str(tmp_path / "missing.csv")})
