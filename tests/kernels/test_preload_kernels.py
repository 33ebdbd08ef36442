"""Preload kernels against the thesis: Table 4.1 pairs, Tables 4.3-4.6, load balance, four wheel loads.

Table data transcribed from the thesis (ch. 4.4); Table 4.3 stiff / above a sleeper / ballast
position 2 reads 9.38 kN, a typo for 9.04 kN (its pad preload 27.54 kN minus F_c - W_s = 18.5 kN,
and Table 4.5's 255.7 MN/m). See docs/theory/preload.md.
"""

from __future__ import annotations

import numpy as np
import pytest

from railfw.errors import ConfigError
from railfw.kernels.preload_laws import (
    HertzBallast,
    PreloadPad,
    SeriesFoundation,
    ballast_dynamic,
    ballast_static,
    initial_preloads,
)
from railfw.kernels.static_beam import (
    equal_deflection_modulus,
    equivalent_linear_modulus,
    solve_static_beam,
    support_preloads,
    tributary_preloads,
    winkler_deflection,
)

D = 0.6
CLASSES = ("soft", "medium", "stiff")

# preload (kN) -> dynamic pad stiffness (MN/m) pairs read from Tables 4.3-4.6
PAD_PAIRS = np.array([
    (20.36, 68.8), (23.28, 73.2), (28.46, 86.9), (36.86, 119.7),
    (43.84, 161.4), (48.20, 193.6), (63.01, 376.3), (71.14, 551.1),
])

# Tables 4.3-4.6: {load: {"above"|"mid": {quantity: {class: values}}}}; "above" lists supports
# 0..5 (support n at n d), "mid" supports 1..6 (support n at (n - 1/2) d)
TABLES = {
    75e3: {
        "above": {
            "pad": {"soft": [43.84, 36.86, 28.46, 23.28, 20.96, 20.30],
                    "medium": [45.66, 37.28, 27.94, 22.67, 20.54, 20.08],
                    "stiff": [46.88, 37.47, 27.54, 22.33, 20.41, 20.13]},
            "ballast": {"soft": [25.34, 18.36, 9.96, 4.78, 2.46, 1.80],
                        "medium": [27.16, 18.78, 9.44, 4.17, 2.04, 1.58],
                        "stiff": [28.38, 18.97, 9.04, 3.83, 1.91, 1.63]},  # 9.38 in the thesis: typo
            "pad_dyn": {"soft": [161.4, 119.7, 86.9, 73.2, 69.8, 68.7],
                        "medium": [174.4, 121.9, 85.3, 72.3, 69.1, 68.3],
                        "stiff": [183.7, 122.9, 84.1, 71.8, 68.8, 68.4]},
            "ballast_dyn": {"soft": [360.6, 323.9, 264.1, 206.8, 165.8, 149.3],
                            "medium": [369.0, 326.3, 259.4, 197.5, 155.8, 142.9],
                            "stiff": [374.5, 327.4, 255.7, 192.1, 152.3, 144.6]},
        },
        "mid": {
            "pad": {"soft": [41.54, 32.34, 25.45, 21.84, 20.50, 20.27],
                    "medium": [42.86, 32.13, 24.81, 21.31, 20.18, 20.12],
                    "stiff": [43.71, 31.90, 24.40, 21.08, 20.14, 20.26]},
            "ballast": {"soft": [23.04, 13.84, 6.95, 3.34, 2.00, 1.77],
                        "medium": [24.36, 13.63, 6.31, 2.81, 1.68, 1.62],
                        "stiff": [25.21, 13.40, 5.90, 2.58, 1.64, 1.76]},
            "pad_dyn": {"soft": [146.7, 99.6, 78.0, 71.0, 69.0, 68.6],
                        "medium": [155.1, 98.9, 76.1, 70.2, 68.5, 68.4],
                        "stiff": [160.5, 98.1, 74.9, 69.9, 68.4, 68.6]},
            "ballast_dyn": {"soft": [349.3, 294.8, 234.2, 183.4, 154.6, 148.4],
                            "medium": [355.9, 293.2, 226.9, 173.3, 146.0, 144.2],
                            "stiff": [360.0, 291.6, 221.9, 168.3, 144.9, 148.2]},
        },
    },
    125e3: {
        "above": {
            "pad": {"soft": [63.01, 48.20, 32.51, 24.36, 21.02, 20.16],
                    "medium": [67.52, 48.39, 31.21, 23.36, 20.48, 19.96],
                    "stiff": [71.14, 48.07, 30.26, 22.79, 20.29, 20.03]},
            "ballast": {"soft": [44.51, 29.70, 14.01, 5.86, 2.52, 1.66],
                        "medium": [49.02, 29.89, 12.71, 4.86, 1.98, 1.46],
                        "stiff": [52.64, 29.57, 11.76, 4.29, 1.79, 1.53]},
            "pad_dyn": {"soft": [376.3, 193.6, 100.2, 74.8, 69.8, 68.5],
                        "medium": [473.7, 195.0, 95.7, 73.3, 69.0, 68.2],
                        "stiff": [551.1, 192.6, 92.6, 72.4, 68.7, 68.3]},
            "ballast_dyn": {"soft": [435.1, 380.2, 296.0, 221.3, 167.1, 145.3],
                            "medium": [449.3, 381.0, 286.5, 207.9, 154.1, 139.2],
                            "stiff": [460.1, 379.6, 279.2, 199.5, 149.1, 141.5]},
        },
        "mid": {
            "pad": {"soft": [58.07, 39.32, 27.67, 22.25, 20.40, 20.14],
                    "medium": [60.92, 38.25, 26.46, 21.48, 20.04, 20.07],
                    "stiff": [62.89, 37.27, 25.67, 21.13, 19.99, 20.24]},
            "ballast": {"soft": [39.57, 20.82, 9.17, 3.75, 1.90, 1.64],
                        "medium": [42.42, 19.75, 7.96, 2.98, 1.54, 1.57],
                        "stiff": [44.39, 18.77, 7.17, 2.63, 1.49, 1.74]},
            "pad_dyn": {"soft": [330.2, 132.8, 84.5, 71.6, 68.8, 68.4],
                        "medium": [357.5, 127.1, 81.0, 70.5, 68.3, 68.3],
                        "stiff": [375.2, 121.9, 78.6, 69.9, 68.2, 68.6]},
            "ballast_dyn": {"soft": [418.3, 337.7, 256.9, 190.7, 152.0, 144.8],
                            "medium": [428.1, 331.8, 245.1, 176.7, 141.9, 142.6],
                            "stiff": [434.7, 326.3, 236.7, 169.4, 140.3, 147.7]},
        },
    },
}


