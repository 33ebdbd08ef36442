"""The study plots show what their thesis figures show (issue 25): the curves are the Dataset's."""

from __future__ import annotations

import re

import numpy as np

import railfw
from railfw.results.plots.common import _major_ticks, receptance_figure, wrap_title
from railfw.results.plots.comparison import comparison_figure
from railfw.results.plots.preload import SUPPORT_PANELS, preload_figure
from railfw.results.plots.train_noise import train_noise_figure


def _run(*overrides):
    return railfw.run_study(railfw.compose(["n_jobs=1", *overrides]))


def test_wheel_figure_plots_the_ratio_and_the_interaction_force():
    ds = _run("+experiment=thesis/fig6_8", "frequency.num=60")
    fig = receptance_figure(ds)
    ratio_ax = fig.axes[2]
    lines = {line.get_label(): line for line in ratio_ax.lines}
    ratio = next(v for k, v in lines.items() if "alpha_w" in k)
    force = next(v for k, v in lines.items() if "P/F" in k and "1.8 m" in k)
    np.testing.assert_allclose(ratio.get_ydata(), np.abs(ds["receptance_ratio"].values))
    np.testing.assert_allclose(force.get_ydata(), np.abs(ds["interaction_force"].values[0]))
    for ax in fig.axes:  # legends right of the axes: they cover no curve
        legend = ax.get_legend()
        if legend is not None:
            assert legend.get_bbox_to_anchor().x0 > ax.get_window_extent().x1 - 1


def test_preload_figure_plots_the_preloads_of_tables_4_3_and_4_4():
    ds = _run("+experiment=thesis/tab4_3")
    axes = preload_figure(ds).axes
    assert [ax.get_ylabel() for ax in axes[2:]] == [label for _, label, _ in SUPPORT_PANELS]
    pad = axes[2].lines[0]  # soft ballast, load above a sleeper
    sub = ds.sel(ballast_class="soft", excitation="sleeper")
    np.testing.assert_allclose(pad.get_ydata(), sub["pad_preload"].values / 1e3)
    assert 40.0 < pad.get_ydata().max() < 50.0  # kN under the 75 kN wheel (railfw 43.4 kN, docs/theory/preload.md)


def test_train_noise_figure_keeps_the_band_axis_apart_and_writes_units():
    ds = _run("+experiment=thesis/fig8_15", "frequency.num=120")
    fig = train_noise_figure(ds)
    narrow, band = fig.axes[:4], fig.axes[4]
    assert narrow[3].get_xlabel() == "frequency (Hz)" and "band centre" in band.get_xlabel()
    assert band.get_shared_x_axes().get_siblings(band) == [band]
    text = " ".join(ax.get_ylabel() for ax in fig.axes) + " ".join(
        line.get_label() for ax in fig.axes for line in ax.lines)
    assert "µm" in text and not re.search(r"\bum\b", text)
    assert "alpha_R" not in text.replace(r"\alpha_R", "")  # α by mathtext only
    assert "dB re 1 m³/s²" in narrow[3].get_ylabel()


def test_long_titles_wrap_and_narrow_log_axes_get_labels():
    title = "wheels at " + ", ".join(f"{z:g}" for z in np.arange(-21.6, 27, 1.8)) + " m"
    wrapped = wrap_title(title, 8.0)
    assert "\n" in wrapped and max(len(line) for line in wrapped.split("\n")) <= 120
    assert _major_ticks(3e-10, 4e-9) == 1 and _major_ticks(2e-9, 8e-9) == 0 and _major_ticks(1e-10, 1e-8) == 3


def test_comparison_top_axis_has_several_tick_labels(tmp_path):
    from railfw.results.plots.common import save_png

    ds = _run("+experiment=thesis/fig4_11", "frequency.num=80")
    fig = comparison_figure(ds)
    save_png(fig, tmp_path / "result.png")  # the tick labels are set while saving
    top = fig.axes[0]
    labels = [t.get_text() for t in top.get_yticklabels() + top.get_yticklabels(minor=True)
              if t.get_text() and top.get_ylim()[0] <= t.get_position()[1] <= top.get_ylim()[1]]
    assert len(labels) >= 3, labels
    assert "1 × 75 kN, varying foundation" in fig.texts[0].get_text()


def test_cases_figure_keeps_a_negative_decay_rate_on_a_linear_axis_and_the_legend_below_the_label():
    import xarray as xr

    from railfw.results.plots.cases import cases_figure

    f = np.linspace(50.0, 1500.0, 40)

    def case(shift: float) -> xr.Dataset:
        ds = xr.Dataset({"receptance": ("frequency", (1e-9 + 0j) * (1 + shift) * np.ones(f.size)),
                         "decay_rate": ("frequency", np.linspace(-0.4, 5.0, f.size) + shift)},
                        coords={"frequency": f}, attrs={"study": "receptance"})
        return ds

    fig = cases_figure([("a", case(0.0)), ("b", case(0.5))])
    axes = fig.axes
    assert axes[0].get_yscale() == "log"  # |receptance| > 0
    assert axes[-1].get_yscale() == "linear"  # the decay rate dips below 0 (thesis fig4_11)
    fig.canvas.draw()  # the axis label is placed at drawing
    renderer = fig.canvas.get_renderer()
    label = axes[-1].xaxis.label.get_window_extent(renderer)
    legend = fig.legends[0].get_window_extent(renderer)
    assert legend.y1 <= label.y0 + 1  # the legend sits below the axis label, not on it
