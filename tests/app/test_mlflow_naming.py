"""MLflow that reads well: one experiment per preset or study, short distinct run names, metric
names with units, the main curves as histories, compute_seconds, where a run was logged."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from sweep_store import BALLASTS, PADS

from railfw.app import mlflow_names, run_naming


def _client(uri):
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _runs(store, experiment):
    client = _client(store.uri)
    found = client.get_experiment_by_name(experiment)
    assert found is not None, f"no experiment {experiment!r}"
    return client, found, client.search_runs([found.experiment_id])


@pytest.mark.parametrize(("overrides", "preset_in_experiment", "job", "name"), [
    (["+experiment=thesis/fig4_11", "track.preload.foundation=uniform_soft"], True, 1,
     "preload.foundation=uniform_soft"),
    (["+experiment=thesis/fig4_11", "track.pad.stiffness=344e6"], False, None,
     "experiment=thesis/fig4_11 pad.stiffness=3.44e8"),
    (["track.pad.stiffness=68.8e6", "study.excitation=sleeper", "n_jobs=1", "tracking.experiment=x",
      "paths.runs_dir=/tmp/r"], True, None, "pad.stiffness=6.88e7 study.excitation=sleeper"),
    (["frequency.num=60", "rail.loss_factor=0.02", "track.num_supports=160"], True, None,
     "frequency.num=60 rail.loss_factor=0.02 track.num_supports=160"),
    ([], True, None, "default"),
    (["track.positions=[0.5,1.0,1.5,2.0,2.5,3.0,3.5,4.0,4.5]"], True, 7,
     "track.positions=[0.5,1.0,1.5,2.0,2.5,3.0,3.… #7"),
    (["track.pad.stiffness=1e8", "x.pad.stiffness=2"], True, None, "track.pad.stiffness=1e8 x.pad.stiffness=2"),
    # the command line's rewrite of a plugin node: ~key then +key={...}, named once
    (["~study.radiation.rail", "+study.radiation.rail={model: cylinder}"], True, None,
     "radiation.rail={model: cylinder}"),
])
def test_run_names_are_short_and_tell_runs_apart(monkeypatch, overrides, preset_in_experiment, job, name):
    monkeypatch.delenv(run_naming.SWEPT_KEYS_ENV, raising=False)
    assert run_naming.run_name(overrides, preset_in_experiment, job) == name


def test_a_sweep_job_is_named_by_the_swept_keys_only(monkeypatch):
    monkeypatch.setenv(run_naming.SWEPT_KEYS_ENV, "track.pad.stiffness,experiment")
    overrides = ["+experiment=thesis/a", "track.pad.stiffness=3e8", "frequency.num=30"]
    assert run_naming.run_name(overrides, True, 2) == "experiment=thesis/a pad.stiffness=3e8"


@pytest.mark.parametrize(("text", "shown"), [
    ("344e6", "3.44e8"), ("68.8e6", "6.88e7"), ("1e8", "1e8"), ("0.25", "0.25"), ("1451", "1451"),
    ("1.2345e-5", "1.2345e-5"), ("123456789.0", "1.23456789e8"), ("midspan", "midspan"), ("0", "0"),
])
def test_values_are_shown_short_and_exact(text, shown):
    assert run_naming.short_value(text) == shown
    if text[0].isdigit():
        assert float(shown) == float(text)  # nothing lost: two sweep values never look alike


def test_auto_experiment_is_the_preset_else_the_study():
    assert run_naming.auto_experiment({"experiment": "thesis/fig4_11", "study": "excitation_comparison"},
                                      "excitation_comparison") == "thesis/fig4_11"
    assert run_naming.auto_experiment({"study": "train_noise", "experiment": None}, "train_noise") == "train_noise"


@pytest.mark.parametrize(("name", "mlflow"), [
    ("first_peak_frequency", "first_peak_frequency_hz"),
    ("midspan_max_decay_rate_frequency", "midspan_max_decay_rate_frequency_hz"),
    ("cuton_frequency_II", "cuton_frequency_II_hz"),
    ("tdr_1000Hz", "tdr_1000Hz_db_per_m"), ("tdr_min_margin", "tdr_min_margin_db_per_m"),
    ("tdr_meets_en15461", "tdr_meets_en15461"),
    ("mean_decay_rate", "mean_decay_rate_db_per_m"), ("max_decay_rate_increase", "max_decay_rate_increase_db_per_m"),
    ("sound_power_level_a_rail", "sound_power_level_a_rail_dba"), ("pass_by_level_a", "pass_by_level_a_dba"),
    ("transit_exposure_level", "transit_exposure_level_dba"), ("mean_level_1000Hz", "mean_level_1000Hz_db"),
    ("uniform_pinned_pinned_prominence", "uniform_pinned_pinned_prominence_db"),
    ("rail_vibration_difference_1000Hz", "rail_vibration_difference_1000Hz_db"),
    ("max_receptance_db", "max_receptance_db"), ("rms_error_db", "rms_error_db"),
    ("pad_stiffness_under_wheel", "pad_stiffness_under_wheel_n_per_m"),
    ("pad_preload_under_wheel", "pad_preload_under_wheel_n"),
    ("soft_midspan_max_deflection", "soft_midspan_max_deflection_m"),
    ("preload_equivalent_modulus", "preload_equivalent_modulus_n_per_m2"),
    ("max_contact_force", "max_contact_force_n_per_m"),
    ("fitted.track.pad.stiffness", "fitted.track.pad.stiffness"), ("cost", "cost"),
    ("max_receptance_ratio", "max_receptance_ratio"), ("load_balance", "load_balance"),
])
def test_metric_names_carry_their_unit(name, mlflow):
    assert mlflow_names.metric_name(name) == mlflow


def test_curve_histories_step_on_whole_hertz_and_skip_duplicates():
    f = np.array([50.0, 50.4, 51.0, 100.0])
    alpha = np.array([1e-9, 2e-9, 1e-8 + 0j, np.nan], dtype=complex)
    ds = xr.Dataset({"receptance": ("frequency", alpha, {"units": "m/N"}),
                     "decay_rate": ("frequency", [1.0, 2.0, 3.0, 4.0], {"units": "dB/m"})},
                    coords={"frequency": f}, attrs={"study": "receptance"})
    curves = mlflow_names.curve_histories(ds)
    assert curves["curve/receptance_db"] == pytest.approx({50: -180.0, 51: -160.0})  # 50.4 Hz: step 50 taken
    assert curves["curve/decay_rate_db_per_m"] == {50: 1.0, 51: 3.0, 100: 4.0}
    points = set(mlflow_names.metric_points(mlflow_names.tracked_metrics({"tdr_50Hz": 2.0}, ds, 0.5)))
    expected = {("tdr_50Hz_db_per_m", 2.0, 0), ("compute_seconds", 0.5, 0), ("curve/decay_rate_db_per_m", 4.0, 100)}
    assert expected <= points


def test_a_long_curve_is_thinned_to_evenly_spaced_points_of_its_grid():
    f = np.linspace(50.0, 1500.0, 1451)
    ds = xr.Dataset({"decay_rate": ("frequency", f / 100.0, {"units": "dB/m"})}, coords={"frequency": f},
                    attrs={"study": "custom"})  # a study without a table: its first variable over frequency
    [(name, history)] = mlflow_names.curve_histories(ds).items()
    steps = sorted(history)
    assert name == "curve/decay_rate_db_per_m" and len(steps) == mlflow_names.MAX_POINTS
    assert steps[0] == 50 and steps[-1] == 1500 and set(np.diff(steps)) == {2, 3}
    assert all(history[s] == pytest.approx(s / 100.0) for s in steps)


def test_each_preset_and_study_has_its_experiment_on_the_runs_table(sweep_store):
    client, experiment, runs = _runs(sweep_store, "thesis/ch5_uniform")
    assert len(runs) == 5  # the sweep run and its four jobs
    assert experiment.tags["mlflow.experimentKind"] == "custom_model_development"  # MLflow 3: Runs, not GenAI
    _, plain, [single] = _runs(sweep_store, "receptance")
    assert single.info.run_name == "pad.stiffness=3.44e8 frequency.num=30 solver.far_field=periodic"
    assert single.data.params["tracking.experiment"] == "receptance"
    names = {e.name for e in client.search_experiments()} - {"Default"}  # MLflow's own, empty
    assert names == {"thesis/ch5_uniform", "receptance"}  # no experiment "railfw" mixing them
    where = f"MLflow: run '{single.info.run_name}' in experiment 'receptance' of {sweep_store.uri}"
    assert where in sweep_store.single_log
    assert (f"mlflow ui --backend-store-uri {sweep_store.uri}   then open "
            f"http://127.0.0.1:5000/#/experiments/{plain.experiment_id}/runs") in sweep_store.single_log


def test_sweep_jobs_have_distinct_short_names_and_the_parent_the_swept_keys(sweep_store):
    _, _, runs = _runs(sweep_store, "thesis/ch5_uniform")
    [parent] = [r for r in runs if r.info.run_name == "sweep"]
    jobs = [r for r in runs if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert sorted(r.info.run_name for r in jobs) == sorted(f"pad.stiffness={p} ballast.stiffness={b}"
                                                           for p in PADS for b in BALLASTS)
    assert parent.data.params == {"track.pad.stiffness": ",".join(PADS), "track.ballast.stiffness": ",".join(BALLASTS)}
    assert all("+experiment=thesis/ch5_uniform" in r.data.tags["railfw.config.overrides"] for r in jobs)


def test_metrics_with_units_compute_seconds_and_curve_histories(sweep_store):
    client, _, runs = _runs(sweep_store, "receptance")
    [run] = runs
    metrics = run.data.metrics
    assert 0.0 < metrics["compute_seconds"] < 60.0
    assert {"first_peak_frequency_hz", "mean_decay_rate_db_per_m", "tdr_1000Hz_db_per_m", "max_receptance_db"} <= set(
        metrics)
    assert "first_peak_frequency" not in metrics  # railfw's own name stays in the Dataset's summary
    assert "first_peak_frequency_hz = " in sweep_store.single_log  # the console prints MLflow's names
    from railfw.results.netcdf import open_result

    ds = open_result(sweep_store.runs_dir.glob("*/*/result.nc").__next__())
    history = client.get_metric_history(run.info.run_id, "curve/receptance_db")
    assert [m.step for m in history] == list(range(50, 1501, 50))
    expected = 20 * np.log10(np.abs(ds["receptance"].values))
    assert [m.value for m in history] == pytest.approx(expected, abs=1e-9)
    decay = client.get_metric_history(run.info.run_id, "curve/decay_rate_db_per_m")
    assert [m.value for m in decay] == pytest.approx(ds["decay_rate"].values, rel=1e-12)


def test_the_browse_line_names_the_ui_extra_where_mlflow_ui_cannot_run(monkeypatch):
    import importlib.util

    from railfw.app.mlflow_names import where_logged

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "flask" else real(name, *a))
    skinny = where_logged("sqlite:////tmp/x.db", "receptance", "r", ident="3")
    assert skinny.endswith("#/experiments/3/runs   (mlflow ui needs the ui extra: pip install 'railfw[ui]')")
    monkeypatch.setattr(importlib.util, "find_spec", real)
    assert where_logged("sqlite:////tmp/x.db", "receptance", "r", ident="3").endswith("#/experiments/3/runs")


def test_sweep_values_in_python_spelling_are_named_as_yaml():
    assert [run_naming.short_value(v) for v in ("True", "False", "None", "true")] == ["true", "false", "null", "true"]
