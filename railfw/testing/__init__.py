"""Conformance suite for railfw plugins (docs/plugins.md).

A plugin package runs it from its own tests, one line per plugin::

    from railfw.testing import conformance_tests

    TestConformance = conformance_tests("railfw.rails", "euler_bernoulli", RAIL)

The class holds one pytest test per check of the group: registration, contract, parameters
(declared, bad values refused naming the key, missing keys), pickling, passivity, reciprocity,
mirror symmetry, closed form against the waveguide engine, the track solvers, and a study run
with the plugin through NetCDF and back. The checks are plain functions too
(:mod:`railfw.testing.registration`, :mod:`~railfw.testing.parameters`, :mod:`~railfw.testing.physics`,
:mod:`~railfw.testing.roundtrip`); each raises :class:`ConformanceError` (an AssertionError)
naming the plugin, the check and the numbers.
"""

from __future__ import annotations

from railfw.testing.distribution import temporary_plugin
from railfw.testing.registration import ConformanceError, check_registration
from railfw.testing.suite import conformance_tests

__all__ = ["conformance_tests", "ConformanceError", "check_registration", "temporary_plugin"]
