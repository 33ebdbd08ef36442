"""The conformance suite fails on broken plugins, at the check that each breaks, and passes the
built-in plugins of every group.

Deliberately broken test doubles (a temporary distribution, registered like an installed one):
a rail whose loss factor has the wrong sign (an energy source), a rail whose Green's function is
extended evenly to z < 0 (its odd entries lose their sign), a rail answering 1e-6 more towards
-z, a support law with an active ballast, a wheel with active damping and sloppy parameter
handling (KeyError, NaN accepted, the wrong key named), a damper with negative damping that
raises a bare ValueError; and a name nobody registered. The pytest run of the generated classes
must fail exactly the expected tests.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from railfw import registry
from railfw.kernels.timoshenko import timoshenko_green_closed_form
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.testing import ConformanceError, check_registration, conformance_tests, physics, temporary_plugin

pytest_plugins = ("pytester",)

BROKEN = '''
import numpy as np

from railfw import params as p
from railfw.interfaces import DamperModel, SectionMatrices, WheelModel
from railfw.kernels.timoshenko import timoshenko_section
from railfw.models.rails.timoshenko import TimoshenkoRail
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast


class ActiveRail(TimoshenkoRail):
    name = "broken_active"
    description = "E (1 - i eta): the loss factor with the wrong sign"

    def matrices(self, omega):
        youngs, shear = self.complex_moduli()
        return SectionMatrices(*timoshenko_section(np.conj(youngs), np.conj(shear), self.density, self.area,
                                                   self.second_moment, self.shear_coefficient))


class EvenRail(TimoshenkoRail):
    name = "broken_even"
    description = "g(|z|): the Green's function extended evenly to z < 0"

    def green_function(self, omega, foundation=None):
        green = super().green_function(omega, foundation)
        return lambda z, c, b: green(np.abs(np.asarray(z, dtype=float)), c, b)


class LopsidedRail(TimoshenkoRail):
    name = "broken_lopsided"
    description = "1e-6 more response towards -z"

    def green_function(self, omega, foundation=None):
        green = super().green_function(omega, foundation)

        def lopsided(z, c, b):
            z = np.asarray(z, dtype=float)
            return green(z, c, b) * np.where(z < 0, 1 + 1e-6, 1.0)[None, :, None, None]
        return lopsided


class ActiveLaw(PadSleeperBallast):
    name = "broken_law"
    description = "the ballast loss factor with the wrong sign"

    def dynamic_stiffness(self, omega, values, ports):
        return super().dynamic_stiffness(omega, values.replace(ballast_loss_factor=-values.ballast_loss_factor),
                                         ports)


class SloppyWheel(WheelModel):
    name = "broken_wheel"
    description = "active damping; float(params['mass']); names wheel.stiffness"
    parameter_names = ("mass", "stiffness")

    def __init__(self, params):
        super().__init__(params)
        self.mass = float(params["mass"])
        self.stiffness = p.positive(params, "stiffness", "wheel", 1e6, 1e12, "N/m")

    def receptance(self, omega):
        return 1 / (self.stiffness * (1 - 0.1j)) - 1 / (self.mass * np.asarray(omega) ** 2)


class NegativeDamper(DamperModel):
    name = "broken_damper"
    description = "Z = k - i omega c; a bare ValueError"
    parameter_names = ("stiffness", "damping")

    def __init__(self, params, prefix="track.damper"):
        super().__init__(params, prefix)
        self.stiffness, self.damping = float(params["stiffness"]), float(params["damping"])
        if not self.stiffness >= 0:
            raise ValueError("bad stiffness")

    def dynamic_stiffness(self, omega):
        return self.stiffness - 1j * np.asarray(omega) * self.damping
'''
POINTS = {"railfw.rails": {"broken_active": "railfw_broken:ActiveRail", "broken_even": "railfw_broken:EvenRail",
                           "broken_lopsided": "railfw_broken:LopsidedRail"},
          "railfw.supports": {"broken_law": "railfw_broken:ActiveLaw"},
          "railfw.wheels": {"broken_wheel": "railfw_broken:SloppyWheel"},
          "railfw.dampers": {"broken_damper": "railfw_broken:NegativeDamper"}}
SUITE = '''
from railfw.testing import conformance_tests

RAIL = dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, shear_coefficient=0.4,
            loss_factor=0.01)
TestActive = conformance_tests("railfw.rails", "broken_active", RAIL)
TestEven = conformance_tests("railfw.rails", "broken_even", RAIL)
TestLopsided = conformance_tests("railfw.rails", "broken_lopsided", RAIL)
TestLaw = conformance_tests("railfw.supports", "broken_law")
TestWheel = conformance_tests("railfw.wheels", "broken_wheel", dict(mass=600.0, stiffness=4e9))
TestDamper = conformance_tests("railfw.dampers", "broken_damper", dict(offsets=[0.3], stiffness=1e7, damping=2e3))
'''
#: the tests that must fail, and only these (the rest of each class passes)
EXPECTED_FAILURES = {
    "TestActive::test_passivity", "TestActive::test_track_solvers",
    # (its track passes: the ports and the excitation see only g_uu, which is even)
    "TestEven::test_reciprocity", "TestEven::test_closed_form_vs_engine",
    "TestLopsided::test_reciprocity", "TestLopsided::test_mirror_symmetry", "TestLopsided::test_closed_form_vs_engine",
    "TestLopsided::test_track_solvers",
    "TestLaw::test_support_physics", "TestLaw::test_track_solvers",
    "TestWheel::test_passivity", "TestWheel::test_bad_parameter[mass=nan]",
    "TestWheel::test_bad_parameter[mass='not a number']", "TestWheel::test_missing_parameter[mass]",
    "TestWheel::test_bad_parameter[stiffness=nan]", "TestWheel::test_bad_parameter[stiffness='not a number']",
    "TestWheel::test_missing_parameter[stiffness]",
    "TestDamper::test_passivity", "TestDamper::test_bad_parameter[stiffness=nan]",
    "TestDamper::test_bad_parameter[stiffness='not a number']", "TestDamper::test_bad_parameter[damping=nan]",
    "TestDamper::test_bad_parameter[damping='not a number']", "TestDamper::test_missing_parameter[stiffness]",
    "TestDamper::test_missing_parameter[damping]",
}




def test_the_suite_fails_each_broken_plugin_at_its_fault(tmp_path, pytester, monkeypatch):
    # the pytest run below is a subprocess (an in-process run would share this process's imports and metadata)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")]))
    with temporary_plugin(tmp_path / "site", "railfw-broken", {"railfw_broken.py": BROKEN}, POINTS):
        pytester.makepyfile(test_broken_plugins=SUITE)
        result = pytester.runpytest_subprocess("-q", "-p", "no:cacheprovider", "-rf")
    text = result.stdout.str()
    failed = {line.removeprefix("FAILED ").split(" - ")[0].split("::", 1)[1] for line in result.stdout.lines
              if line.startswith("FAILED ")}
    assert failed == EXPECTED_FAILURES, (sorted(failed - EXPECTED_FAILURES), sorted(EXPECTED_FAILURES - failed))
    outcomes = result.parseoutcomes()
    assert outcomes["passed"] >= 40, outcomes  # the checks each double does not break pass
    assert "not passive" in text and "not reciprocal" in text and "not mirror-symmetric" in text
    assert "raised KeyError" in text and "does not name the key vehicle.wheel.stiffness" in text
    assert "raised ValueError(bad stiffness) instead of a railfw.errors.RailfwError" in text
    assert "broken_active" not in registry.available("rails")  # the temporary distribution is gone


RAIL = dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, shear_coefficient=0.4,
            loss_factor=0.01)


def test_a_name_nobody_registered_fails_registration_saying_so():
    with pytest.raises(ConformanceError, match=r"railfw.rails:no_such_rail: not registered \(registered: .*timoshenko"):
        check_registration("rails", "no_such_rail")


def _timoshenko_closed_form(rail, omega, separation):
    youngs, shear = rail.complex_moduli()
    return timoshenko_green_closed_form(omega, separation, youngs, shear, rail.density, rail.area,
                                        rail.second_moment, rail.shear_coefficient)


def test_the_thresholds_sit_between_round_off_and_a_small_error():
    """The Timoshenko engine equals its closed form (eq. 4.11-4.13) to ~1e-11 (measured 6.4e-12);
    the same closed form with the near field's share off by 1e-7 is caught."""
    rail = TimoshenkoRail(RAIL)
    f = physics.rail_frequencies(TimoshenkoRail)
    found = physics.check_rail_engine(rail, f, _timoshenko_closed_form)
    assert found["reference vs engine"] < 1e-10

    def off(rail, omega, z):
        return _timoshenko_closed_form(rail, omega, z) * (1 + 1e-7 * np.exp(-np.abs(z)))[None, :]

    with pytest.raises(ConformanceError, match=r"closed form \(reference\): differs from the waveguide engine"):
        physics.check_rail_engine(rail, f, off)


TestTimoshenko = conformance_tests("railfw.rails", "timoshenko", RAIL, reference=_timoshenko_closed_form,
                                   bad_values={"loss_factor": [-0.01]})
TestPadSleeperBallast = conformance_tests("railfw.supports", "pad_sleeper_ballast")
TestSimpleWheel = conformance_tests("railfw.wheels", "simple", dict(mass=600.0, modal_stiffness=4.39e9))
TestTunedMass = conformance_tests("railfw.dampers", "tuned_mass",
                                  dict(offsets=[0.3], masses=[5.0], frequencies=[800.0], loss_factors=[0.2]),
                                  bad_values={"masses": [[-1.0], [500.0]], "frequencies": [[2.0]]})
TestIso3095 = conformance_tests("railfw.roughness", "iso3095_limit", dict(offset=0.0))
TestCylinder = conformance_tests("railfw.radiation", "cylinder", dict(radius=0.1))
TestReceptanceStudy = conformance_tests("railfw.studies", "receptance",
                                        overrides=["frequency.num=6", "track.num_supports=40", "study.tdr=false"],
                                        bad_overrides={"study.excitation=nowhere": "study.excitation"})
