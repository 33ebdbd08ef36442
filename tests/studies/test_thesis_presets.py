"""Thesis presets of chapters 2 and 3 (``+experiment=thesis/fig*``): they compose, run, and their
headline numbers hold (docs/validation.md; the thesis values are read off its plots).

Values measured with the presets (1 Hz grids where the preset has them; the coarser test grids
give the same to the grid step):

* fig2_9 (continuous, double beam, eta_r = 0): peaks 76, 544, 5705 Hz (thesis ~80, 520, 5600; the
  ballast loss factor 1.0 pulls the first maximum below 80 Hz); foot/head 8.6 at 5626 Hz (up to x10).
* fig2_12 (discrete, 80/81 supports, eta_r = 0.01): mid-span pinned-pinned 1066 Hz (1050), trough
  2841 Hz at mid-span and above a sleeper (2800), third pinned-pinned 4564 (4600), flapping peak
  5611 (5600), foot trough 5824 / 5728 Hz (5700); above a sleeper the pinned-pinned is a dip at 1102 Hz.
* fig2_15: decay over 25 spans 4-19 dB/m below 500 Hz, 0.55-1.3 dB/m above 2 kHz, dip at 1052 Hz;
  the continuous model without rail damping lies below it at high frequency (at most 0.66 of it).
* fig3_10 (continuous, multiple beam I): peaks 94, 163, 389, 1481, 3660 Hz (100, 160, 380, 1400, 3600).
* fig3_12 (discrete, d = 0.6 m): bending pinned-pinned 483 Hz (~500), above a sleeper a trough at
  501 Hz; torsional pinned-pinned in the foot displacement 847 Hz (850-900), web pinned-pinned in
  the head rotation 1632 Hz (~1700). fig3_13 (d = 0.7 m): bending pinned-pinned 374 Hz.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError
from railfw.kernels.peaks import peaks, troughs
from railfw.results.netcdf import open_result, save_result, validate_dataset
from railfw.results.plots import plot_result
from railfw.studies.comparison import ExcitationComparisonStudy

#: chapters 2 and 3 (the loaded-track presets fig4_*, fig7_* are tested in tests/test_preload_presets.py)
PRESETS = sorted(p.stem for p in (Path(railfw.CONFIG_DIR) / "experiment" / "thesis").glob("fig[23]_*.yaml"))
#: coarser grids for the heavier presets (the presets themselves use 1 Hz steps)
FAST = {
    "fig2_9": ("frequency.num=3226",),  # 2 Hz
    "fig2_12": ("frequency.num=1291",),  # 5 Hz
    "fig3_10": ("frequency.num=991",),
    "fig3_12": ("frequency.num=991",),
    "fig3_13": ("frequency.num=991",),
    # wheels (chapters 6-7): 10-20 Hz steps
    "fig6_6": ("frequency.num=496",),
    "fig6_7": ("frequency.num=496",),
    "fig6_8": ("frequency.num=496",),
    "fig6_11": ("frequency.num=199",),
    "fig6_12": ("frequency.num=199",),
    "fig6_16": ("frequency.num=496",),
    "fig6_18": ("frequency.num=199",),
    "fig6_20": ("frequency.num=391",),
    "fig7_6": ("frequency.num=246",),
    "fig7_8": ("frequency.num=246",),
    # random track (ch. 5): 10 Hz and 4 of the 100 samples (tests/test_random_track.py has the numbers)
    **{f"fig5_{n}": ("frequency.num=146", "study.samples=4") for n in range(6, 12)},
}


@functools.cache
def _study(name: str, *extra: str):
    return railfw.run_study(railfw.compose(["n_jobs=1", f"+experiment=thesis/{name}", *FAST.get(name, ()), *extra]))


def _extremum(ds, variable, low, high, kind=np.argmax, **sel):
    f = ds["frequency"].values
    values = np.abs(ds[variable].sel(**sel).values) if sel else np.abs(ds[variable].values)
    band = (f >= low) & (f <= high)
    return float(f[band][kind(values[band])])


def test_the_issue_presets_exist():
    issue = {"fig2_4", "fig2_9", "fig2_12", "fig2_15", "fig3_6", "fig3_10", "fig3_12", "fig3_13", "fig3_19"}
    assert set(PRESETS) >= issue


@pytest.mark.parametrize("name", PRESETS)
def test_preset_composes_and_runs(name):
    cfg = railfw.compose([f"+experiment=thesis/{name}"])
    assert cfg.study.name in ("dispersion", "receptance", "excitation_comparison", "roughness_response", "random_track")
    ds = _study(name)
    validate_dataset(ds)
    assert ds.attrs["study"] == cfg.study.name and ds.sizes["frequency"] > 100
    assert ds["frequency"].values[0] == cfg.frequency.start and ds["frequency"].values[-1] == cfg.frequency.stop


# --------------------------------------------------------------------------------------------
# chapter 2: double Timoshenko beam, vertical
# --------------------------------------------------------------------------------------------


def test_fig2_9_continuous_peaks_and_foot_response():
    ds = _study("fig2_9")
    assert ds.attrs["support"] == "continuous" and ds.attrs["rail_model"] == "double_timoshenko"
    f = ds["frequency"].values
    found = peaks(f, ds["receptance"].values, prominence_db=0.5)
    print("fig2_9 peaks", found)
    assert found.size == 3
    assert found == pytest.approx([76.0, 544.0, 5705.0], abs=2.0)  # railfw (docs/validation.md), one 2 Hz step
    assert found == pytest.approx([80.0, 520.0, 5600.0], rel=0.06)  # thesis plot readings
    ratio = np.abs(ds["foot_response"].values / ds["receptance"].values)
    i = int(np.argmax(ratio))
    print(f"fig2_9 foot/head {ratio[i]:.2f} at {f[i]:.0f} Hz")
    assert ratio[i] == pytest.approx(8.62, rel=0.01) and f[i] == pytest.approx(5626.0, abs=2.0)  # railfw
    assert 7.5 < ratio[i] < 10.0 and f[i] == pytest.approx(5600.0, rel=0.01)  # thesis: up to x10 near 5600 Hz
    assert np.all(ratio[f < 2000] < 1.25)  # foot and head alike below 2 kHz


def test_fig2_12_midspan_and_above_sleeper():
    ds = _study("fig2_12")
    assert ds.sizes["excitation"] == 2 and list(ds["excitation"].values) == ["midspan", "sleeper"]
    assert list(ds["num_supports"].values) == [80, 81]  # 2N and 2N + 1 (sec. 2.5.3)
    assert ds["receptance"].dims == ("excitation", "frequency")
    mid = dict(excitation="midspan")
    above = dict(excitation="sleeper")
    pinned = _extremum(ds, "receptance", 900, 1200, **mid)
    trough = _extremum(ds, "receptance", 2600, 3050, np.argmin, **mid)
    print("fig2_12 mid-span pinned-pinned", pinned, "trough", trough)
    step = 5.0  # FAST grid; first railfw's value (docs/validation.md) within a step, then the thesis reading
    assert pinned == pytest.approx(1066.0, abs=step) and pinned == pytest.approx(1050.0, rel=0.02)
    assert trough == pytest.approx(2841.0, abs=step) and trough == pytest.approx(2800.0, rel=0.02)
    trough_above = _extremum(ds, "receptance", 2600, 3050, np.argmin, **above)
    assert trough_above == pytest.approx(2841.0, abs=step) and trough_above == pytest.approx(2800.0, rel=0.02)
    third = _extremum(ds, "receptance", 4300, 4900, **mid)
    assert third == pytest.approx(4564.0, abs=step) and third == pytest.approx(4600.0, rel=0.01)
    flapping = _extremum(ds, "foot_response", 5550, 6000, **mid)
    assert flapping == pytest.approx(5611.0, abs=step) and flapping == pytest.approx(5600.0, rel=0.01)
    for where, computed in ((mid, 5824.0), (above, 5728.0)):
        foot_trough = _extremum(ds, "foot_response", 5550, 6000, np.argmin, **where)
        assert foot_trough == pytest.approx(computed, abs=step) and foot_trough == pytest.approx(5700.0, rel=0.025)
    # above a sleeper the pinned-pinned frequency is a dip, not a peak
    dip = _extremum(ds, "receptance", 900, 1200, np.argmin, **above)
    assert dip == pytest.approx(1102.0, abs=step) and dip == pytest.approx(1050.0, rel=0.06)
    # below ~800 Hz both excitations give the same two peaks (80, 520 Hz)
    f = ds["frequency"].values
    low = f < 700
    for where in (mid, above):
        found = peaks(f[low], ds["receptance"].sel(**where).values[low], prominence_db=0.5)
        assert found.size == 2
        assert found == pytest.approx([75.0, 505.0], abs=step)  # railfw (docs/validation.md)
        assert found == pytest.approx([80.0, 520.0], rel=0.07)  # thesis plot readings


def test_fig2_15_decay_rate_over_25_spans():
    ds = _study("fig2_15")
    assert ds.attrs["decay_distance"] == pytest.approx(15.0) and ds.attrs["num_supports"] == 80
    f = ds["frequency"].values
    decay = ds["decay_rate"].values
    assert np.all(decay[f <= 500] > 3.0)  # high at low frequency
    assert np.all((decay[f >= 2000] > 0.4) & (decay[f >= 2000] < 1.5))  # low at high frequency
    dip = _extremum(ds, "decay_rate", 900, 1200, np.argmin)  # pinned-pinned; 400 log steps of 1 %
    assert dip == pytest.approx(1052.0, rel=0.011) and dip == pytest.approx(1050.0, rel=0.015)
    # the continuous model without rail damping underestimates the decay at high frequency (Fig. 2.15)
    continuous = railfw.run_study(railfw.compose([
        "n_jobs=1", "+experiment=thesis/fig2_4", "study.support=supported", "study.damped=true",
        "frequency.start=100", "frequency.stop=5000", "frequency.num=491"]))
    bending = continuous["decay_rate_per_wave"].sel(wave=1).interp(frequency=f).values
    high = f >= 2000
    assert np.all(bending[high] < 0.8 * decay[high])


# --------------------------------------------------------------------------------------------
# chapter 3: multiple beam, lateral
# --------------------------------------------------------------------------------------------


def test_fig3_10_continuous_lateral_peaks():
    ds = _study("fig3_10")
    assert ds.attrs["support"] == "continuous" and ds.attrs["rail_model"] == "multi_beam"
    found = peaks(ds["frequency"].values, ds["receptance"].values, prominence_db=0.1)
    print("fig3_10 peaks", found)
    step = 5.0  # FAST grid
    assert found == pytest.approx([94.0, 163.0, 389.0, 1481.0, 3660.0], abs=step)  # railfw (docs/validation.md)
    # thesis plot readings; the supports stiffen the web-bending cut-on, so 1400 Hz sits 5.8 % higher
    assert found == pytest.approx([100.0, 160.0, 380.0, 1400.0, 3600.0], rel=0.065)
    assert "cross_receptance" in ds and ds["cross_receptance"].sizes["output"] == 4


def test_fig3_12_discrete_lateral_pinned_pinned():
    ds = _study("fig3_12")
    assert ds.sizes["excitation"] == 2 and ds.attrs["spacing"] == pytest.approx(0.6)
    mid = dict(excitation="midspan")
    bending = _extremum(ds, "receptance", 400, 600, **mid)
    print("fig3_12 bending pinned-pinned", bending)
    step = 5.0  # FAST grid; railfw's values from docs/validation.md, thesis values as plot readings
    assert bending == pytest.approx(484.0, abs=step) and bending == pytest.approx(500.0, rel=0.04)
    trough = _extremum(ds, "receptance", 400, 600, np.argmin, excitation="sleeper")
    assert trough == pytest.approx(500.0, abs=step) and trough == pytest.approx(bending, rel=0.04)
    foot = _extremum(ds, "cross_receptance", 750, 1000, output="foot_displacement", **mid)
    assert foot == pytest.approx(846.0, abs=step) and 850.0 * 0.99 <= foot <= 900.0  # torsional pinned-pinned (b)
    web = _extremum(ds, "cross_receptance", 1400, 1900, output="head_rotation", **mid)
    assert web == pytest.approx(1632.0, abs=step) and web == pytest.approx(1700.0, rel=0.045)  # web (c)
    f = ds["frequency"].values
    low = f < 300  # below ~400 Hz mid-span and above-sleeper responses are almost the same
    ratio = np.abs(ds["receptance"].sel(**mid).values / ds["receptance"].sel(excitation="sleeper").values)
    assert np.all(np.abs(np.log(ratio[low])) < np.log(1.15))


def test_fig3_13_larger_span_lowers_the_pinned_pinned_frequency():
    short, long = _study("fig3_12"), _study("fig3_13")
    assert long.attrs["spacing"] == pytest.approx(0.7)
    pinned_06 = _extremum(short, "receptance", 300, 600, excitation="midspan")
    pinned_07 = _extremum(long, "receptance", 300, 600, excitation="midspan")
    print("pinned-pinned d = 0.6 / 0.7 m:", pinned_06, pinned_07)
    assert pinned_07 == pytest.approx(374.0, abs=5.0)  # railfw, docs/validation.md
    assert pinned_07 < 0.85 * pinned_06
    assert pinned_07 / pinned_06 > (0.6 / 0.7) ** 2 * 0.95  # about 1/d^2 (Euler beam), a little less
    # the other peaks and troughs of Fig. 3.12/3.13 move down with them (measured at d = 0.6 / 0.7 m:
    # mid-span peaks 483, 659, 846 / 374, 526, 662 Hz; above-sleeper troughs 501, 674, 1224 / 391, 537, 768 Hz)
    f = short["frequency"].values
    above_200 = f > 200
    for kind, excitation in ((peaks, "midspan"), (troughs, "sleeper")):
        first = [kind(f[above_200], ds["receptance"].sel(excitation=excitation).values[above_200], 1.0)[:3]
                 for ds in (short, long)]
        print(kind.__name__, excitation, first)
        assert np.all(first[1] < first[0])
    # above a sleeper the bending pinned-pinned frequency is still a trough
    dip = _extremum(long, "receptance", 0.85 * pinned_07, 1.15 * pinned_07, np.argmin, excitation="sleeper")
    assert dip == pytest.approx(391.0, abs=5.0) and dip == pytest.approx(pinned_07, rel=0.06)


# --------------------------------------------------------------------------------------------
# the excitation_comparison study itself
# --------------------------------------------------------------------------------------------


def test_comparison_reuses_the_receptance_study():
    ds = _study("fig2_12")
    single = railfw.run_study(railfw.compose([
        "n_jobs=1", "+experiment=thesis/fig2_12", *FAST["fig2_12"], "study=receptance", "study.excitation=sleeper",
        "study.tdr=false"]))
    np.testing.assert_array_equal(ds["receptance"].sel(excitation="sleeper").values, single["receptance"].values)
    np.testing.assert_array_equal(ds["decay_rate"].sel(excitation="sleeper").values, single["decay_rate"].values)
    assert ds.attrs["study"] == "excitation_comparison" and ds.attrs["excitation"] == "midspan, sleeper"
    for name in ds.variables:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs


def test_comparison_summary_plot_and_netcdf(tmp_path):
    ds = _study("fig3_12")
    metrics = ExcitationComparisonStudy().summary(ds)
    assert {"midspan_max_receptance_db", "sleeper_max_receptance_db", "sleeper_mean_decay_rate"} <= set(metrics)
    assert plot_result(ds, tmp_path / "result.png").stat().st_size > 50_000
    back = open_result(save_result(ds, tmp_path / "result.nc"))
    np.testing.assert_array_equal(back["cross_receptance"].values, ds["cross_receptance"].values)
    assert list(back["excitation"].values) == ["midspan", "sleeper"]


@pytest.mark.parametrize(
    ("override", "key"),
    [("study.excitations=[midspan,quarter]", "study.excitations"), ("study.excitations=[]", "study.excitations"),
     ("study.excitations=[sleeper,sleeper]", "study.excitations"), ("study.excitation=midspan", "study.excitation"),
     ("track.num_supports=20", "track.num_supports")],
)
def test_comparison_validates_before_computing(override, key, monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("computation started before validation")

    monkeypatch.setattr("railfw.parallel.sweep.map_chunks", forbidden)
    with pytest.raises(ConfigError) as info:
        railfw.run_study(railfw.compose(["n_jobs=1", "+experiment=thesis/fig2_12", override]))
    assert info.value.key == key
