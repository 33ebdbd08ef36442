"""The one entry point of the conformance suite: :func:`conformance_tests` returns a pytest test
class for one plugin (docs/plugins.md, "The conformance suite")."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pytest

from railfw.testing import parameters, physics, roundtrip
from railfw.testing.registration import check_registration, group_of

__all__ = ["conformance_tests"]

#: the checks generated for each group (test method names without ``test_``)
CHECKS: dict[str, tuple[str, ...]] = {
    "railfw.rails": ("registration", "contract", "declared_parameters", "bad_parameter", "missing_parameter",
                     "pickles", "passivity", "reciprocity", "mirror_symmetry", "closed_form_vs_engine",
                     "track_solvers", "netcdf_round_trip"),
    "railfw.supports": ("registration", "pickles", "support_physics", "track_solvers", "netcdf_round_trip"),
    "railfw.wheels": ("registration", "contract", "declared_parameters", "bad_parameter", "missing_parameter",
                      "pickles", "passivity", "netcdf_round_trip"),
    "railfw.dampers": ("registration", "contract", "declared_parameters", "bad_parameter", "missing_parameter",
                       "pickles", "passivity", "netcdf_round_trip"),
    "railfw.roughness": ("registration", "contract", "declared_parameters", "bad_parameter", "missing_parameter",
                         "pickles", "netcdf_round_trip"),
    "railfw.radiation": ("registration", "contract", "declared_parameters", "bad_parameter", "missing_parameter",
                         "pickles", "passivity", "netcdf_round_trip"),
    "railfw.studies": ("registration", "bad_override", "netcdf_round_trip"),
}
#: an override every study that declares ``config_keys`` must refuse, naming the key
UNKNOWN_STUDY_KEY = "+study.conformance_unknown_key=1"
#: one-third-octave wavelength bands (m) a roughness spectrum is evaluated at: 0.4 m to 3.15 mm
WAVELENGTHS = 0.4 * 10.0 ** (-np.arange(22) / 10.0)


def conformance_tests(
    group: str, name: str, params: Mapping[str, Any] | None = None, *,
    bad_values: Mapping[str, Iterable[Any]] | None = None,
    bad_overrides: Mapping[str, str] | None = None,
    overrides: Sequence[str] = (),
    frequencies: Sequence[float] | None = None,
    mirror_symmetric: bool = True,
    reference: Callable[..., Any] | None = None,
) -> type:
    """A pytest test class checking plugin ``name`` of entry-point ``group`` against its contract.

    Bind it to a name starting with ``Test`` in a test module, e.g.
    ``TestConformance = conformance_tests("railfw.rails", "euler_bernoulli", RAIL)``.

    Parameters
    ----------
    group : ``"railfw.rails"`` (or ``"rails"``), ``supports``, ``wheels``, ``roughness``,
        ``radiation``, ``dampers`` or ``studies``.
    name : the entry-point name.
    params : a valid parameter node (rails: the ``rail.*`` keys, wheels: ``vehicle.wheel.*``,
        dampers: ``track.damper.*`` with ``offsets``, roughness and radiation: their node); not used
        by support laws and studies.
    bad_values : more bad values per key (``{"modes": [[]]}``), besides NaN and a word for every
        numeric parameter; each must be refused with a one-line RailfwError naming the full key.
    bad_overrides : studies: ``{"study.excitation=nowhere": "study.excitation"}``, Hydra overrides
        :func:`railfw.prepare` must refuse, each naming its key.
    overrides : Hydra overrides for the study run of the NetCDF round trip (a study plugin: what
        makes its preset small and fast).
    frequencies : Hz for the physics checks (default: 24 log-spaced, 10 Hz to 3 kHz, inside a
        rail's ``valid_frequency_range``).
    mirror_symmetric : rails: the model claims z -> -z symmetry (every beam does); False skips that check.
    reference : rails: a closed form ``reference(rail, omega, z) -> (F, P)`` receptance of
        ``outputs()[0]`` under the unit excitation on the free rail, compared with the engine.
    """
    group = group_of(group)
    checks = CHECKS[group]
    params = dict(params or {})
    freq = None if frequencies is None else np.asarray(frequencies, dtype=float)

    def model_class() -> type:
        return check_registration(group, name)

    def frequency() -> np.ndarray:
        return physics.rail_frequencies(model_class()) if freq is None else freq

    def instance() -> Any:
        cls = model_class()
        return cls() if group == "railfw.supports" else parameters.build(group, cls, params)

    def make(node: Mapping[str, Any]) -> Any:
        return parameters.build(group, model_class(), node)

    prefix = parameters.PREFIXES.get(group, "")
    keys = [k for k in params if k not in ("model", *parameters.FRAMEWORK_KEYS.get(group, ()))]
    bad = parameters.bad_cases(params, bad_values)
    refusals = {UNKNOWN_STUDY_KEY: UNKNOWN_STUDY_KEY.split("=")[0].lstrip("+"), **(bad_overrides or {})}

    class Conformance:
        """Generated by railfw.testing.conformance_tests; one method per check."""

        def test_registration(self) -> None:
            model_class()

        def test_contract(self) -> None:
            item = instance()
            f = frequency()
            omega = 2 * np.pi * f
            where = f"{group}:{name}"
            if group == "railfw.rails":
                physics.check_rail_contract(item, f)
            elif group == "railfw.wheels":
                physics.check_finite(f"{where} receptance", item.receptance(omega), (f.size,), True)
            elif group == "railfw.dampers":
                physics.check_finite(f"{where} dynamic_stiffness", item.dynamic_stiffness(omega), (f.size,), True)
                offsets = np.asarray(item.offsets)
                if offsets.ndim != 1 or not offsets.size or np.any(offsets < 0) or np.any(np.diff(offsets) <= 0):
                    raise physics.ConformanceError(f"{where}: offsets must be sorted, distinct and >= 0: {offsets}")
            elif group == "railfw.roughness":
                physics.check_finite(f"{where} spectrum", item.spectrum(WAVELENGTHS), WAVELENGTHS.shape, False)
            elif group == "railfw.radiation":
                physics.check_finite(f"{where} sound_power_per_velocity", item.sound_power_per_velocity(f),
                                     (f.size,), False)
                if not set(item.applies_to) <= {"rail", "sleeper", "wheel"} or not item.applies_to:
                    raise physics.ConformanceError(f"{where}: applies_to {item.applies_to!r} not within rail, "
                                                   "sleeper, wheel")

        def test_declared_parameters(self) -> None:
            parameters.check_declared(group, model_class(), params)

        @pytest.mark.parametrize(("key", "value"), bad, ids=[f"{k}={v!r}" for k, v in bad])
        def test_bad_parameter(self, key: str, value: Any) -> None:
            parameters.check_refused(make, params, key, value, f"{prefix}.{key}")

        @pytest.mark.parametrize("key", keys)
        def test_missing_parameter(self, key: str) -> None:
            parameters.check_missing(make, params, key, f"{prefix}.{key}")

        def test_pickles(self) -> None:
            parameters.check_pickles(instance())

        def test_passivity(self) -> None:
            item, f = instance(), frequency()
            omega = 2 * np.pi * f
            where = f"{group}:{name}"
            if group == "railfw.rails":
                physics.check_rail_passivity(item, f)
            elif group == "railfw.wheels":
                physics.check_point_dissipative(f"{where} receptance", item.receptance(omega), -1.0, f)
            elif group == "railfw.dampers":
                physics.check_point_dissipative(f"{where} dynamic stiffness", item.dynamic_stiffness(omega), 1.0, f)
            elif group == "railfw.radiation":
                power = np.asarray(item.sound_power_per_velocity(f))
                if np.any(power < 0):
                    raise physics.ConformanceError(f"{where}: negative sound power per velocity at "
                                                   f"{f[np.argmin(power)]:.4g} Hz")

        def test_reciprocity(self) -> None:
            physics.check_rail_reciprocity(instance(), frequency())

        def test_mirror_symmetry(self) -> None:
            if not mirror_symmetric:
                pytest.skip("the model does not claim mirror symmetry (mirror_symmetric=False)")
            physics.check_rail_mirror_symmetry(instance(), frequency())

        def test_closed_form_vs_engine(self) -> None:
            found = physics.check_rail_engine(instance(), frequency(), reference)
            if not found:
                pytest.skip("nothing to compare: the rail gives waveguide matrices only (the engine is its only "
                            "form); pass reference= a closed form to compare one")

        def test_track_solvers(self) -> None:
            if group == "railfw.supports":
                from railfw.models.rails.timoshenko import TimoshenkoRail

                rail = TimoshenkoRail(dict(E=2.1e11, G=0.77e11, density=7850.0, area=7.69e-3,
                                           second_moment=30.55e-6, shear_coefficient=0.4, loss_factor=0.01))
                f = physics.rail_frequencies(TimoshenkoRail, 12) if freq is None else freq
                physics.check_track_solvers(rail, f, instance())
            else:
                physics.check_track_solvers(instance(), physics.rail_frequencies(model_class(), 12)
                                            if freq is None else freq)

        def test_support_physics(self) -> None:
            f = np.geomspace(10.0, 3000.0, 24) if freq is None else freq
            physics.check_support_law(instance(), f)

        @pytest.mark.parametrize("override", list(refusals))
        def test_bad_override(self, override: str) -> None:
            from railfw import api

            if override == UNKNOWN_STUDY_KEY and model_class().config_keys is None:
                pytest.skip("the study does not declare config_keys, so unknown study.* keys are not checked")
            parameters.check_raises(override, lambda: api.prepare(roundtrip.plugin_config(
                group, name, None, [*overrides, override])), refusals[override])

        def test_netcdf_round_trip(self, tmp_path: Any) -> None:
            roundtrip.run_and_round_trip(group, name, params, overrides, tmp_path)

    for attribute in [a for a in vars(Conformance) if a.startswith("test_") and a[5:] not in checks]:
        delattr(Conformance, attribute)
    Conformance.__name__ = Conformance.__qualname__ = f"TestConformance_{name}"
    Conformance.__doc__ = f"Conformance of {group}:{name} (railfw.testing.conformance_tests)."
    return Conformance
