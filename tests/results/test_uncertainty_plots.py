"""The plots of a Monte Carlo run, of rail dampers and of a random realisation (issue 24): the bars, bands
and titles are the Dataset's, and nothing is drawn outside the figure."""

from __future__ import annotations

import numpy as np
import pytest

import railfw
from railfw.results.plots.common import receptance_figure, save_png
from railfw.results.plots.pass_by import pass_by_figure
from railfw.results.plots.train_noise import train_noise_figure
from railfw.results.plots.uncertainty import damper_text

CELL = ["+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=II",
        "frequency.num=150"]
SAMPLES = ["study.uncertainty.samples=6"]
PAD = ["study.uncertainty.parameters={track.preload.pad_dynamic_ratio: {distribution: uniform, loc: 0.7, "
       "scale: 0.6, relative: true}}"]
MEASURE = ["study.uncertainty.measure={track.damper.model: tuned_mass, track.damper.masses: [5.0], "
           "track.damper.frequencies: [1000.0], track.damper.loss_factors: [0.3], track.damper.offsets: [0.3]}"]
DAMPER = ["track.damper.model=tuned_mass", "track.damper.masses=[5.0]", "track.damper.frequencies=[1000.0]",
          "track.damper.loss_factors=[0.3]", "track.damper.offsets=[0.3]"]
DAMPER_WORDS = "rail dampers (tuned_mass: 5 kg, tuned to 1000 Hz, η 0.3, 0.3 m from each support)"


def _run(*overrides):
    return railfw.run_study(railfw.compose(["n_jobs=1", *overrides]))


@pytest.fixture(scope="module")
def noise():
    """The Table 8.2 cell B/II, soft pads: 6 samples of the pad ratio, each with and without a 1 kHz damper."""
    return _run(*CELL, *SAMPLES, *PAD, *MEASURE)


@pytest.fixture(scope="module")
def pass_by():
    """The default pass-by: 6 samples of the roughness level, each with and without the damper."""
    return _run("study=pass_by", "study.points_per_band=4", *SAMPLES,
                "study.uncertainty.parameters={study.roughness.offset_db: {distribution: norm, scale: 2.0}}", *MEASURE)


def _labelled(ax, text):
    """The one artist (line or collection) of ``ax`` whose label is ``text``."""
    found = [a for a in [*ax.lines, *ax.collections] if a.get_label() == text]
    assert len(found) == 1, [a.get_label() for a in [*ax.lines, *ax.collections]]
    return found[0]


def _bars(collection):
    """(low, high, y) of each horizontal bar of a LineCollection."""
    segments = np.array(collection.get_segments())
    return segments[:, 0, 0], segments[:, 1, 0], segments[:, 0, 1]


def _inside_figure(fig, artists):
    """Every artist's drawn extent lies within the figure (to a pixel): no label is clipped."""
    renderer = fig.canvas.get_renderer()
    width, height = fig.canvas.get_width_height()
    for artist in artists:
        box = artist.get_window_extent(renderer)
        if box.width > 0:
            assert box.x0 >= -1 and box.x1 <= width + 1 and box.y0 >= -1 and box.y1 <= height + 1, (
                artist, box, width, height)


