"""Thesis numbers for the single Timoshenko track (ch. 5.4, ch. 6.2; docs/validation.md).

The frequencies the thesis gives are read off its plots; the values railfw computes are recorded in
docs/validation.md. Each feature is asserted twice: at railfw's value within one grid step (1 Hz, the
presets' resolution: catches any real change of the model) and at the thesis value within the
plot-reading tolerance. Each run goes through the public API with the thesis presets.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

import railfw
from railfw.kernels.peaks import nearest, peaks, troughs


@functools.cache
def _study(*overrides: str):
    return railfw.run_study(railfw.compose(["n_jobs=1", *overrides]))


#: frequency step of the thesis presets, Hz
STEP = 1.0


def _check(found, computed, thesis, rel):
    """``found`` is railfw's documented value within one grid step and the thesis value within ``rel``."""
    assert found == pytest.approx(computed, abs=STEP)
    assert found == pytest.approx(thesis, rel=rel)


def _extrema(ds, low, high, kind=peaks, prominence=0.3):
    f = ds["frequency"].values
    found = kind(f, ds["receptance"].values, prominence_db=prominence)
    return found[(found >= low) & (found <= high)]


def test_ch5_midspan_pinned_pinned_peak_at_1045_hz():
    ds = _study("+experiment=thesis/ch5_uniform")
    pinned = _extrema(ds, 900, 1200)
    assert pinned.size == 1
    _check(pinned[0], 1048, 1045, rel=0.005)


def test_ch5_first_track_resonance_near_130_hz():
    ds = _study("+experiment=thesis/ch5_uniform")
    _check(_extrema(ds, 50, 1500)[0], 132, 130, rel=0.02)


def test_ch5_above_sleeper_the_pinned_pinned_frequency_is_a_dip():
    ds = _study("+experiment=thesis/ch5_uniform", "study.excitation=sleeper")
    dip = _extrema(ds, 900, 1200, kind=troughs)
    assert dip.size == 1
    _check(dip[0], 1056, 1045, rel=0.015)
    mid = _study("+experiment=thesis/ch5_uniform")
    at = int(np.argmin(np.abs(ds["frequency"].values - dip[0])))
    assert abs(ds["receptance"].values[at]) < 0.5 * abs(mid["receptance"].values[at])


@pytest.mark.parametrize("preset", ["ch6_continuous", "ch6_discrete"])
def test_ch6_track_resonances_near_80_and_530_hz(preset):
    ds = _study(f"+experiment=thesis/{preset}")
    found = _extrema(ds, 50, 800)
    # measured 75.5 (continuous), 75 Hz (discrete): the ballast loss factor 1.0 pulls the receptance
    # maximum below the 80 Hz natural frequency (79.5 Hz with eta_b = 0.1; docs/validation.md)
    computed = {"ch6_continuous": (76, 549), "ch6_discrete": (75, 526)}[preset]
    _check(nearest(found, 80), computed[0], 80, rel=0.07)
    _check(nearest(found, 530), computed[1], 530, rel=0.04)


def test_ch6_discrete_pinned_pinned_features():
    mid = _study("+experiment=thesis/ch6_discrete")
    above = _study("+experiment=thesis/ch6_discrete", "study.excitation=sleeper")
    _check(nearest(_extrema(mid, 900, 1300), 1050), 1058, 1050, rel=0.01)
    _check(nearest(_extrema(mid, 4200, 5000), 4600), 4569, 4600, rel=0.01)
    # second pinned-pinned (wavelength = span): a trough for both excitation points
    for ds in (mid, above):
        _check(nearest(_extrema(ds, 2500, 3100, kind=troughs), 2800), 2816, 2800, rel=0.01)
    # above a sleeper the first pinned-pinned frequency is a dip
    _check(nearest(_extrema(above, 900, 1300, kind=troughs), 1050), 1095, 1050, rel=0.05)


@pytest.mark.parametrize("preset", ["ch6_continuous", "ch6_discrete"])
def test_ch6_decay_rate_highest_near_300_hz(preset):
    ds = _study(f"+experiment=thesis/{preset}")
    f = ds["frequency"].values
    peak = f[np.argmax(ds["decay_rate"].values)]
    _check(peak, {"ch6_continuous": 300, "ch6_discrete": 296}[preset], 300, rel=0.02)
    assert ds["decay_rate"].values.max() > 5 * np.median(ds["decay_rate"].values[f > 1500])
