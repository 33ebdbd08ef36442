"""Wheel models, contact springs, the wheel attachment law and the ``vehicle.wheel``/``contact`` config.

Numbers: the simple wheel (M_w = 600 kg, K_M = 4.39e9 N/m) has its receptance zero at 430 Hz; with
the contact spring K_H = 1.14e9 N/m, alpha_W + alpha_C = 0 (Z_w infinite, eq. 6.25) at 195.5 Hz; the
Hertz contact stiffness is 1.14e9 N/m at 50 kN and grows as P^(1/3).
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy.optimize import brentq

from railfw import registry
from railfw.api import compose
from railfw.assembly.vehicle import Contact, attachments, vehicle_keys, wheels
from railfw.config import validation
from railfw.errors import ConfigError
from railfw.interfaces import WheelModel
from railfw.kernels.wheels import (
    hertz_stiffness,
    modal_wheel_receptance,
    rigid_wheel_receptance,
    roughness_contact_force,
    simple_wheel_receptance,
    wheel_dynamic_stiffness,
)
from railfw.models.wheels.attachment import WheelAttachmentLaw
from railfw.studies.receptance import ReceptanceStudy
from railfw.studies.roughness import RoughnessResponseStudy

M_W, K_M, K_H = 600.0, 4.39e9, 1.14e9


def _plain(*overrides):
    return OmegaConf.to_container(compose(list(overrides)), resolve=True)


def test_simple_wheel_receptance_is_zero_at_430_hz():
    f0 = brentq(lambda f: simple_wheel_receptance(2 * np.pi * f, M_W, K_M).real, 100.0, 1000.0)
    assert f0 == pytest.approx(430.0, abs=1.0)  # sqrt(K_M / M_w) / 2 pi = 430.5 Hz
    low, high = simple_wheel_receptance(2 * np.pi * np.array([50.0, 5000.0]), M_W, K_M).real
    assert low < 0 < high  # a mass below, a spring above
    assert high == pytest.approx(1 / K_M, rel=0.01)


def test_wheel_and_contact_antiresonance_at_195_5_hz():
    total = lambda f: simple_wheel_receptance(2 * np.pi * f, M_W, K_M).real + 1 / K_H  # noqa: E731
    f1 = brentq(total, 100.0, 400.0)
    assert f1 == pytest.approx(195.5, abs=0.1)
    f = np.linspace(150.0, 250.0, 1001)
    w = 2 * np.pi * f
    z = wheel_dynamic_stiffness(simple_wheel_receptance(w, M_W, K_M), 1 / K_H)
    assert abs(f[np.argmax(np.abs(z))] - 195.5) < 0.2
    # eq. 6.25 in the thesis's explicit form
    explicit = -K_H * K_M * M_W * w**2 / (K_H * K_M - (K_H + K_M) * M_W * w**2)
    np.testing.assert_allclose(z, explicit, rtol=1e-12)


def test_modal_wheel_limits():
    """eq. 6.8 with a rigid-body mode (omega_0 = 0, m_0 = M_w) and one undamped mode (omega_1, m_1 = K_M / omega_1^2).

    alpha_modal - alpha_simple = 1/(m_1 (omega_1^2 - omega^2)) - 1/K_M = (1/K_M) omega^2 / (omega_1^2 - omega^2):
    the simple wheel is the modal wheel below its first elastic mode, to (omega / omega_1)^2.
    """
    w = 2 * np.pi * np.linspace(50.0, 5000.0, 200)
    w1 = 2 * np.pi * 5e5
    modal = modal_wheel_receptance(w, [0.0, w1], [M_W, K_M / w1**2], [0.0, 0.0])
    simple = simple_wheel_receptance(w, M_W, K_M)
    np.testing.assert_allclose(modal - simple, (1 / K_M) * w**2 / (w1**2 - w**2), rtol=1e-6, atol=1e-24)
    np.testing.assert_allclose(modal, simple, rtol=2e-4, atol=1e-16)  # (5 kHz / 500 kHz)^2 = 1e-4
    # the rigid-body mode alone is the rigid wheel, exactly
    np.testing.assert_array_equal(modal_wheel_receptance(w, [0.0], [M_W], [0.0]), rigid_wheel_receptance(w, M_W))
    # a damped mode is passive: Im alpha < 0 (e^{+i omega t})
    damped = modal_wheel_receptance(w, [2 * np.pi * 1000.0], [50.0], [0.01])
    assert np.all(damped.imag < 0)


def test_the_wheel_plugins_follow_their_kernels():
    w = 2 * np.pi * np.array([100.0, 430.0, 2000.0])
    simple = registry.load("wheels", "simple")({"mass": M_W, "modal_stiffness": K_M})
    rigid = registry.load("wheels", "rigid")({"mass": M_W})
    modal = registry.load("wheels", "modal")({"modes": [{"frequency": 0.0, "modal_mass": M_W, "damping": 0.0}]})
    assert all(isinstance(m, WheelModel) for m in (simple, rigid, modal))
    np.testing.assert_allclose(simple.receptance(w), 1 / K_M - 1 / (M_W * w**2), rtol=1e-14)
    np.testing.assert_allclose(rigid.receptance(w), -1 / (M_W * w**2), rtol=1e-14)
    np.testing.assert_allclose(modal.receptance(w), rigid.receptance(w), rtol=1e-14)


def test_modes_from_a_csv_file(tmp_path):
    modes = [{"frequency": 0.0, "modal_mass": 600.0, "damping": 0.0},
             {"frequency": 1450.0, "modal_mass": 80.0, "damping": 1e-3}]
    path = tmp_path / "modes.csv"
    path.write_text("frequency,modal_mass,damping\n0,600,0\n1450,80,0.001\n")
    cls = registry.load("wheels", "modal")
    w = 2 * np.pi * np.linspace(100.0, 3000.0, 50)
    np.testing.assert_allclose(cls({"modes_file": str(path)}).receptance(w), cls({"modes": modes}).receptance(w))
    for params, key in [({"modes": modes, "modes_file": str(path)}, "vehicle.wheel.modes"),
                        ({}, "vehicle.wheel.modes"),
                        ({"modes_file": str(tmp_path / "missing.csv")}, "vehicle.wheel.modes_file"),
                        ({"modes": [{"frequency": 100.0, "modal_mass": -1.0, "damping": 0.0}]},
                         "vehicle.wheel.modes.modal_mass"),
                        ({"modes": [{"frequency": 100.0, "mass": 1.0, "damping": 0.0}]}, "vehicle.wheel.modes")]:
        with pytest.raises(ConfigError) as err:
            cls(params)
        assert err.value.key == key
    bad = tmp_path / "bad.csv"
    bad.write_text("0,600\n")
    with pytest.raises(ConfigError, match="three"):
        cls({"modes_file": str(bad)})


def test_hertz_contact_stiffness():
    assert hertz_stiffness(50e3) == pytest.approx(1.14e9, rel=1e-12)
    assert hertz_stiffness(400e3) == pytest.approx(2.28e9, rel=1e-12)  # 8 x the load: 2 x the stiffness
    loads = np.array([20e3, 75e3, 125e3])
    slope = np.diff(np.log(hertz_stiffness(loads))) / np.diff(np.log(loads))
    np.testing.assert_allclose(slope, 1 / 3, rtol=1e-12)
    assert hertz_stiffness(75e3, 684e6, 25e3) == pytest.approx(684e6 * 3 ** (1 / 3))
    hertz, linear = Contact(), Contact(stiffness=684e6)
    np.testing.assert_allclose(hertz.stiffness_at(np.array([np.nan, 50e3, 75e3])),
                               [1.14e9, 1.14e9, 1.14e9 * 1.5 ** (1 / 3)], rtol=1e-12)
    np.testing.assert_array_equal(linear.stiffness_at(np.array([np.nan, 75e3])), [684e6, 684e6])


def test_attachment_law_is_eq_6_25_per_wheel_and_picklable():
    wheel = registry.load("wheels", "simple")({"mass": M_W, "modal_stiffness": K_M})
    law = WheelAttachmentLaw(wheel, np.array([1.14e9, 684e6]))
    w = 2 * np.pi * np.array([100.0, 500.0, 1000.0])
    z = law.dynamic_stiffness(w)
    assert z.shape == (3, 2, 1, 1)
    for j, k in enumerate((1.14e9, 684e6)):
        np.testing.assert_allclose(z[:, j, 0, 0], 1 / (1 / K_M - 1 / (M_W * w**2) + 1 / k), rtol=1e-14)
    again = pickle.loads(pickle.dumps(law))
    np.testing.assert_array_equal(again.dynamic_stiffness(w), z)


def test_roughness_force_closes_the_contact():
    w = 2 * np.pi * np.array([100.0, 900.0])
    aw, ac, ar = simple_wheel_receptance(w, M_W, K_M), 1 / K_H, np.array([5e-9 - 4e-9j, 1e-9 - 2e-9j])
    force = roughness_contact_force(aw, ac, ar)
    np.testing.assert_allclose(-aw * force - ar * force - ac * force, 1.0, rtol=1e-13)  # u_W - u_R - alpha_C F = r


# --- configuration ---------------------------------------------------------------------------------


def test_the_vehicle_presets_and_track_types():
    assert registry.available("wheels") == ["modal", "rigid", "simple"]
    two = wheels(_plain("vehicle=two_wagons"))
    np.testing.assert_allclose(np.diff(two.positions), [1.8, 12.6, 1.8, 3.6, 1.8, 12.6, 1.8])
    assert two.preloads and two.passive.all() and two.model.name == "simple"
    single = wheels(_plain("vehicle=single_75kN"))
    assert single.excited.tolist() == [True] and not single.passive.any()  # the excited wheel only
    # type II: preload only; type III: wheels only (no loads, or preload=false); type IV: both
    cases = {("vehicle=wagon", "vehicle.wheel.model=none"): (True, False),
             ("vehicle=wagon", "vehicle.preload=false"): (False, True),
             ("vehicle.wheel_positions=[-1.8,1.8]",): (False, True),
             ("vehicle=wagon",): (True, True)}
    for overrides, (preloaded, passive) in cases.items():
        plan = ReceptanceStudy().prepare(_plain(*overrides, "frequency.num=11"))
        assert (plan.preload is not None, plan.problem.attachments is not None) == (preloaded, passive), overrides
        assert (plan.bare is not None) == passive
        if passive:
            assert plan.bare.attachments is None and plan.problem.attachments.count == 4 - 2 * ("[-1.8" in overrides[0])
    # a passive wheel without a load takes the reference contact stiffness; with a load, Hertz
    plan = ReceptanceStudy().prepare(_plain("vehicle=wagon", "vehicle.wheel_loads=[50e3,75e3,100e3,125e3]",
                                            "frequency.num=11"))
    np.testing.assert_allclose(plan.problem.attachments.law.contact_stiffness,
                               1.14e9 * np.cbrt(np.array([1.0, 1.5, 2.0, 2.5])), rtol=1e-12)


def test_the_modal_preset_keys_are_accepted_for_every_model():
    for model in ("simple", "rigid", "none"):
        validation.validate_keys(_plain(f"vehicle.wheel.model={model}"))
    validation.validate_keys(_plain("vehicle.wheel.model=modal",
                                    "vehicle.wheel.modes=[{frequency:0,modal_mass:600,damping:0}]"))
    assert "wheel.mass" in vehicle_keys({"wheel": {"model": "rigid"}})
    assert "wheel.modes" in vehicle_keys({"wheel": {"model": "simple"}})  # declared as ignored by simple
    assert "wheel.modal_stiffness" not in vehicle_keys({"wheel": {"model": "modal"}}) or \
        "modal_stiffness" in registry.load("wheels", "modal").ignored_parameter_names


@pytest.mark.parametrize(("overrides", "key", "match"), [
    (["vehicle.wheel_positions=[1.8,1.8]"], "vehicle.wheel_positions", "distinct"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.wheel.mass=-600"], "vehicle.wheel.mass", "positive"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.wheel.modal_stiffness=-4e9"], "vehicle.wheel.modal_stiffness",
     "positive"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.contact.stiffness=-1e9"], "vehicle.contact.stiffness", "positive"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.contact.reference_load=0"], "vehicle.contact.reference_load",
     "positive"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.wheel.mass=0.6"], "vehicle.wheel.mass", "plausible"),  # t for kg
    (["vehicle.wheel_positions=[1.8]", "vehicle.wheel.model=elastic"], "vehicle.wheel.model", "simple"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.preload=yes"], "vehicle.preload", "true or false"),
    (["vehicle.wheel_positions=[1.8]", "vehicle.wheel.model=modal"], "vehicle.wheel.modes", "modes_file"),
    (["vehicle.wheel_positions=[200.0]"], "vehicle.wheel_positions", "on the modelled track"),
    (["vehicle.wheel_positions=[-1.8,1.8]", "vehicle.wheel_loads=[75e3]"], "vehicle.wheel_loads", "one per"),
])
def test_bad_vehicle_input_names_the_key(overrides, key, match):
    with pytest.raises(ConfigError, match=match) as err:
        ReceptanceStudy().prepare(_plain(*overrides))
    assert err.value.key == key


def test_unknown_wheel_keys_are_refused_by_the_key_check():
    cfg = _plain("vehicle.wheel_positions=[1.8]")
    cfg["vehicle"]["wheel"]["masss"] = 600.0
    with pytest.raises(ConfigError, match="did you mean vehicle.wheel.mass") as err:
        validation.validate_keys(cfg)
    assert err.value.key == "vehicle.wheel.masss"
    cfg = _plain("vehicle.wheel.model=rigid")
    cfg["vehicle"]["wheel"]["model"] = "elastic"
    with pytest.raises(ConfigError) as err:
        validation.validate_keys(cfg)
    assert err.value.key == "vehicle.wheel.model"


def test_a_wheel_at_the_excitation_is_not_passive():
    cfg = _plain("vehicle.wheel_positions=[0.0,1.8]", "track.support=continuous")
    problem = ReceptanceStudy().prepare(cfg).problem
    assert problem.attachments.positions.tolist() == [1.8]
    assert attachments(wheels(_plain("vehicle.wheel_positions=[0.0]")), problem) is None


def test_roughness_study_needs_a_wheel_model():
    with pytest.raises(ConfigError) as err:
        RoughnessResponseStudy().prepare(_plain("study=roughness_response", "vehicle.wheel.model=none"))
    assert err.value.key == "vehicle.wheel.model"


def test_roughness_response_without_other_wheels():
    """One wheel on the bare continuous track: F = -1/(alpha_W + alpha_C + alpha_R), the contact closes."""
    cfg = _plain("+experiment=thesis/fig6_6", "frequency.num=100", "n_jobs=1")
    ds = RoughnessResponseStudy().run(cfg)
    f = ds["frequency"].values
    aw = simple_wheel_receptance(2 * np.pi * f, M_W, K_M)
    np.testing.assert_allclose(ds["wheel_receptance"].values, aw, rtol=1e-14)
    assert float(ds["contact_receptance"]) == pytest.approx(1 / K_H)
    np.testing.assert_allclose(ds["contact_force"].values, -1 / (aw + 1 / K_H + ds["receptance"].values), rtol=1e-14)
    closure = ds["wheel_response"].values - ds["rail_response"].values - ds["contact_force"].values / K_H
    np.testing.assert_allclose(closure, 1.0, rtol=1e-12)
    bare = ReceptanceStudy().run(_plain("+experiment=thesis/fig6_6", "study=receptance", "frequency.num=100",
                                        "n_jobs=1", "study.tdr=false"))
    np.testing.assert_allclose(ds["receptance"].values, bare["receptance"].values, rtol=1e-12)
    assert "passive_wheel_force" not in ds and "sleeper_response" in ds
    metrics = RoughnessResponseStudy().summary(ds)
    assert set(metrics) >= {"max_contact_force", "max_contact_force_frequency"}