def supports(where: str) -> np.ndarray:
    """Both sides of the load, so the load balance can be summed too."""
    return np.arange(-12, 13) * D if where == "above" else (np.arange(-12, 12) + 0.5) * D


def table_rows(where: str, positions: np.ndarray) -> np.ndarray:
    """Indices into ``positions`` of the table's rows (right-hand side)."""
    n = np.arange(6) if where == "above" else np.arange(1, 7)
    targets = n * D if where == "above" else (n - 0.5) * D
    return np.array([int(np.argmin(np.abs(positions - t))) for t in targets])


@pytest.fixture(scope="module")
def thesis_results():
    """Our preloads and dynamic stiffnesses for every table entry (L = 4 m, as the thesis)."""
    pad_dyn_law = PreloadPad()
    ballast_dyn_law = ballast_dynamic()
    out = {}
    for load in TABLES:
        for cls in CLASSES:
            foundation = SeriesFoundation(ballast=ballast_static(cls))
            beam = solve_static_beam([0.0], [load], foundation, domain_length=4.0)
            for where in ("above", "mid"):
                zs = supports(where)
                pf = tributary_preloads(beam.reaction, zs, breakpoints=[0.0])
                pad, ballast = initial_preloads(pf)
                rows = table_rows(where, zs)
                out[load, where, cls] = {
                    "pad": pad[rows] / 1e3, "ballast": ballast[rows] / 1e3,
                    "pad_dyn": pad_dyn_law.dynamic_stiffness(pad[rows]) / 1e6,
                    "ballast_dyn": ballast_dyn_law.stiffness(ballast[rows]) / 1e6,
                    "balance": pf.sum() / load,
                }
    return out