def _check_levels(ds, fig, rows):
    """The level and difference panels (the last two axes) against ``rows``: (variable, selection)."""
    levels, difference = fig.axes[-2], fig.axes[-1]
    nominal = np.array([float(ds[v].sel(s)) for v, s in rows])
    spread = np.array([ds[f"{v}_quantiles"].sel(s).values for v, s in rows])
    measured = np.array([ds[f"{v}_measure_quantiles"].sel(s).values for v, s in rows])
    paired = np.array([ds[f"{v}_difference_quantiles"].sel(s).values for v, s in rows])
    low, high, y = _bars(_labelled(levels, "5–95 % of 6 samples"))
    np.testing.assert_allclose(low, spread[:, 0] - nominal, atol=1e-9)
    np.testing.assert_allclose(high, spread[:, -1] - nominal, atol=1e-9)
    assert np.all(np.diff(y) < 0)  # the first row on top
    np.testing.assert_array_equal(_labelled(levels, "nominal run").get_xdata(), 0.0)
    low, high, _ = _bars(_labelled(levels, "with the dampers: 5–95 %"))
    np.testing.assert_allclose(low, measured[:, 0] - nominal, atol=1e-9)
    np.testing.assert_allclose(high, measured[:, -1] - nominal, atol=1e-9)
    np.testing.assert_allclose(_labelled(levels, "with the dampers: median").get_xdata(), measured[:, 1] - nominal,
                               atol=1e-9)
    labels = [t.get_text() for t in levels.get_yticklabels()]
    assert labels == [f"{lbl}\n{v:.1f} dB(A)" for lbl, v in zip(_row_labels(rows), nominal, strict=True)]
    bars = [c for c in difference.collections if len(c.get_segments()) == len(rows)]
    low, high, _ = _bars(bars[0])
    np.testing.assert_allclose(low, paired[:, 0], atol=1e-9)
    np.testing.assert_allclose(high, paired[:, -1], atol=1e-9)
    numbers = [t.get_text() for t in difference.texts]
    assert numbers == [f"{d[1]:+.2f} [{d[0]:+.2f}, {d[-1]:+.2f}]" for d in paired]
    lo, hi = difference.get_xlim()
    assert lo <= paired.min() and paired.max() <= hi  # every bar within the panel
    assert "paired difference" in difference.get_title(loc="left")
    return levels, difference


def _row_labels(rows):
    return ["train" if not s else str(s["component"]).replace("_", " ") for _, s in rows]


def test_train_noise_levels_show_the_spread_and_the_paired_difference(noise, tmp_path):
    fig = train_noise_figure(noise)
    band = fig.axes[4]  # the deterministic panels keep their places
    assert "band centre" in band.get_xlabel() and len(fig.axes) == 7
    rows = [("sound_power_level_a", {"component": c}) for c in noise["component"].values]
    levels, difference = _check_levels(noise, fig, rows)
    assert levels.get_position().y1 < band.get_position().y0  # below the band spectra
    rail = list(noise["component"].values).index("rail")
    paired = np.diff(noise["sound_power_level_a_difference_quantiles"].values[[0, -1], rail])[0]
    unpaired = np.diff(noise["sound_power_level_a_measure_quantiles"].values[[0, -1], rail])[0]
    assert 0 < paired < unpaired  # what the difference panel is for: the samples' common part cancels
    title = fig.texts[0].get_text().replace("\n", " ")
    assert "6 Monte Carlo samples over track.preload.pad_dynamic_ratio, bands 5–95 %" in title
    assert f"each with and without {DAMPER_WORDS}" in title
    save_png(fig, tmp_path / "noise.png")
    _inside_figure(fig, [*levels.texts, *difference.texts, *levels.get_yticklabels(), fig.texts[0],
                         levels.get_legend()])


def test_a_deterministic_train_noise_figure_keeps_its_layout():
    fig = train_noise_figure(_run(*CELL))
    assert len(fig.axes) == 5 and tuple(fig.get_size_inches()) == pytest.approx((10.7, 14.2))
    assert "Monte Carlo" not in fig.texts[0].get_text() and "damper" not in fig.texts[0].get_text()


