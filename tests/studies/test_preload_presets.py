"""Loaded-track thesis presets (fig4_7, fig4_11, fig4_12, fig4_14, fig7_2, fig7_3, fig7_5) and the ch. 7 decay.

They compose, run (coarse grids) and reproduce the thesis's readings (docs/theory/preload.md
sections 7, 10, 13-14). The receptance presets compare three foundations as three runs of one
sweep (``track.preload.foundation``); here each run is one ``run_study`` call.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

import railfw
from railfw.kernels.peaks import peaks
from railfw.results.netcdf import validate_dataset
from railfw.results.plots import plot_result

THESIS = Path(railfw.CONFIG_DIR) / "experiment" / "thesis"
STATIC = ("fig4_7", "fig7_2", "fig7_3", "fig7_5")
DYNAMIC = ("fig4_11", "fig4_12", "fig4_14")
FOUNDATIONS = ("varying", "uniform_soft", "uniform_stiff")
COARSE = ("frequency.num=726",)  # 2 Hz steps over 50-1500 Hz


@functools.cache
def _run(name: str, *extra: str):
    return railfw.run_study(railfw.compose(["n_jobs=1", f"+experiment=thesis/{name}", *extra]))


def test_every_loaded_track_preset_exists_and_declares_its_figure():
    names = {p.stem for p in THESIS.glob("fig[47]_*.yaml")} - {"fig7_6", "fig7_8"}  # those two: with wheels
    assert names == set(STATIC) | set(DYNAMIC)
    for name in names:
        text = (THESIS / f"{name}.yaml").read_text()
        assert text.startswith("# @package _global_\n# Thesis Fig.") and "only" in text  # static / preload only


@pytest.mark.parametrize("name", STATIC)
def test_static_presets_compose_run_and_plot(name, tmp_path):
    cfg = railfw.compose([f"+experiment=thesis/{name}"])
    assert cfg.study.name == "preload"
    ds = _run(name)
    validate_dataset(ds)
    for var in ("deflection", "foundation_reaction", "linear_deflection", "linear_reaction", "mixed_reaction"):
        assert ds[var].dims == ("ballast_class", "position")
    assert plot_result(ds, tmp_path / "p.png").stat().st_size > 20_000


@pytest.mark.parametrize("name", DYNAMIC)
def test_receptance_presets_sweep_the_three_foundations(name):
    cfg = railfw.compose([f"+experiment=thesis/{name}"])
    assert cfg.study.name == "excitation_comparison" and cfg.track.preload.foundation == "varying"
    raw = OmegaConf.load(THESIS / f"{name}.yaml")
    assert raw.hydra.sweeper.params["track.preload.foundation"].split(",") == list(FOUNDATIONS)
    for foundation in FOUNDATIONS:
        ds = _run(name, *COARSE, f"track.preload.foundation={foundation}")
        validate_dataset(ds)
        assert list(ds["excitation"].values) == ["midspan", "sleeper"]
        assert ds.attrs["far_field"] == "free"  # the thesis's finite layout
        # fig4_14: 30 spans (sec. 4.5.2); fig4_11/12 (receptance figures, 40 supports): 9 spans
        assert ds.attrs["decay_distance"] == pytest.approx(18.0 if name == "fig4_14" else 5.4)


# ---- chapter 4 -------------------------------------------------------------------------------------


def test_fig4_7_equal_deflection_modulus():
    ds = _run("fig4_7")
    k = ds["linear_modulus"].item()
    assert k == pytest.approx(30.11e6, rel=0.002)  # railfw
    assert k == pytest.approx(28.71e6, rel=0.05)  # thesis, indicative (docs/theory/preload.md 7)
    assert ds["linear_deflection"].max().item() == pytest.approx(ds["deflection"].max().item(), rel=1e-9)
    # the linear reaction is less peaked than the non-linear one (Fig. 4.7)
    assert ds["linear_reaction"].max().item() < 0.95 * ds["foundation_reaction"].max().item()


@pytest.mark.parametrize(("name", "expected"), [
    # thesis plot readings (sec. 4.5.2): unloaded 130 & 260 Hz, 75 kN 200 & 400, 125 kN 220 & 600
    ("fig4_11", {"uniform_soft": (130, 260), "varying": (200, 400), "uniform_stiff": (200, 400)}),
    ("fig4_12", {"uniform_soft": (130, 260), "varying": (220, 600), "uniform_stiff": (220, 600)}),
])
def test_fig4_11_4_12_resonances_at_mid_span(name, expected):
    """Measured (2 Hz grid): 132 & 258 unloaded; 196 & 386 / 204 & 388 (75 kN); 216 & 608 / 222 & 566 (125 kN)."""
    for foundation, target in expected.items():
        ds = _run(name, *COARSE, f"track.preload.foundation={foundation}").sel(excitation="midspan")
        found = peaks(ds["frequency"].values, ds["receptance"].values, 0.5)[:2]
        print(name, foundation, found)
        np.testing.assert_allclose(found, target, rtol=0.06)


def test_fig4_11_varying_is_close_to_uniform_stiff_below_1khz():
    level = {f: 20 * np.log10(np.abs(_run("fig4_11", *COARSE, f"track.preload.foundation={f}")["receptance"]))
             for f in ("varying", "uniform_stiff", "uniform_soft")}
    f = level["varying"]["frequency"].values
    low = f < 1000
    near_stiff = np.abs(level["varying"] - level["uniform_stiff"]).values[:, low].max()
    near_soft = np.abs(level["varying"] - level["uniform_soft"]).values[:, low].max()
    print("fig4_11 varying vs uniform stiff / soft below 1 kHz (dB):", near_stiff, near_soft)
    assert near_stiff < 3.0 and near_soft > 2.4 * near_stiff  # measured 2.7 dB against 7.4 dB


def test_fig4_14_decay_varying_follows_the_soft_track():
    decay = {f: _run("fig4_14", *COARSE, f"track.preload.foundation={f}")["decay_rate"] for f in FOUNDATIONS}
    to_soft = np.abs(decay["varying"] - decay["uniform_soft"]).max().item()
    excess = (decay["uniform_stiff"] - decay["varying"]).sel(frequency=slice(400, 900))
    print(f"fig4_14: |varying - soft| <= {to_soft:.2f} dB/m, stiff - varying >= {excess.min().item():.2f}, "
          f"mean {excess.mean().item():.2f} dB/m (400-900 Hz)")
    assert to_soft < 0.5  # measured 0.31 dB/m: the local stiffening barely changes the 18 m decay
    assert excess.min().item() > 0.1 and excess.mean().item() > 3 * to_soft  # the uniform stiff track decays faster


# ---- chapter 7 ------------------------------------------------------------------------------------


def test_fig7_2_equivalent_linear_against_the_non_linear_model():
    ds = _run("fig7_2").isel(ballast_class=0)
    exact, linear = ds["deflection"].values, ds["linear_deflection"].values
    assert np.abs(linear - exact).max() < 0.035 * exact.max()  # measured 2.9 %
    r, mixed, ku = ds["foundation_reaction"].values, ds["mixed_reaction"].values, ds["linear_reaction"].values
    # the non-linear law at the linear deflection is closer to the exact reaction than k u (sec. 7.2.1)
    assert np.abs(mixed - r).max() < 0.5 * np.abs(ku - r).max()  # measured 2.3 % against 8.7 % of the peak
    assert ds["linear_modulus"].item() == pytest.approx(30.36e6, rel=0.005)


def test_fig7_3_four_wheels():
    ds = _run("fig7_3").isel(ballast_class=0)
    assert ds["linear_modulus"].item() == pytest.approx(32.58e6, rel=0.005)
    z, step = ds["position"].values, float(np.diff(ds["position"].values[:2])[0])
    carried = {v: float(np.sum(ds[v].values) * step / 300e3) for v in ("foundation_reaction", "mixed_reaction")}
    print("fig7_3 carried load share", carried)
    assert carried["foundation_reaction"] == pytest.approx(1.0, abs=0.005)
    assert carried["mixed_reaction"] == pytest.approx(0.96, abs=0.01)  # the equivalent-linear method's 96 %
    centre = np.abs(z) < 0.05
    assert ds["deflection"].values[centre].max() < 0.25 * ds["deflection"].max().item()  # close to zero between bogies


def test_fig7_5_preloaded_stiffness_above_sleepers_and_at_mid_span():
    ds = _run("fig7_5").isel(ballast_class=0)
    assert ds.attrs["preload_method"] == "equivalent_linear"
    for exc in ("sleeper", "midspan"):
        part = ds.sel(excitation=exc)
        zs, kp = part["support_position"].values, part["pad_stiffness"].values
        loaded = (np.abs(zs) > 1.7) & (np.abs(zs) < 3.7)
        assert np.nanmin(kp[loaded]) > 150e6  # stiff between the bogie's wheels
        far = np.abs(zs) > 8.0
        np.testing.assert_allclose(kp[far & np.isfinite(kp)], 68.8e6, rtol=0.01)  # unloaded value far away
        # affected supports: about 10 per bogie (sec. 7.2.2)
        affected = np.count_nonzero(kp[np.isfinite(kp)] > 1.05 * 68.8e6)
        assert 16 <= affected <= 26, affected


#: three groups of four 75 kN wheels (12.6, 1.8, 3.6 m apart; sec. 7.3), relative to the excitation
#: at the inner left wheel of the centre group
CH7_WHEELS = sorted(w + s for s in (-19.8, 0.0, 19.8) for w in (-1.8, 0.0, 3.6, 5.4))
CH7 = ["n_jobs=1", "rail=uic60_timoshenko", "track.sleeper.mass=150", "track.num_supports=100",
       "solver.far_field=free", "study.excitation=sleeper", "study.tdr=false", "study.positions=[]",
       "study.decay_spans=33", "frequency.start=100", "frequency.stop=2000", "frequency.num=951",
       "track.preload.method=equivalent_linear", "track.preload.ballast=medium"]


def test_ch7_preload_raises_the_decay_rate_near_400_hz():
    """Sec. 7.4.4: the preloaded track decays faster than the unloaded one, by up to about 3 dB/m near 400 Hz.

    Thesis ch. 7 track: UIC 60 Timoshenko rail (rho = 7850), M_s = 150 kg, eta_p = 0.25,
    eta_b = 0.6, N = 100 supports, twelve 75 kN wheels, excitation above a sleeper at a wheel,
    decay over one wagon length (19.8 m); unloaded: 68.8 / 151 MN/m everywhere.
    """
    loaded = railfw.run_study(railfw.compose([*CH7, f"vehicle.wheel_positions={CH7_WHEELS}",
                                              f"vehicle.wheel_loads={[75e3] * 12}",
                                              "vehicle.wheel.model=none"]))  # preload only (type II)
    unloaded = railfw.run_study(railfw.compose(CH7))
    f = loaded["frequency"].values
    diff = loaded["decay_rate"].values - unloaded["decay_rate"].values
    i = int(np.argmax(diff))
    print("ch7 decay difference (dB/m):", {int(x): round(float(np.interp(x, f, diff)), 2)
                                           for x in (100, 200, 250, 300, 330, 350, 400, 450, 500, 600, 800, 1000)})
    assert diff[i] == pytest.approx(2.37, abs=0.1) and f[i] == pytest.approx(330.0, abs=10.0)  # railfw
    assert diff[i] == pytest.approx(3.0, rel=0.25) and f[i] == pytest.approx(400.0, rel=0.2)  # thesis plot reading
    high = f > 1500
    assert np.all(np.abs(diff[high]) < 0.2)  # measured <= 0.06 dB/m above 1.5 kHz: similar (thesis: from ~2 kHz)
    assert np.all(diff[(f > 270) & (f < 440)] > 1.0)  # faster decay around the peak (0.92 dB/m at 450 Hz)
    # below 200 Hz a second rise (loaded supports still below their bounce resonance), 2.19 dB/m at
    # 150 Hz on a decay of 6.4 dB/m; the thesis calls the models "very similar" up to ~200 Hz
    low = f < 200
    j = int(np.argmax(diff[low]))
    assert diff[low][j] == pytest.approx(2.19, abs=0.15) and f[low][j] == pytest.approx(150.0, abs=10.0)