# ---- laws ---------------------------------------------------------------------------------------

def test_table_data_is_consistent():
    """Ballast = pad - (F_c - W_s) in every table, and the stiffness tables follow the laws at them."""
    ballast_law = ballast_dynamic()
    for load, by_where in TABLES.items():
        for where, table in by_where.items():
            for cls in CLASSES:
                pad, ballast = np.array(table["pad"][cls]), np.array(table["ballast"][cls])
                np.testing.assert_allclose(pad - ballast, 18.5, atol=0.011, err_msg=f"{load} {where} {cls}")
                np.testing.assert_allclose(ballast_law.stiffness(ballast * 1e3) / 1e6, table["ballast_dyn"][cls],
                                           rtol=2e-3, err_msg=f"{load} {where} {cls}")


def test_pad_pchip_reproduces_the_thesis_pairs():
    dyn = PreloadPad().dynamic_stiffness(PAD_PAIRS[:, 0] * 1e3) / 1e6
    err = dyn / PAD_PAIRS[:, 1] - 1
    assert np.max(np.abs(err)) < 0.045  # measured 4.0 % (71.14 kN; the thesis read a smooth figure)
    assert abs(np.median(err)) < 0.006  # signed median -0.44 %; median |err| 1.9 %
    assert np.all(np.abs(err[:2]) < 0.003)  # the unloaded pad: 68.8 MN/m at 20.36 kN


def test_pad_pchip_against_every_table_pair():
    """All 72 pad entries of Tables 4.3-4.6 (the thesis's own preloads -> its dynamic stiffnesses).

    The eight distinct pairs above over-sample the steep part of the curve (three of them above
    48 kN, where the thesis read a smooth figure): median |error| 1.9 % there, 0.32 % over every
    table entry, -0.09 % signed (docs/theory/preload.md section 1).
    """
    loads, stiff = [], []
    for by_where in TABLES.values():
        for table in by_where.values():
            for cls in CLASSES:
                loads += table["pad"][cls]
                stiff += table["pad_dyn"][cls]
    err = PreloadPad().dynamic_stiffness(np.array(loads) * 1e3) / (np.array(stiff) * 1e6) - 1
    assert err.size == 72
    assert np.median(np.abs(err)) == pytest.approx(0.0032, abs=0.0005)
    assert abs(np.median(err)) < 0.002 and np.max(np.abs(err)) < 0.045  # max 4.2 % (58.07 kN)
    below_30 = np.array(loads) < 30
    assert np.max(np.abs(err[below_30])) < 0.015  # 1.4 % at 28.46 kN; below 40 kN 2.9 % (38.25 kN)


def test_pad_law_shape():
    pad = PreloadPad()
    assert pad.static_stiffness_at(0.0) == pytest.approx(19e6)
    assert pad.static_stiffness_at(10e3) == pytest.approx(19e6)
    np.testing.assert_allclose(pad.static_stiffness_at([20e3, 30e3, 40e3, 60e3, 80e3]), [19e6, 25e6, 37e6, 95e6, 200e6])
    f = np.linspace(0, 200e3, 4001)
    k = pad.static_stiffness_at(f)
    assert np.all(np.diff(k) >= 0) and np.all(k > 0)
    # u_p = integral dF / k_s against a fine trapezoid sum, below, inside and above the table
    fine = np.linspace(0, 200e3, 400001)
    inv = 1 / pad.static_stiffness_at(fine)
    u_ref = np.concatenate([[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(fine))])
    np.testing.assert_allclose(pad.deflection(fine[::100]), u_ref[::100], rtol=1e-7, atol=1e-12)
    assert pad.deflection(20e3) == pytest.approx(20e3 / 19e6)


def test_ballast_laws():
    dyn = ballast_dynamic()
    assert dyn.stiffness(1.86e3) / 1e6 == pytest.approx(151.0, abs=0.1)
    assert dyn.stiffness(25.34e3) / 1e6 == pytest.approx(360.6, abs=0.1)
    for cls, s in zip(CLASSES, (0.25, 0.5, 1.0), strict=True):
        assert ballast_static(cls).stiffness(11e3) == pytest.approx(s * 1.3 * 105e6)
    law = HertzBallast(1e6)
    f = np.array([0.0, 1e3, 8e3])
    # u = 1.5/a F^(2/3) is the integral of dF / (a F^(1/3))
    np.testing.assert_allclose(law.deflection(f), 1.5 / 1e6 * f ** (2 / 3))
    assert law.stiffness(-5.0) == 0 and law.deflection(-5.0) == 0


