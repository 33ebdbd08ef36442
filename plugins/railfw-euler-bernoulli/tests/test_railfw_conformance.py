"""railfw's conformance suite on this plugin (docs/plugins.md, "The conformance suite"): registration,
parameters, passivity, reciprocity, mirror symmetry, the closed form against the waveguide engine,
the track solvers and a study run through NetCDF."""

from __future__ import annotations

from railfw_euler_bernoulli.rail import euler_bernoulli_green

from railfw.testing import conformance_tests

#: the UIC 60 section of the plugin's preset (conf/rail/euler_bernoulli.yaml)
RAIL = dict(E=2.1e11, density=7850.0, area=7.69e-3, second_moment=30.55e-6, loss_factor=0.01)


def closed_form(rail, omega, separation):
    """The scalar closed form of the module docstring, g(z) = -(i e^{-ik|z|} + e^{-k|z|}) / (4 EI k^3)."""
    return euler_bernoulli_green(omega, separation, rail.bending_stiffness(), rail.mass_per_length())


TestConformance = conformance_tests("railfw.rails", "euler_bernoulli", RAIL, reference=closed_form,
                                    bad_values={"loss_factor": [-0.1, 2.0], "E": [2.1e5]})
