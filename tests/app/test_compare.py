"""railfw-compare and the sweep's comparison: one variable of each run in one figure, a metrics table."""

from __future__ import annotations

import csv
import logging
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from sweep_store import BALLASTS, PADS

from railfw.app import compare as compare_module
from railfw.app import sweep_hooks
from railfw.results.netcdf import open_result
from railfw.results.plots.overlay import overlay


def _parent(store):
    from mlflow.tracking import MlflowClient

    client = MlflowClient(tracking_uri=store.uri)
    experiment = client.get_experiment_by_name("thesis/ch5_uniform")
    [parent] = client.search_runs([experiment.experiment_id], filter_string="attributes.run_name = 'sweep'")
    return client, parent


def test_the_sweep_logs_its_comparison_figure_and_table_to_the_parent_run(sweep_store):
    client, parent = _parent(sweep_store)
    logged = {a.path for a in client.list_artifacts(parent.info.run_id, "comparison")}
    assert logged == {"comparison/comparison_receptance.png", "comparison/comparison.csv"}
    assert parent.data.tags["railfw.comparison"] == "comparison/comparison_receptance.png"
    [folder] = sweep_store.runs_dir.glob("multirun/*/*/comparison.csv")
    from matplotlib.image import imread

    assert imread(folder.parent / "comparison_receptance.png").shape[:2] == (510, 800)
    with folder.open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 4
    assert {(r["track.pad.stiffness"], r["track.ballast.stiffness"]) for r in rows} == {
        (str(float(p)), str(float(b))) for p in PADS for b in BALLASTS}
    assert "sweep comparison of 4 runs (receptance)" in sweep_store.sweep_log
    assert f"(id {parent.info.run_id})" in sweep_store.sweep_log  # the id to paste into railfw-compare
    assert f"compare its jobs: railfw-compare {parent.info.run_id}" in sweep_store.sweep_log


def test_compare_overlays_each_job_of_a_sweep_with_its_own_data(sweep_store, tmp_path):
    client, parent = _parent(sweep_store)
    done = compare_module.compare([parent.info.run_id], sweep_store.uri, out_dir=tmp_path, log_to_parent=False)
    assert done.parent is None and done.variable == "receptance" and done.png.is_file()
    assert len(done.overlay.lines) == 4 and done.overlay.log_y
    assert sorted(line.label for line in done.overlay.lines) == sorted(
        f"ballast.stiffness={b} pad.stiffness={p}" for p in PADS for b in BALLASTS)
    for run, line in zip(done.runs, done.overlay.lines, strict=True):
        ds = open_result(Path(run.data.tags["railfw.output_dir"]) / "result.nc")
        np.testing.assert_allclose(line.x, ds["frequency"].values)
        np.testing.assert_allclose(line.y, np.abs(ds["receptance"].values), rtol=1e-12)
    pair = ("ballast.stiffness=1e8 pad.stiffness=1e8", "ballast.stiffness=1e8 pad.stiffness=3e8")
    [low, high] = [line.y for line in done.overlay.lines if line.label in pair]
    assert not np.allclose(low, high, rtol=0.05, atol=0.0)  # the curves differ: each run's own data is drawn
    assert len(done.rows) == 4
    for run, row in zip(done.runs, done.rows, strict=True):
        assert float(row["first_peak_frequency_hz"]) == pytest.approx(run.data.metrics["first_peak_frequency_hz"])
        assert row["run_name"] == run.info.run_name and not any(k.startswith("curve/") for k in row)
    assert len(list(csv.DictReader(done.csv.open()))) == 4


def test_compare_by_run_ids_and_by_experiment_from_the_command_line(sweep_store, tmp_path, capsys):
    client, parent = _parent(sweep_store)
    jobs = client.search_runs([parent.info.experiment_id],
                              filter_string=f"tags.mlflow.parentRunId = '{parent.info.run_id}'")
    two = [r.info.run_id for r in jobs if r.data.params["track.ballast.stiffness"] == "100000000.0"]
    done = compare_module.compare(two, sweep_store.uri, variable="decay_rate", out_dir=tmp_path, log_to_parent=False)
    assert [line.label for line in done.overlay.lines] == [f"pad.stiffness={r.data.params['track.pad.stiffness'][:1]}e8"
                                                           for r in done.runs]  # only the param that differs
    assert done.overlay.log_y  # decay rates on a log axis, as the study's plot
    status = compare_module.main(["receptance", "--uri", sweep_store.uri, "--out", str(tmp_path), "--no-log"])
    out = capsys.readouterr().out
    assert status == 0 and "[1] pad.stiffness=3.44e8 frequency.num=30 solver.far_field=periodic" in out
    assert "first_peak_frequency_hz" in out and f"figure: {tmp_path / 'comparison_receptance.png'}" in out