@pytest.mark.parametrize("cls", CLASSES)
def test_foundation_inverse_and_lift_off(cls):
    foundation = SeriesFoundation(ballast=ballast_static(cls))
    f = np.linspace(foundation.lift_off_load, 400e3, 20001)
    u = foundation.deflection(f)
    assert np.all(np.diff(u) > 0)
    np.testing.assert_allclose(foundation.load(u), f, atol=1e-2)  # measured < 4e-6 N
    assert foundation.load(0.0) == pytest.approx(0.0, abs=1e-6)
    # lift-off: the ballast unloads completely at F = -(W_r + W_s); beyond, the force stays there
    assert foundation.lift_off_load == pytest.approx(-1.86e3)
    assert np.all(foundation.load([-1e-3, -1.0]) == foundation.lift_off_load)
    assert np.all(foundation.tangent_stiffness([-1e-3, -1.0]) == 0)
    # tangent stiffness: series of pad and ballast at the initial loads
    k0 = 1 / (1 / PreloadPad().static_stiffness_at(20.36e3) + 1 / ballast_static(cls).stiffness(1.86e3))
    assert foundation.tangent_stiffness(0.0) == pytest.approx(k0, rel=1e-6)


def test_initial_preloads():
    pad, ballast = initial_preloads([0.0, 10e3, -5e3])
    np.testing.assert_allclose(pad, [20.36e3, 30.36e3, 15.36e3])
    np.testing.assert_allclose(ballast, [1.86e3, 11.86e3, 0.0])  # a lifted-off sleeper carries nothing


# ---- beam ---------------------------------------------------------------------------------------

class LinearFoundation:
    """Duck-typed linear foundation (F = K u per support) to check the BVP against eq. 4.7 / 7.4."""

    def __init__(self, stiffness: float) -> None:
        self.k = stiffness

    def load(self, u):
        return self.k * np.asarray(u)

    def tangent_stiffness(self, u):
        return np.full(np.shape(u), self.k)

    def tangent_stiffness_at_load(self, f):
        return np.full(np.shape(f), self.k)


def test_bvp_matches_the_linear_closed_form_for_several_loads():
    k_support = 15e6
    wheels, loads = np.array([-1.0, 0.8, 2.6]), np.array([75e3, 50e3, 100e3])
    beam = solve_static_beam(wheels, loads, LinearFoundation(k_support), domain_length=8.0)
    z = np.linspace(-6, 8, 281)
    exact = winkler_deflection(z, wheels, loads, k_support / D)
    np.testing.assert_allclose(beam.deflection(z), exact, atol=2e-4 * exact.max())
    for n in (1, 2):
        ref = winkler_deflection(z + 1e-9, wheels, loads, k_support / D, derivative=n)
        np.testing.assert_allclose(beam.derivatives(z + 1e-9)[n], ref, atol=2e-3 * np.abs(ref).max())


def test_static_solution_is_mesh_converged():
    foundation = SeriesFoundation(ballast=ballast_static("soft"))
    zs = supports("above")
    default = solve_static_beam([0.0], [125e3], foundation)
    fine = solve_static_beam([0.0], [125e3], foundation, tol=1e-8)
    np.testing.assert_allclose(tributary_preloads(default.reaction, zs, breakpoints=[0.0]),
                               tributary_preloads(fine.reaction, zs, breakpoints=[0.0]), atol=0.01)  # N


def test_single_load_is_symmetric_and_zero_outside():
    beam = solve_static_beam([0.3], [75e3], SeriesFoundation(), domain_length=6.0)
    z = np.linspace(0, 5, 51)
    np.testing.assert_allclose(beam.deflection(0.3 + z), beam.deflection(0.3 - z), atol=1e-9)
    assert beam.deflection(0.3) == pytest.approx(1.299e-3, rel=2e-3)  # medium ballast, 75 kN
    assert np.all(beam.deflection([-20.0, 20.0]) == 0) and np.all(beam.reaction([-20.0, 20.0]) == 0)


