"""Pad-sleeper-ballast law against the thesis's explicit formulas (eq. 4.14, 2.37, 3.28)."""

from __future__ import annotations

import numpy as np
from conftest import uniform_values

from railfw.interfaces import SupportPort
from railfw.kernels.supports import pad_sleeper_ballast_stiffness, sleeper_displacement_ratio
from railfw.models.supports.pad_sleeper_ballast import PadSleeperBallast

OMEGA = 2 * np.pi * np.linspace(10, 5000, 200)


def test_single_port_is_eq_4_14():
    values = uniform_values(3, 68.8e6, 0.25, 150.0, 151e6, 0.6)
    z = PadSleeperBallast().dynamic_stiffness(OMEGA, values, (SupportPort("v", np.array([1.0, 0.0])),))
    kp, kb, ms = 68.8e6 * (1 + 0.25j), 151e6 * (1 + 0.6j), 150.0
    expected = kp * (kb - ms * OMEGA**2) / (kp + kb - ms * OMEGA**2)
    assert z.shape == (OMEGA.size, 3, 1, 1)
    np.testing.assert_allclose(z[:, 1, 0, 0], expected, rtol=1e-12)


def test_split_pad_is_eq_2_37():
    kp, kb, ms = 350e6 * (1 + 0.25j), 50e6 * (1 + 1.0j), 162.0
    z = pad_sleeper_ballast_stiffness(OMEGA, [350e6], [0.25], [ms], [50e6], [1.0], [0.5, 0.5])[:, 0]
    den = kp + kb - ms * OMEGA**2
    k1 = k2 = kp / 2
    np.testing.assert_allclose(z[:, 0, 0], k1 * (k2 + kb - ms * OMEGA**2) / den, rtol=1e-12)
    np.testing.assert_allclose(z[:, 1, 1], k2 * (k1 + kb - ms * OMEGA**2) / den, rtol=1e-12)
    np.testing.assert_allclose(z[:, 0, 1], -k1 * k2 / den, rtol=1e-12)
    np.testing.assert_allclose(z[:, 1, 0], z[:, 0, 1], rtol=1e-12)


def test_rotational_port_adds_grounded_pad_rotation():
    z = pad_sleeper_ballast_stiffness(OMEGA, [50e6], [0.25], [162.0], [80e6], [0.6], [1.0, 0.0],
                                      rotational_mask=[False, True], pad_rotational=[0.654e6])[:, 0]
    np.testing.assert_allclose(z[:, 1, 1], 0.654e6 * (1 + 0.25j), rtol=1e-12)
    np.testing.assert_allclose(z[:, 0, 1], 0.0)


def test_support_is_passive_and_sleeper_follows_eq_2_19():
    z = pad_sleeper_ballast_stiffness(OMEGA, [68.8e6], [0.25], [150.0], [151e6], [0.6], [1.0])[:, 0, 0, 0]
    assert np.all(z.imag > 0)  # dissipative dynamic stiffness for exp(+i omega t)
    ratio = sleeper_displacement_ratio(OMEGA, [68.8e6], [0.25], [150.0], [151e6], [0.6], [1.0])[:, 0, 0]
    kp = 68.8e6 * (1 + 0.25j)
    # force balance on the sleeper mass: pad force = ballast force + inertia
    kb = 151e6 * (1 + 0.6j)
    np.testing.assert_allclose(kp * (1 - ratio), (kb - 150.0 * OMEGA**2) * ratio, rtol=1e-12)
    # the support's dynamic stiffness equals the pad force per rail displacement
    np.testing.assert_allclose(z, kp * (1 - ratio), rtol=1e-12)


def test_the_law_declares_exactly_the_track_keys_that_are_read():
    """PadSleeperBallast.parameter_names lists every ``track.*`` value the support values are built from."""
    from collections.abc import Mapping

    from railfw.assembly.track import build_support_values

    read: set[str] = set()

    class Recording(dict):
        def __init__(self, name, data):
            super().__init__(data)
            self.name = name

        def get(self, key, default=None):
            read.add(f"{self.name}.{key}")
            return super().get(key, default)

        def __getitem__(self, key):
            read.add(f"{self.name}.{key}")
            return super().__getitem__(key)

        def __contains__(self, key):
            read.add(f"{self.name}.{key}")
            return super().__contains__(key)

    node = {"pad": Recording("pad", {"stiffness": 68.8e6, "loss_factor": 0.25, "rotational_stiffness": 1e5}),
            "sleeper": Recording("sleeper", {"mass": 150.0}),
            "ballast": Recording("ballast", {"stiffness": 151e6, "loss_factor": 0.6})}
    assert all(isinstance(v, Mapping) for v in node.values())
    values = build_support_values(node, 3)
    assert read == set(PadSleeperBallast.parameter_names)
    np.testing.assert_array_equal(values.pad_rotational_stiffness, [1e5] * 3)
