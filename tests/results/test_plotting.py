"""The receptance plot shows the data: curves equal the Dataset, and the PNG is not empty."""

from __future__ import annotations

import numpy as np
import pytest

import railfw
from railfw.results.plots import plot_result
from railfw.results.plots.common import receptance_figure


@pytest.fixture(scope="module")
def ds():
    cfg = railfw.compose(["frequency.num=30", "track.num_supports=160", "n_jobs=1"])
    return railfw.run_study(cfg)


def test_figure_curves_are_the_dataset(ds):
    fig = receptance_figure(ds)
    ax_mag, ax_phase, ax_decay = fig.axes
    f = ds["frequency"].values
    point = ax_mag.lines[0]
    np.testing.assert_allclose(point.get_xdata(), f)
    np.testing.assert_allclose(point.get_ydata(), np.abs(ds["receptance"].values))
    transfers = [line for line in ax_mag.lines if line.get_label().startswith("transfer")]
    assert [line.get_label() for line in transfers] == ["transfer 0.9 m", "transfer 1.8 m", "transfer 3.6 m"]
    np.testing.assert_allclose(transfers[1].get_ydata(), np.abs(ds["transfer_receptance"].sel(position=1.8).values))
    np.testing.assert_allclose(ax_phase.lines[0].get_ydata(), np.degrees(np.angle(ds["receptance"].values)))
    np.testing.assert_allclose(ax_decay.lines[0].get_ydata(), ds["decay_rate"].values)
    np.testing.assert_allclose(ax_decay.lines[1].get_ydata(), ds["tdr"].values)
    assert ax_mag.get_xscale() == "log" and ax_mag.get_yscale() == "log"
    assert "timoshenko rail, 160 discrete supports, periodic far field" in fig.texts[0].get_text()
    assert ax_decay.get_xlim() == pytest.approx((f[0], f[-1]))  # the axis ends where the data do


def _ink(png) -> np.ndarray:
    """Per panel (thirds of the image height): fraction of pixels that are neither white nor light grey."""
    from matplotlib.image import imread

    image = imread(png)[..., :3]
    dark = (image < 0.6).any(axis=-1)
    return np.array([part.mean() for part in np.array_split(dark, 3, axis=0)])


def test_png_has_every_panel_drawn(ds, tmp_path):
    from matplotlib.image import imread

    path = plot_result(ds, tmp_path / "result.png")
    height, width = imread(path).shape[:2]
    assert (width, height) == (800, 870)
    ink = _ink(path)
    assert (ink > 0.01).all(), ink  # curves, ticks and labels in all three panels
    blank = ds.copy()
    for name in ("receptance", "transfer_receptance", "decay_rate", "tdr", "sleeper_receptance"):
        blank[name] = blank[name] * np.nan
    empty = _ink(plot_result(blank, tmp_path / "empty.png"))
    assert (ink > 1.25 * empty).all(), (ink, empty)  # the curves themselves are there, not just the axes


def test_log_axes_are_labelled_without_mathtext(ds, tmp_path):
    from railfw.results.plots.common import _power_of_ten, save_png

    assert [_power_of_ten(v) for v in (1e-9, 2e-9, 5e-10, 1.0, 1e3)] == ["10⁻⁹", "2×10⁻⁹", "5×10⁻¹⁰", "10⁰", "10³"]
    assert _power_of_ten(0.0) == _power_of_ten(float("nan")) == ""
    fig = receptance_figure(ds)
    save_png(fig, tmp_path / "result.png")
    ax_mag, _, ax_decay = fig.axes
    receptance_labels = [t.get_text() for t in ax_mag.get_yticklabels() if t.get_text()]
    assert receptance_labels and all(label.startswith("10") for label in receptance_labels), receptance_labels
    assert not any("$" in t.get_text() for ax in fig.axes for t in ax.get_yticklabels() + ax.get_xticklabels())
    decay_labels = {t.get_text() for t in ax_decay.get_yticklabels(minor=True) + ax_decay.get_yticklabels()}
    assert {"1", "2", "5"} <= decay_labels, decay_labels  # dB/m as plain numbers
    frequency_labels = {t.get_text() for t in ax_decay.get_xticklabels(minor=True) + ax_decay.get_xticklabels()}
    assert {"100", "200", "500"} <= frequency_labels, frequency_labels