def test_general_positions_translate():
    """Wheels and supports anywhere: shifting both together changes nothing."""
    foundation = SeriesFoundation()
    zs = np.arange(-30, 31) * D
    a = support_preloads([0.17, 2.3], [75e3, 40e3], zs, foundation)
    b = support_preloads([0.17 + 3 * D, 2.3 + 3 * D], [75e3, 40e3], zs + 3 * D, foundation)
    np.testing.assert_allclose(a.pad_preload, b.pad_preload, atol=1e-3)
    assert a.load_balance == pytest.approx(1.0, abs=0.002)


@pytest.mark.parametrize("load", [75e3, 125e3])
@pytest.mark.parametrize("cls", CLASSES)
def test_converged_domain_balances_the_load(load, cls):
    foundation = SeriesFoundation(ballast=ballast_static(cls))
    for where in ("above", "mid"):
        result = support_preloads([0.0], [load], supports(where), foundation, domain_length=6.0)
        assert result.load_balance == pytest.approx(1.0, abs=0.005)  # measured 0.9970-1.0005
        default = support_preloads([0.0], [load], supports(where), foundation)  # L = 8 m
        assert default.load_balance == pytest.approx(1.0, abs=0.002)  # measured 0.9982-0.9997


def test_lift_off_gives_finite_results():
    """Light sleepers and rail (0.6 kN per support): the rail lifts them off the ballast beside the wheel."""
    foundation = SeriesFoundation(ballast=ballast_static("stiff"), rail_weight=100.0, sleeper_weight=500.0)
    result = support_preloads([0.0], [125e3], np.arange(-20, 21) * D, foundation, domain_length=10.0)
    assert np.all(np.isfinite(result.deflection)) and np.all(np.isfinite(result.pad_preload))
    lifted = np.abs(result.positions[result.reaction <= foundation.lift_off_load / D + 1e-9])
    assert lifted.size and lifted.min() > 1.0 and lifted.max() < 5.0  # measured 2.30-4.43 m each side
    assert np.all(result.ballast_preload >= 0) and np.min(result.ballast_preload) < 1.0
    assert result.load_balance == pytest.approx(1.0, abs=0.005)  # the lifted stretch hangs on its weight


# ---- thesis tables 4.3-4.6 ----------------------------------------------------------------------

@pytest.mark.parametrize("load", [75e3, 125e3])
@pytest.mark.parametrize("where", ["above", "mid"])
@pytest.mark.parametrize("cls", CLASSES)
def test_tables_4_3_4_4_preloads(thesis_results, load, where, cls):
    ours = thesis_results[load, where, cls]
    table = TABLES[load][where]
    np.testing.assert_allclose(ours["pad"], table["pad"][cls], atol=1.0)  # measured max 0.72 kN
    np.testing.assert_allclose(ours["ballast"], table["ballast"][cls], atol=1.0)
    # the thesis's L = 4 m support loads add up to more than the wheel load, as ours do
    assert 1.02 < ours["balance"] < 1.07


def test_tables_4_5_4_6_dynamic_stiffness(thesis_results):
    errors = []
    for (load, where, cls), ours in thesis_results.items():
        for key in ("pad_dyn", "ballast_dyn"):
            errors.append(ours[key] / np.array(TABLES[load][where][key][cls]) - 1)
    errors = np.abs(np.concatenate(errors))
    assert errors.size == 144
    assert errors.max() < 0.07
    assert np.median(errors) < 0.01


def test_equal_deflection_modulus_fig_4_7():
    beam = solve_static_beam([0.0], [75e3], SeriesFoundation(ballast=ballast_static("medium")), domain_length=4.0)
    k = equal_deflection_modulus(75e3, float(beam.deflection(0.0)))
    assert k == pytest.approx(28.71e6, rel=0.05)  # measured 30.11 MN/m^2 (+4.9 %): indicative only
    # eq. 4.8 inverts eq. 4.7 at z = 0
    assert winkler_deflection(0.0, [0.0], [75e3], k) == pytest.approx(float(beam.deflection(0.0)))