def test_pass_by_levels_and_the_right_axis_fit_the_figure(pass_by, tmp_path):
    from matplotlib.image import imread

    fig = pass_by_figure(pass_by)
    save_png(fig, tmp_path / "pass_by.png")
    rows = [("pass_by_level_a", {})] + [("component_pass_by_level_a", {"component": c})
                                        for c in pass_by["component"].values]
    levels, difference = _check_levels(pass_by, fig, rows)
    # the roughness offset is common to both runs of a sample: the paired difference has no spread
    paired = pass_by["pass_by_level_a_difference_quantiles"].values
    assert paired[-1] - paired[0] < 1e-6 < np.ptp(pass_by["pass_by_level_a_measure_quantiles"].values[[0, -1]])
    right = fig.axes[3]  # the twin of the bottom panel: L_R,TOT
    assert "R,TOT" in right.get_ylabel()
    height, width = imread(tmp_path / "pass_by.png").shape[:2]
    assert (width, height) == tuple(int(round(v)) for v in fig.canvas.get_width_height())
    _inside_figure(fig, [right.yaxis.label, *right.get_yticklabels(), *levels.texts, *difference.texts,
                         fig.texts[0]])


def test_deterministic_pass_by_keeps_the_right_axis_labels(tmp_path):
    fig = pass_by_figure(_run("study=pass_by", "study.points_per_band=4"))
    save_png(fig, tmp_path / "pass_by.png")
    assert len(fig.axes) == 4  # three panels and the twin: no level panel without samples
    right = fig.axes[3]
    _inside_figure(fig, [right.yaxis.label, *right.get_yticklabels(), fig.texts[0]])


def test_receptance_shades_the_tdr_and_decay_rate_quantiles():
    ds = _run("frequency.num=200", *SAMPLES, "study.uncertainty.parameters={track.pad.stiffness: "
              "{distribution: lognorm, s: 0.2}}")
    fig = receptance_figure(ds)
    decay = fig.axes[-1]
    f, q = ds["frequency"].values, ds["decay_rate_quantiles"].values
    vertices = _labelled(decay, "decay rate, 5–95 % of 6 samples").get_paths()[0].vertices
    for edge in (q[0], q[-1]):  # both edges of the band are the outer quantiles at every frequency
        gap = np.min(np.hypot(vertices[:, None, 0] - f, vertices[:, None, 1] - edge), axis=0)
        assert gap.max() < 1e-9 * max(1.0, edge.max())
    tdr = _labelled(decay, "TDR, 5–95 % of 6 samples").get_paths()[0].vertices[:, 1]
    for edge in ds["tdr_quantiles"].values[[0, -1]]:
        assert np.all(np.min(np.abs(tdr[:, None] - edge), axis=0) < 1e-12)
    assert np.ptp(q[-1] - q[0]) > 0  # a real band, of varying width
    title = fig.texts[0].get_text().replace("\n", " ")
    assert "6 Monte Carlo samples over track.pad.stiffness, bands 5–95 %" in title


def test_titles_name_the_dampers_and_the_random_realisation():
    damped = receptance_figure(_run("frequency.num=60", *DAMPER))
    assert DAMPER_WORDS in damped.texts[0].get_text().replace("\n", " ")
    assert not [c for c in damped.axes[-1].collections if "samples" in str(c.get_label())]  # no band
    plain = receptance_figure(_run("frequency.num=60"))
    assert tuple(plain.get_size_inches()) == pytest.approx((8.0, 8.7))  # the default figure unchanged
    assert "damper" not in plain.texts[0].get_text() and "random" not in plain.texts[0].get_text()
    one = _run(*CELL, "frequency.num=60", "track.random.spacing=[0.5,0.7]", "track.random.sample=3")
    assert "random track, realisation 3" in train_noise_figure(one).texts[0].get_text().replace("\n", " ")


def test_damper_words_for_several_masses_and_plugin_keys():
    node = {"model": "my_damper", "masses": [5.0, 2.5], "frequencies": [800.0, 1600.0], "loss_factors": None,
            "offsets": [0.15, 0.45], "impedance_file": "pad.csv"}
    assert damper_text(node) == ("rail dampers (my_damper: 5, 2.5 kg, tuned to 800, 1600 Hz, 0.15, 0.45 m from each "
                                 "support, impedance_file pad.csv)")
    assert damper_text({"model": None, "masses": [5.0]}) is None and damper_text(None) is None
