"""Dispersion study (railfw.studies.dispersion): thesis Fig. 2.4, 2.6-2.8, 2.15, 3.6-3.9, 3.19.

Runs go through the public API with the thesis presets. Values measured with this implementation
(5 Hz grids; the kernel-level tests in test_double_timoshenko.py / test_multi_beam.py agree):

* free double beam (thesis/fig2_4): cut-ons 0, 5106.5 (head rotation, wave II), 5575.9 (foot
  flapping, wave III), 32770 Hz; wave I 7.83 rad/m at 2 kHz.
* supported double beam, pad/ballast damping, no rail damping: wave I (bending) decay 2.5-6.5 kHz
  min 0.31, mean 0.35, max 0.44 dB/m (thesis: levels off near 0.4); single Timoshenko 0.13 at 6 kHz.
* free multiple beam I (thesis/fig3_6): web-bending cut-ons 1298.6 / 3631.6 Hz (Table 3.1: 1299 / 3632).
* lateral, supported, damped (thesis/fig3_19): wave I 0.56 dB/m at 1.5 kHz -> 2.45 at 3 kHz;
  wave II (torsion) peak 2.13 dB/m at 2355 Hz (thesis 0.5 -> 2.5; 2.1 near 2.3 kHz).
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError
from railfw.results.netcdf import validate_dataset
from railfw.results.plots import plot_result
from railfw.studies.dispersion import DispersionStudy

DOUBLE_SUPPORTED_DAMPED = ("+experiment=thesis/fig2_4", "study.support=supported", "study.damped=true",
                           "frequency.stop=6500", "frequency.num=1300")


@functools.cache
def _study(*overrides: str):
    return railfw.run_study(railfw.compose(["n_jobs=1", *overrides]))


def _at(ds, name, frequency, wave):
    return float(ds[name].sel(frequency=frequency, method="nearest").sel(wave=wave))


# --------------------------------------------------------------------------------------------
# result layout
# --------------------------------------------------------------------------------------------


def test_dataset_layout_units_and_attrs():
    ds = _study("+experiment=thesis/fig2_4")
    validate_dataset(ds)
    k = ds["wavenumber"]
    assert k.dims == ("frequency", "wave") and np.iscomplexobj(k.values)
    assert k.attrs["units"] == "1/m" and "long_name" in k.attrs
    assert ds["decay_rate_per_wave"].dims == ("frequency", "wave")
    assert ds["decay_rate_per_wave"].attrs["units"] == "dB/m"
    assert ds["cuton_frequency"].dims == ("wave",) and ds["cuton_frequency"].attrs["units"] == "Hz"
    assert ds["frequency"].attrs["units"] == "Hz"
    assert list(ds["wave"].values) == [1, 2, 3, 4]
    assert list(ds["wave_label"].values)[0] == "I: u_h"  # vertical bending
    assert ds.attrs["study"] == "dispersion" and ds.attrs["support"] == "free" and ds.attrs["damped"] == 0
    assert ds.attrs["rail_model"] == "double_timoshenko"
    # the waves towards +z: Im k <= 0 (eq. 2.31), decay = 8.686 |Im k| (eq. 2.24)
    assert np.all(k.values.imag <= 1e-9 * np.abs(k.values).max())
    np.testing.assert_allclose(ds["decay_rate_per_wave"].values, 20 / np.log(10) * np.abs(k.values.imag))
    np.testing.assert_allclose(ds["energy_fraction"].sum("dof").values, 1.0)


def test_summary_reports_cuton_frequencies():
    metrics = DispersionStudy().summary(_study("+experiment=thesis/fig2_4"))
    assert metrics["cuton_frequency_III"] == pytest.approx(5576.0, rel=0.005)
    assert metrics["cuton_frequency_I"] == 0.0


def test_plot_is_written(tmp_path):
    path = plot_result(_study("+experiment=thesis/fig3_19"), tmp_path / "dispersion.png")
    assert path.stat().st_size > 20_000


# --------------------------------------------------------------------------------------------
# free double Timoshenko beam (Fig. 2.4)
# --------------------------------------------------------------------------------------------


def test_free_double_beam_cuton_frequencies():
    ds = _study("+experiment=thesis/fig2_4")
    cuts = ds["cuton_frequency"].values
    assert np.any(np.abs(cuts - 5576.0) <= 0.005 * 5576.0)  # foot flapping, 5576 Hz (docs/validation.md)
    assert cuts[0] == 0.0 and cuts[1] == pytest.approx(5106.5, rel=1e-3) and cuts[3] > 32e3


def test_each_free_rail_wave_cuts_on_at_its_cuton_frequency():
    """For the free rail the wave that passes through k = 0 at f_c is the one that carries f_c."""
    for preset in ("thesis/fig2_4", "thesis/fig3_6"):
        ds = _study(f"+experiment={preset}")
        f, k = ds["frequency"].values, ds["wavenumber"].values
        scale = np.abs(k).max()
        for j, cut in enumerate(ds["cuton_frequency"].values):
            if not f[0] < cut < f[-1]:
                continue
            near = np.abs(k[np.abs(f - cut) <= 10.0]).min(axis=0)
            assert int(np.argmin(near)) == j and near[j] < 0.05 * scale


def test_bending_wavenumber_and_propagation():
    ds = _study("+experiment=thesis/fig2_4")
    k1 = ds["wavenumber"].sel(wave=1)
    assert complex(k1.sel(frequency=2000, method="nearest")).real == pytest.approx(7.8, rel=0.05)
    # three propagating waves below 7 kHz (the fourth cuts on above 32 kHz, sec. 2.3)
    at_top = ds["wavenumber"].isel(frequency=-1).values
    assert np.sum(np.abs(at_top.real) > np.abs(at_top.imag)) == 3


@pytest.mark.parametrize(
    ("overrides", "stop"),
    [(("+experiment=thesis/fig2_4",), 7000), (DOUBLE_SUPPORTED_DAMPED[:3], 6500),
     (("+experiment=thesis/fig3_6",), 5000), (("+experiment=thesis/fig3_19",), 5000)],
    ids=["double_free_undamped", "double_supported_damped", "lateral_free_undamped", "lateral_supported_damped"],
)
def test_no_branch_swaps(overrides, stop):
    """Each column is one wave: the same curves on a grid twice as fine, and no large steps.

    A swap between two branches is a jump of the distance between them, and where it happens
    would depend on the grid. Near a cut-on k changes like a square root (largest steps there).
    """
    coarse = _study(*overrides, "frequency.start=10", f"frequency.stop={stop}", "frequency.num=700")
    fine = _study(*overrides, "frequency.start=10", f"frequency.stop={stop}", "frequency.num=1399")
    kc = coarse["wavenumber"].values
    kf = fine["wavenumber"].sel(frequency=coarse["frequency"].values, method="nearest").values
    np.testing.assert_allclose(kc, kf, rtol=0, atol=1e-9 * np.abs(kc).max())
    # 5 Hz steps: at most 0.7 % of max |k| away from the cut-ons, 7 % at the flapping cut-on (measured)
    f = fine["frequency"].values
    steps = np.abs(np.diff(fine["wavenumber"].values, axis=0)).max(axis=1) / np.abs(kc).max()
    cuts = fine["cuton_frequency"].values
    middle = (f[1:] + f[:-1]) / 2
    away = np.all(np.abs(middle[:, None] - cuts) > 0.03 * np.maximum(cuts, 1.0), axis=1)
    print(f"largest step {steps.max():.4f} of max |k|, away from the cut-ons {steps[away].max():.4f}")
    assert steps[away].max() < 0.015 and steps.max() < 0.1


def test_undamped_keeps_loss_factors_zero_and_damped_decays():
    undamped = _study("+experiment=thesis/fig2_4", "study.support=supported")
    damped = _study(*DOUBLE_SUPPORTED_DAMPED)
    assert undamped.attrs["damped"] == 0 and damped.attrs["damped"] == 1 and undamped.attrs["support"] == "continuous"
    # undamped: the propagating bending wave does not decay; with pad/ballast damping it does
    assert _at(undamped, "decay_rate_per_wave", 2000, 1) < 1e-6
    assert _at(damped, "decay_rate_per_wave", 2000, 1) > 0.2


# --------------------------------------------------------------------------------------------
# supported double beam, damped (Fig. 2.7, 2.8, 2.15)
# --------------------------------------------------------------------------------------------


def test_bending_wave_decay_levels_off_near_0_4_db_per_m():
    ds = _study(*DOUBLE_SUPPORTED_DAMPED)
    assert str(ds["wave_label"].sel(wave=1).values) == "I: u_h"
    f = ds["frequency"].values
    decay = ds["decay_rate_per_wave"].sel(wave=1).values
    band = decay[(f >= 2500) & (f <= 6500)]
    print(f"bending decay 2.5-6.5 kHz: min {band.min():.3f}, mean {band.mean():.3f}, max {band.max():.3f} dB/m")
    assert 0.25 < band.mean() < 0.5 and band.min() > 0.25 and band.max() < 0.5
    # the single Timoshenko beam keeps falling (Fig. 2.15): no foot flapping to load the pads
    single = _study(*DOUBLE_SUPPORTED_DAMPED, "rail=uic60_timoshenko")
    assert _at(single, "decay_rate_per_wave", 6000, 1) < 0.2 < _at(ds, "decay_rate_per_wave", 6000, 1)


def test_damped_foot_rotation_wave_is_one_curve():
    """Fig. 2.7: with damping the foot wave forms a single curve, cutting on near the flapping frequency."""
    ds = _study(*DOUBLE_SUPPORTED_DAMPED)
    assert ds["cuton_frequency"].sel(wave=2) == pytest.approx(5576.0, rel=0.005)
    k2 = ds["wavenumber"].sel(wave=2).values
    assert np.max(np.abs(np.diff(k2))) < 1.0


# --------------------------------------------------------------------------------------------
# multiple beam, lateral (Fig. 3.6, 3.9, 3.19)
# --------------------------------------------------------------------------------------------


def test_free_multiple_beam_web_bending_cutons():
    ds = _study("+experiment=thesis/fig3_6")
    cuts = ds["cuton_frequency"]
    assert float(cuts.sel(wave=3)) == pytest.approx(1299.0, rel=0.005)  # Table 3.1, multiple beam I
    assert float(cuts.sel(wave=4)) == pytest.approx(3632.0, rel=0.005)
    assert np.all(cuts.sel(wave=[1, 2]).values == 0.0)  # lateral bending and torsion from 0 Hz


def test_lateral_wave_decay_of_fig_3_19():
    ds = _study("+experiment=thesis/fig3_19")
    f = ds["frequency"].values
    k = ds["wavenumber"].values
    band = (f >= 1000) & (f <= 3000)
    # waves I (lateral bending) and II (torsion) are the two shortest propagating waves here
    ranked = np.argsort(-k[band].real, axis=1)
    assert np.all(ranked[:, 0] == 0) and np.all(ranked[:, 1] == 1)
    assert str(ds["dominant_dof"].sel(wave=1).values) == "v_h"
    bending = ds["decay_rate_per_wave"].sel(wave=1)
    torsion = ds["decay_rate_per_wave"].sel(wave=2)
    rise = bending.sel(frequency=slice(1500, 3000)).values
    print(f"lateral bending decay {rise[0]:.2f} -> {rise[-1]:.2f} dB/m over 1.5-3 kHz")
    assert rise[0] == pytest.approx(0.564, abs=0.005) and rise[-1] == pytest.approx(2.445, abs=0.005)  # railfw
    assert rise[0] == pytest.approx(0.5, abs=0.1) and rise[-1] == pytest.approx(2.5, abs=0.1)  # thesis Fig. 3.9
    assert np.all(np.diff(rise) > 0)  # a steady rise
    peak_band = torsion.sel(frequency=slice(1800, 3000))
    i = int(np.argmax(peak_band.values))
    print(f"torsional decay peak {peak_band.values[i]:.2f} dB/m at {float(peak_band.frequency[i]):.0f} Hz")
    assert peak_band.values[i] == pytest.approx(2.132, abs=0.005)  # railfw (docs/validation.md)
    assert float(peak_band.frequency[i]) == pytest.approx(2355.0, abs=5.0)  # one 5 Hz step
    assert peak_band.values[i] == pytest.approx(2.1, abs=0.1)  # thesis Fig. 3.9
    assert float(peak_band.frequency[i]) == pytest.approx(2300.0, rel=0.03)


# --------------------------------------------------------------------------------------------
# errors before computation
# --------------------------------------------------------------------------------------------


def test_rail_without_waveguide_matrices_is_refused_before_computing(monkeypatch):
    pytest.importorskip("railfw_euler_bernoulli")

    def forbidden(*args, **kwargs):
        raise AssertionError("computation started before validation")

    monkeypatch.setattr("railfw.studies.dispersion.waveguide_modes", forbidden)
    for support in ("free", "supported"):
        cfg = railfw.compose(["+experiment=thesis/fig2_4", "rail=uic60_timoshenko", "rail.model=euler_bernoulli",
                              f"study.support={support}"])
        with pytest.raises(ConfigError) as info:
            railfw.run_study(cfg)
        assert info.value.key == "rail.model" and "euler_bernoulli" in str(info.value)
        assert "waveguide" in str(info.value) and "multi_beam" in str(info.value)


@pytest.mark.parametrize(
    ("override", "key"),
    [("study.support=floating", "study.support"), ("study.damped=maybe", "study.damped"),
     ("study.reference_frequency=9000", "study.reference_frequency"), ("frequency.num=0", "frequency.num")],
)
def test_bad_study_input_names_the_key(override, key):
    with pytest.raises(ConfigError) as info:
        railfw.run_study(railfw.compose(["+experiment=thesis/fig2_4", override]))
    assert info.value.key == key