# ---- several loads: equivalent linear vs exact (ch. 7.2) -----------------------------------------

@pytest.mark.parametrize("where", ["above", "mid"])
def test_four_wheels_equivalent_linear_vs_exact(where):
    foundation = SeriesFoundation(ballast=ballast_static("medium"))
    wheels, loads = [-3.6, -1.8, 1.8, 3.6], [75e3] * 4
    zs = supports(where)
    exact = support_preloads(wheels, loads, zs, foundation, method="exact", domain_length=6.0)
    linear = support_preloads(wheels, loads, zs, foundation, method="equivalent_linear")
    assert exact.load_balance == pytest.approx(1.0, abs=0.005)  # measured 0.9993
    assert 0.94 < linear.load_balance < 0.98  # measured 0.960
    near = np.abs(zs) <= 4.2  # under and between the wheels
    np.testing.assert_allclose(linear.pad_preload[near], exact.pad_preload[near], atol=1.6e3)  # measured 1.46 kN
    assert exact.equivalent_modulus == linear.equivalent_modulus
    assert linear.equivalent_modulus == pytest.approx(32.6e6, rel=0.01)
    # symmetric about the centre of the wheel group
    np.testing.assert_allclose(exact.pad_preload, exact.pad_preload[::-1], atol=1.0)


def test_equivalent_linear_modulus_fits_the_non_linear_reaction():
    foundation = SeriesFoundation()
    k = equivalent_linear_modulus([0.0], [75e3], foundation)
    z = np.linspace(-7, 7, 1401)

    def misfit(m):
        u = winkler_deflection(z, [0.0], [75e3], m)
        return np.sum((m * u - foundation.load(u) / D) ** 2)

    assert misfit(k) <= min(misfit(0.97 * k), misfit(1.03 * k))


# ---- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize(("kwargs", "key"), [
    ({"loads": [20e3, 20e3, 40e3], "static_stiffness": [19e6, 25e6, 37e6]}, "pad.loads"),
    ({"loads": [30e3, 20e3], "static_stiffness": [19e6, 25e6]}, "pad.loads"),
    ({"loads": [20e3, 30e3], "static_stiffness": [19e6, -1.0]}, "pad.static_stiffness"),
    ({"loads": [20e3, 30e3], "static_stiffness": [19e6]}, "pad.static_stiffness"),
    ({"loads": [20e3], "static_stiffness": [19e6]}, "pad.loads"),
    ({"dynamic_ratio": 0.0}, "pad.dynamic_ratio"),
])
def test_bad_pad_table(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        PreloadPad(**kwargs)


def test_bad_wheels_and_settings():
    foundation = SeriesFoundation()
    zs = supports("above")
    with pytest.raises(ConfigError, match="vehicle.wheel_loads"):
        support_preloads([0.0], [0.0], zs, foundation)
    with pytest.raises(ConfigError, match="vehicle.wheel_loads"):
        support_preloads([0.0, 1.8], [75e3, -1.0], zs, foundation)
    with pytest.raises(ConfigError, match="vehicle.wheel_loads"):
        support_preloads([0.0, 1.8], [75e3], zs, foundation)
    with pytest.raises(ConfigError, match="vehicle.wheel_positions"):
        support_preloads([1.8, 1.8], [75e3, 75e3], zs, foundation)
    with pytest.raises(ConfigError, match="vehicle.wheel_positions"):
        support_preloads([0.0, 7.8], [75e3, 75e3], zs, foundation)  # supports end at 7.2 m
    with pytest.raises(ConfigError, match="track.support_positions"):
        support_preloads([0.0], [75e3], [0.0, 0.0, 0.6], foundation)
    with pytest.raises(ConfigError, match="track.preload.method"):
        support_preloads([0.0], [75e3], zs, foundation, method="newton")
    with pytest.raises(ConfigError, match="track.preload.domain_length"):
        support_preloads([0.0], [75e3], zs, foundation, domain_length=0.0)
    with pytest.raises(ConfigError, match="track.preload.fit_half_length"):
        equivalent_linear_modulus([-3.6, 3.6], [75e3, 75e3], foundation, fit_half_length=3.0)
    with pytest.raises(ConfigError, match="ballast.stiffness_class"):
        ballast_static("rubber")