@pytest.mark.parametrize(("args", "message"), [
    (["nosuch"], "railfw-compare: error: experiment 'nosuch': not found (the store holds: "),
    (["receptance", "--variable", "nope"], "railfw-compare: error: 'nope' is not in the result of "),
    (["0123456789abcdef0123456789abcdef"], "railfw-compare: error: run 0123456789abcdef0123456789abcdef: not found"),
])
def test_nothing_to_compare_is_one_line_and_status_2(sweep_store, tmp_path, capsys, args, message):
    assert compare_module.main([*args, "--uri", sweep_store.uri, "--out", str(tmp_path)]) == 2
    [line] = capsys.readouterr().err.splitlines()
    assert line.startswith(message), line


def test_a_failed_comparison_never_fails_the_sweep(tmp_path, caplog, monkeypatch):
    caplog.set_level(logging.INFO, logger="railfw")
    monkeypatch.delenv("RAILFW_MLFLOW_EXPERIMENT", raising=False)
    uri = f"sqlite:///{tmp_path / 'empty.db'}"
    sweep_hooks.at_end((uri, "0123456789abcdef0123456789abcdef"), tmp_path)  # no such run: warns, returns
    warnings = [r for r in caplog.records if r.levelno >= logging.WARNING]
    assert len(warnings) == 1 and warnings[0].getMessage().startswith("could not compare the sweep's runs: ")


def test_overlay_draws_one_curve_per_run_and_entry_with_its_units(tmp_path):
    f = np.array([100.0, 200.0, 400.0])
    def result(scale):
        return xr.Dataset({
            "transfer_receptance": (("position", "frequency"), scale * np.array([[1, 2, 3], [4, 5, 6]]) * (1 + 1j),
                                    {"units": "m/N", "long_name": "transfer receptance"}),
            "level": ("frequency", scale * np.array([-150.0, -160.0, -170.0]), {"units": "dB re 1 m/N"})},
            coords={"frequency": f, "position": [0.9, 3.6]})
    both = overlay([result(1.0), result(2.0)], "transfer_receptance", ["a", "b"], tmp_path / "x.png")
    assert [line.label for line in both.lines] == ["a, position=0.9", "a, position=3.6", "b, position=0.9",
                                                   "b, position=3.6"]
    np.testing.assert_allclose(both.lines[3].y, 2.0 * np.abs(np.array([4, 5, 6]) * (1 + 1j)))
    assert both.log_y and both.path.is_file()
    assert both.figure.axes[0].get_ylabel() == "|transfer receptance| (m/N)"
    picked = overlay([result(1.0)], "transfer_receptance", ["a"], select={"position": 1.0})
    assert [line.label for line in picked.lines] == ["a"]  # nearest position, 0.9 m
    np.testing.assert_allclose(picked.lines[0].y, np.abs(np.array([1, 2, 3]) * (1 + 1j)))
    levels = overlay([result(1.0)], "level", ["a"])
    assert not levels.log_y and levels.figure.axes[0].get_xscale() == "log"  # levels in dB: linear y
    with pytest.raises(KeyError, match="'nope' is not in the result of a"):
        overlay([result(1.0)], "nope", ["a"])


def test_unset_params_do_not_make_a_difference_and_metrics_sort_by_number():
    from types import SimpleNamespace

    from railfw.app import compare as cmp

    def run(params, metrics=None):
        return SimpleNamespace(data=SimpleNamespace(params=params, metrics=metrics or {}),
                               info=SimpleNamespace(run_id="0" * 32, run_name="r"))

    runs = [run({"track.pad.stiffness": "1e8", "frequency.file": "None"}, {"tdr_1000Hz": 1.0, "tdr_100Hz": 2.0}),
            run({"track.pad.stiffness": "3e8"}, {"tdr_125Hz": 3.0}),
            run({"track.pad.stiffness": "3e8", "frequency.file": "null", "vehicle.wheel_loads": "x.csv"})]
    keys = cmp.differing_params(runs)
    assert keys == ["track.pad.stiffness", "vehicle.wheel_loads"]  # frequency.file is unset in all three
    labels = cmp._labels(runs, keys)
    assert labels[0].endswith("=null") and "x.csv" in labels[2]
    rows = cmp._rows(runs, keys, labels)
    metrics = [k for k in rows[0] if k.startswith("tdr_")]
    assert metrics == ["tdr_100Hz", "tdr_125Hz", "tdr_1000Hz"]
