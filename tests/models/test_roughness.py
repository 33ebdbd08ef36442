"""Roughness plugins: tables, standard spectra, f = v / lambda, energy sum, contact filters, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import j1

from railfw import registry
from railfw.errors import ConfigError
from railfw.interfaces import RoughnessModel
from railfw.kernels.roughness import (
    combine_levels,
    filter_correlated,
    filter_isotropic,
    frequency_of,
    hertz_contact_radius,
    interpolate_levels,
    wavelength_of,
)
from railfw.models.roughness.combined import roughness_from_config
from railfw.models.roughness.standard import CNOSSOS_WHEEL, ISO3095_LIMIT, ISO3095_WAVELENGTHS

P = "study.roughness"
TABLE = {"model": "tabulated", "wavelengths": [0.01, 0.02, 0.05, 0.1, 0.2], "levels": [-5.0, 0.0, 5.0, 10.0, 12.0]}


def build(**node):
    return roughness_from_config(node, P)


def test_plugins_register_through_the_entry_points():
    assert {"tabulated", "iso3095_limit", "cnossos_wheel", "cnossos_rail"} <= set(registry.available("roughness"))
    for name in ("tabulated", "iso3095_limit", "cnossos_wheel", "cnossos_rail"):
        cls = registry.load("railfw.roughness", name)
        assert issubclass(cls, RoughnessModel) and cls.name == name and cls.description


def test_frequency_is_speed_over_wavelength():
    assert frequency_of(0.05, 40.0) == pytest.approx(800.0)
    assert wavelength_of(800.0, 40.0) == pytest.approx(0.05)
    r = build(rail=TABLE)
    speed = 40.0
    freq = speed / np.array(TABLE["wavelengths"])
    # a band centre mapping onto a table wavelength gets exactly the table level
    np.testing.assert_allclose(r.levels(freq, speed), TABLE["levels"], atol=1e-12)
    # doubling the speed moves the spectrum up by an octave
    f = np.array([250.0, 500.0, 1000.0])
    np.testing.assert_allclose(r.levels(2 * f, 2 * speed), r.levels(f, speed), atol=1e-12)


def test_interpolation_is_linear_in_db_over_log_wavelength_and_holds_the_ends():
    lam, lev = np.array(TABLE["wavelengths"]), np.array(TABLE["levels"])
    mid = np.sqrt(0.05 * 0.1)
    assert interpolate_levels(lam, lev, mid) == pytest.approx(7.5)
    assert interpolate_levels(lam, lev, [0.001, 2.0]) == pytest.approx([-5.0, 12.0])


def test_wheel_and_rail_roughness_add_as_energies():
    assert combine_levels(10.0, 10.0) == pytest.approx(10 + 10 * np.log10(2))
    wheel = dict(TABLE, levels=[0.0, 3.0, 6.0, 2.0, -4.0])
    both, rail_only, wheel_only = build(wheel=wheel, rail=TABLE), build(rail=TABLE), build(wheel=wheel)
    lam = np.geomspace(0.008, 0.3, 17)
    rail_db, wheel_db = rail_only.wavelength_levels(lam), wheel_only.wavelength_levels(lam)
    expected = 10 * np.log10(10 ** (rail_db / 10) + 10 ** (wheel_db / 10))
    np.testing.assert_allclose(both.wavelength_levels(lam), expected, atol=1e-12)
    assert np.all(both.wavelength_levels(lam) >= np.maximum(rail_only.wavelength_levels(lam),
                                                              wheel_only.wavelength_levels(lam)))
    # the band amplitude: 0 dB is 1 um rms
    assert build(rail=dict(TABLE, levels=[0.0] * 5)).amplitude([1000.0], 30.0) == pytest.approx([1e-6])


def test_iso3095_limit_and_cnossos_wheel_numbers():
    iso = build(rail={"model": "iso3095_limit"}).rail
    assert iso.spectrum(np.array([0.4, 0.1, 0.05, 0.0315, 0.02, 0.00315])) == pytest.approx(
        [17.1, 4.9, -1.1, -5.0, -6.2, -11.0])
    assert iso.spectrum(np.array([1.0, 0.001])) == pytest.approx([17.1, -11.0])  # held beyond the ends
    assert len(ISO3095_LIMIT) == len(ISO3095_WAVELENGTHS) == 22
    wheel = build(wheel={"model": "cnossos_wheel"}).wheel
    assert wheel.brake == "cast_iron"
    # cast-iron block-braked wheels: the peak near 5 cm
    assert wheel.spectrum(np.array([0.05, 0.04, 0.1, 0.01])) == pytest.approx([11.1, 11.0, 2.6, 0.2])
    assert len(CNOSSOS_WHEEL["cast_iron"]) == 32
    disc = build(wheel={"model": "cnossos_wheel", "brake": "disc", "offset": 3.0}).wheel
    assert disc.spectrum(np.array([0.05, 0.02])) == pytest.approx([-1.6 + 3.0, -8.6 + 3.0])
    rail_m = build(rail={"model": "cnossos_rail"}).rail
    assert rail_m.spectrum(np.array([2.0, 0.05])) == pytest.approx([35.0, -0.2])
    rail_e = build(rail={"model": "cnossos_rail", "condition": "E"}).rail
    lam = ISO3095_WAVELENGTHS
    np.testing.assert_allclose(rail_e.spectrum(lam), iso.spectrum(lam), atol=1e-12)  # E is the ISO 3095 limit


def test_correlated_contact_filter_is_the_disk_transform():
    x = np.array([1e-4, 0.5, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(filter_correlated(x), (2 * j1(x) / x) ** 2, rtol=1e-12)
    assert filter_correlated(1.0) == pytest.approx(0.774578, rel=1e-5)


@pytest.mark.parametrize("ka", [0.3, 1.0, 2.5, 8.0])
def test_isotropic_contact_filter_equals_the_transverse_wavenumber_integral(ka):
    n = 3.0  # 1-D spectrum ~ k^-3: isotropic 2-D spectrum ~ K^-4; integrate over the transverse wavenumber q (k = 1)

    def disk(q):
        x = ka * np.hypot(1.0, q)
        return (2 * j1(x) / x) ** 2

    num = quad(lambda q: (1 + q * q) ** (-(n + 1) / 2) * disk(q), 0, np.inf, limit=400)[0]
    den = quad(lambda q: (1 + q * q) ** (-(n + 1) / 2), 0, np.inf)[0]
    assert filter_isotropic(ka, n) == pytest.approx(num / den, rel=2e-4)


def test_contact_filters_pass_long_wavelengths_and_attenuate_short_ones():
    ka = np.array([1e-3, 0.1, 1.0, 3.0, 10.0])
    for gain in (filter_correlated(ka), filter_isotropic(ka)):
        assert gain[0] == pytest.approx(1.0, abs=1e-5)
        assert np.all(gain <= 1.0 + 1e-12) and gain[-1] < 1e-3
    # in the spectrum: 10 lg |H(2 pi f a / v)|^2 is added
    radius, speed, f = 0.005, 30.0, np.array([100.0, 1000.0, 3000.0])
    plain = build(rail=TABLE)
    filtered = build(rail=TABLE, contact_filter={"model": "correlated", "radius": radius})
    ka = 2 * np.pi * f * radius / speed
    np.testing.assert_allclose(filtered.levels(f, speed) - plain.levels(f, speed),
                               10 * np.log10(filter_correlated(ka)), atol=1e-12)


def test_hertz_contact_radius():
    # a 920 mm wheel on a 300 mm rail crown at 75 kN: about 5.7 mm; a ~ P^(1/3)
    assert hertz_contact_radius(75e3) == pytest.approx(5.66e-3, rel=5e-3)
    assert hertz_contact_radius(8 * 75e3) / hertz_contact_radius(75e3) == pytest.approx(2.0)
    # two equal radii R: the Hertz sphere-on-plane radius (3 P R / (4 E*))^(1/3)
    e_star = 2.1e11 / (2 * (1 - 0.09))
    assert hertz_contact_radius(1e4, 0.5, 0.5) == pytest.approx((3 * 1e4 * 0.5 / (4 * e_star)) ** (1 / 3))


def test_tabulated_from_csv_with_the_unit_in_the_header(tmp_path):
    file = tmp_path / "rough.csv"
    file.write_text("# my rail\nwavelength_cm,level_db\n1,-5\n2,0\n5,5\n10,10\n20,12\n")
    from_file = build(rail={"model": "tabulated", "file": str(file)})
    from_list = build(rail=TABLE)
    lam = np.geomspace(0.005, 0.4, 11)
    np.testing.assert_allclose(from_file.wavelength_levels(lam), from_list.wavelength_levels(lam), atol=1e-12)
    bad = tmp_path / "bad.csv"
    bad.write_text("wavelength,level\n0.01,1\n0.02,2\n")
    with pytest.raises(ConfigError, match="header") as info:
        build(rail={"model": "tabulated", "file": str(bad)})
    assert info.value.key == f"{P}.rail.file"
    nan = tmp_path / "nan.csv"
    nan.write_text("wavelength_m,level_db\n0.01,nan\n0.02,2\n")
    with pytest.raises(ConfigError, match="finite") as info:
        build(rail={"model": "tabulated", "file": str(nan)})
    assert info.value.key == f"{P}.rail.file"


@pytest.mark.parametrize(
    ("node", "key"),
    [
        ({"rail": dict(TABLE, wavelengths=[0.2, 0.1, 0.05, 0.02, 0.01])}, f"{P}.rail.wavelengths"),
        ({"rail": dict(TABLE, wavelengths=[0.01, 0.02, 0.02, 0.1, 0.2])}, f"{P}.rail.wavelengths"),
        ({"rail": dict(TABLE, wavelengths=[1.0, 2.0, 5.0, 10.0, 20.0])}, f"{P}.rail.wavelengths"),  # cm as m
        ({"rail": dict(TABLE, levels=[0.0, float("nan"), 1.0, 2.0, 3.0])}, f"{P}.rail.levels"),
        ({"rail": dict(TABLE, levels=[0.0, 1.0])}, f"{P}.rail.levels"),
        ({"rail": dict(TABLE, levels=[0.0, True, 1.0, 2.0, 3.0])}, f"{P}.rail.levels"),
        ({"rail": {"model": "tabulated"}}, f"{P}.rail.wavelengths"),
        ({"rail": {"model": "iso3059_limit"}}, f"{P}.rail.model"),
        ({"wheel": {"model": None}}, f"{P}.wheel.model"),
        ({"wheel": {"model": "cnossos_wheel", "brake": "sinter"}}, f"{P}.wheel.brake"),
        ({"wheel": {"model": "cnossos_wheel", "ofset": 1.0}}, f"{P}.wheel.ofset"),
        ({"wheel": {"model": "cnossos_wheel", "offset": float("nan")}}, f"{P}.wheel.offset"),
        ({"rail": {"model": "iso3095_limit"}, "contact_filter": {"model": "elliptic"}}, f"{P}.contact_filter.model"),
        ({"rail": {"model": "iso3095_limit"}, "contact_filter": {"model": "correlated", "radius": -0.005}},
         f"{P}.contact_filter.radius"),
        ({"rail": {"model": "iso3095_limit"}, "contact_filter": {"model": "isotropic", "radius": 5.0}},
         f"{P}.contact_filter.radius"),  # mm as m
        ({"rail": {"model": "iso3095_limit"}, "speed": 30.0}, f"{P}.speed"),
        ({}, f"{P}.rail"),
    ],
)
def test_bad_input_names_the_key(node, key):
    with pytest.raises(ConfigError) as info:
        build(**node)
    assert info.value.key == key


@pytest.mark.parametrize("speed", [-30.0, 0.0, float("nan"), 300.0, "fast", True])
def test_bad_speed_names_the_key(speed):
    r = build(rail={"model": "iso3095_limit"})
    with pytest.raises(ConfigError) as info:
        r.levels([1000.0], speed, speed_key="vehicle.speed")
    assert info.value.key == "vehicle.speed"


def test_unknown_model_lists_the_registered_ones():
    with pytest.raises(ConfigError, match="iso3095_limit"):
        build(rail={"model": "iso"})
