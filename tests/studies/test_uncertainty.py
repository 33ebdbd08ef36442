"""study.uncertainty: Monte Carlo over uncertain configuration values (railfw.studies.uncertainty)."""

from __future__ import annotations

import numpy as np
import pytest

import railfw
from railfw.errors import ConfigError
from railfw.parallel import policy
from railfw.studies.uncertainty import draw, uncertainty_spec
from railfw.studies.train_noise import TrainNoiseStudy

COARSE = ["n_jobs=1", "frequency.num=120", "frequency.stop=1500", "study.positions=[]"]


def _run(uncertainty: str, *overrides: str):
    return railfw.run_study(railfw.compose([*COARSE, f"study.uncertainty={uncertainty}", *overrides]))


def test_a_zero_width_distribution_reproduces_the_deterministic_run_exactly():
    nominal = railfw.run_study(railfw.compose(COARSE))
    ds = _run("{samples: 3, parameters: {track.pad.stiffness: {distribution: norm, scale: 0.0}}}")
    for k in range(3):
        np.testing.assert_array_equal(ds["tdr_samples"].values[k], nominal["tdr"].values)
        np.testing.assert_array_equal(ds["decay_rate_samples"].values[k], nominal["decay_rate"].values)
    np.testing.assert_array_equal(ds["tdr"].values, nominal["tdr"].values)  # the nominal run is kept
    pad = railfw.api.resolved_config(railfw.compose(COARSE))["track"]["pad"]["stiffness"]
    assert np.all(ds["uncertainty_value"].values == pad)


def test_samples_are_the_same_for_one_and_two_jobs_and_follow_the_seed(monkeypatch):
    spec = "{samples: 6, parameters: {track.pad.stiffness: {distribution: lognorm, s: 0.3}}}"
    serial = _run(spec)
    monkeypatch.setattr(policy, "SERIAL_BELOW", 0.0)
    monkeypatch.setattr(policy, "COLD_POOL_BELOW", 0.0)
    parallel = _run(spec, "n_jobs=2")
    np.testing.assert_array_equal(serial["tdr_samples"].values, parallel["tdr_samples"].values)
    np.testing.assert_array_equal(serial["uncertainty_value"].values, parallel["uncertainty_value"].values)
    other = _run(spec, "seed=7")
    assert not np.array_equal(other["uncertainty_value"].values, serial["uncertainty_value"].values)


def test_distributions_relative_factors_and_medians():
    cfg = railfw.api.resolved_config(railfw.compose(COARSE))
    cfg["study"]["uncertainty"] = {"samples": 400, "parameters": {
        "track.ballast.stiffness": {"distribution": "uniform", "loc": 0.7, "scale": 0.6, "relative": True},
        "track.pad.stiffness": {"distribution": "lognorm", "s": 0.2},
        "track.sleeper.mass": {"distribution": "norm", "scale": 10.0},
    }}
    spec = uncertainty_spec(cfg, seed=0)
    values = np.array([[draw(spec, k)[key] for key in spec.keys] for k in range(400)])
    ballast, pad, mass = cfg["track"]["ballast"]["stiffness"], cfg["track"]["pad"]["stiffness"], cfg["track"]["sleeper"]["mass"]
    assert values[:, 0].min() >= 0.7 * ballast and values[:, 0].max() <= 1.3 * ballast
    assert np.median(values[:, 1]) == pytest.approx(pad, rel=0.05)  # lognorm: the nominal value is the median
    assert np.std(np.log(values[:, 1])) == pytest.approx(0.2, rel=0.1)
    assert np.mean(values[:, 2]) == pytest.approx(mass, abs=2.0) and np.std(values[:, 2]) == pytest.approx(10, rel=0.1)
    assert draw(spec, 17) == draw(spec, 17)  # a sample's values do not depend on who draws them


def test_quantiles_converge_from_200_to_400_samples():
    spec = "{samples: %d, parameters: {track.pad.stiffness: {distribution: lognorm, s: 0.2}}}"
    few, many = (_run(spec % n, "frequency.num=60") for n in (200, 400))
    median = list(few["quantile"].values).index(0.5)
    a, b = few["tdr_quantiles"].values[median], many["tdr_quantiles"].values[median]
    assert np.max(np.abs(20 * np.log10(a / b))) < 0.3  # the median TDR within 0.3 dB of its ratio
    assert few["tdr_std"].dims == ("band",) and few["tdr_samples"].dims == ("sample", "band")


@pytest.mark.parametrize(("spec", "key"), [
    ("{samples: 5, parameters: {track.pad.stifness: {distribution: norm, scale: 1}}}",
     "study.uncertainty.parameters.track.pad.stifness"),
    ("{samples: 5, parameters: {track.pad.stiffness: {distribution: gaussian}}}",
     "study.uncertainty.parameters.track.pad.stiffness.distribution"),
    ("{samples: 5, parameters: {track.pad.stiffness: {distribution: lognorm, sigma: 0.2}}}",
     "study.uncertainty.parameters.track.pad.stiffness.sigma"),
    ("{samples: 5, parameters: {track.support: {distribution: norm}}}", "study.uncertainty.parameters.track.support"),
    ("{samples: 1, parameters: {track.pad.stiffness: {distribution: norm}}}", "study.uncertainty.samples"),
    ("{samples: 5, parameters: {}}", "study.uncertainty.parameters"),
])
def test_bad_uncertainty_specs_are_refused_naming_the_key(spec, key):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*COARSE, f"study.uncertainty={spec}"]))
    assert info.value.key == key


def test_train_noise_levels_get_bands_and_the_comparison_study_refuses_it():
    ds = railfw.run_study(railfw.compose([
        "+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=II", "n_jobs=1",
        "frequency.num=150", "study.uncertainty={samples: 4, parameters: {track.preload.pad_dynamic_ratio: "
        "{distribution: uniform, loc: 0.8, scale: 0.4, relative: true}}}"]))
    assert ds["sound_power_level_a_samples"].dims == ("sample", "component")
    assert ds["sound_power_level_quantiles"].dims == ("quantile", "component", "band")
    low, mid, high = ds["sound_power_level_a_quantiles"].values
    assert np.all(low <= mid) and np.all(mid <= high) and np.all(high - low > 0)
    with pytest.raises(ConfigError, match="study=receptance") as info:
        railfw.prepare(railfw.compose(["study=excitation_comparison", "study.uncertainty={samples: 4, parameters: "
                                       "{track.pad.stiffness: {distribution: norm, scale: 0}}}"]))
    assert info.value.key == "study.uncertainty"


def test_a_paired_comparison_of_a_damper_is_narrower_than_the_two_unpaired_bands():
    damper = ("{track.damper.model: tuned_mass, track.damper.masses: [5.0], track.damper.frequencies: [1000.0], "
              "track.damper.loss_factors: [0.3], track.damper.offsets: [0.3]}")
    ds = railfw.run_study(railfw.compose([
        "+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=II", "n_jobs=1",
        "frequency.num=150",
        "study.uncertainty={samples: 8, measure: " + damper + ", parameters: {track.preload.pad_dynamic_ratio: "
        "{distribution: uniform, loc: 0.7, scale: 0.6, relative: true}, track.preload.ballast_dynamic_coefficient: "
        "{distribution: lognorm, s: 0.3, scale: 1.2275e7}}}"]))
    rail = {"component": "rail"}
    without = ds["sound_power_level_a_std"].sel(**rail).item()
    with_measure = ds["sound_power_level_a_measure_std"].sel(**rail).item()
    paired = ds["sound_power_level_a_difference_std"].sel(**rail).item()
    assert paired < min(without, with_measure)  # the samples' common part cancels in the difference
    difference = ds["sound_power_level_a_difference_samples"].sel(**rail).values
    np.testing.assert_allclose(difference, ds["sound_power_level_a_measure_samples"].sel(**rail).values
                               - ds["sound_power_level_a_samples"].sel(**rail).values)
    assert np.all(difference < -1)  # the damper lowers the rail level in every sample
    assert "track.damper.model=tuned_mass" in ds.attrs["uncertainty_measure"]
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*COARSE, "study.uncertainty={samples: 3, measure: {track.dampr.model: x}, "
                                       "parameters: {track.pad.stiffness: {distribution: norm, scale: 0}}}"]))
    assert info.value.key.startswith("study.uncertainty.measure")


def test_a_calibration_is_the_input_distribution(tmp_path):
    from pathlib import Path

    from railfw.results.netcdf import save_result

    data = Path(__file__).resolve().parents[2] / "docs" / "examples" / "calibration"
    fit = railfw.run_study(railfw.compose([
        "study=calibration", f"calibration.measurement={data / 'midspan.csv'}", "calibration.starts=1", "n_jobs=1",
        "calibration.parameters={track.pad.stiffness: [20e6, 2e9], track.pad.loss_factor: [0.05, 0.5]}"]))
    path = save_result(fit, tmp_path / "result.nc")
    ds = _run("{samples: 300, calibration: %s, parameters: {track.sleeper.mass: {distribution: norm, scale: 10}}}"
              % path)
    assert list(ds["uncertain_parameter"].values) == ["track.sleeper.mass", "track.pad.stiffness",
                                                      "track.pad.loss_factor"]
    drawn = ds["uncertainty_value"].values
    fitted, error = fit["fitted_value"].values, fit["standard_error"].values
    np.testing.assert_allclose(np.median(drawn[:, 1:], axis=0), fitted, rtol=0.01)
    np.testing.assert_allclose(np.std(drawn[:, 1:], axis=0), error, rtol=0.2)
    corr = np.corrcoef(np.log(drawn[:, 1:]).T)[0, 1]
    assert corr == pytest.approx(fit["correlation"].values[0, 1], abs=0.15)
    with pytest.raises(ConfigError) as info:  # a fitted value given its own distribution too
        _run("{samples: 3, calibration: %s, parameters: {track.pad.stiffness: {distribution: norm, scale: 0}}}" % path)
    assert info.value.key == "study.uncertainty.parameters.track.pad.stiffness"
    with pytest.raises(ConfigError, match="no such file") as info:
        _run("{samples: 3, calibration: nowhere.nc}")
    assert info.value.key == "study.uncertainty.calibration"


def test_a_roughness_offset_moves_every_level_by_itself():
    cell = ["+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=I",
            "n_jobs=1", "frequency.num=150"]
    base = railfw.run_study(railfw.compose(cell))
    shifted = railfw.run_study(railfw.compose([*cell, "study.roughness.offset_db=3.0"]))
    np.testing.assert_allclose(shifted["sound_power_level"].values - base["sound_power_level"].values, 3.0,
                               atol=1e-9)  # a roughness level (20 lg r) and the power level (10 lg r^2) move alike
    ds = railfw.run_study(railfw.compose([*cell, "study.uncertainty={samples: 20, parameters: "
                                          "{study.roughness.offset_db: {distribution: norm, scale: 2.0}}}"]))
    spread = ds["sound_power_level_a_samples"].sel(component="rail").values - base["sound_power_level_a"].sel(
        component="rail").item()
    np.testing.assert_allclose(spread, ds["uncertainty_value"].values[:, 0], atol=1e-9)
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose([*cell, "study.roughness.offset_db=100"]))
    assert info.value.key == "study.roughness.offset_db"


CELL = ["+experiment=thesis/tab8_2", "+track/preload=soft_pad", "+tab8_2/position=B", "+tab8_2/type=II", "n_jobs=1",
        "frequency.num=150"]


@pytest.mark.parametrize(("overrides", "key"), [
    # on a loaded track the preload laws replace these: an uncertain value would change nothing
    ([*CELL, "study.uncertainty.parameters={track.pad.stiffness: {distribution: lognorm, s: 0.2}}"],
     "study.uncertainty.parameters.track.pad.stiffness"),
    ([*CELL, "study.uncertainty.parameters={track.preload.pad_dynamic_ratio: {distribution: lognorm, s: 0.1}}",
      "study.uncertainty.measure={track.ballast.stiffness: 3e8}"], "study.uncertainty.measure.track.ballast.stiffness"),
    ([*COARSE, "study.uncertainty.parameters={track.pad.stiffness: {distribution: lognorm}}"],
     "study.uncertainty.parameters.track.pad.stiffness.s"),  # its shape parameter missing
    ([*COARSE, "study.uncertainty.parameters={track.pad.stiffness: {distribution: norm, scale: 3e8}}"],
     "study.uncertainty.parameters.track.pad.stiffness"),  # draws negative stiffnesses
    ([*COARSE, "study.uncertainty.parameters={track.spacing: {distribution: norm, scale: 5.0}}"],
     "study.uncertainty.parameters.track.spacing"),  # draws outside the plausible spacings
    ([*COARSE, "study.uncertainty.measure={track.pad.stiffness: 3e8}"], "study.uncertainty.measure"),
    ([*COARSE, "track.random.spacing=[0.5,0.7]", "track.random.sample=1",
      "study.uncertainty.parameters={track.random.spacing: [0.55, 0.65]}"], "track.random.sample"),
])
def test_uncertainty_that_would_mislead_is_refused_before_computing(overrides, key):
    with pytest.raises(ConfigError) as info:
        railfw.prepare(railfw.compose(overrides))
    assert info.value.key == key


def test_dotted_keys_a_relative_normal_around_one_and_the_spread_as_metrics():
    ds = railfw.run_study(railfw.compose([
        *CELL, "study.uncertainty.samples=6",
        "study.uncertainty.parameters={track.preload.pad_dynamic_ratio: {distribution: norm, scale: 0.1, "
        "relative: true}}",
        "study.uncertainty.measure={study.roughness.offset_db: -3.0}"]))
    ratio = ds["uncertainty_value"].values[:, 0]
    assert ratio.size == 6 and 0.7 * 3.6 < ratio.min() and ratio.max() < 1.3 * 3.6  # a factor around 1, not 0
    metrics = TrainNoiseStudy().summary(ds)
    rail = ds["sound_power_level_a_quantiles"].sel(component="rail").values
    assert metrics["sound_power_level_a_q50_rail"] == pytest.approx(rail[1])
    assert metrics["sound_power_level_a_std_rail"] > 0
    assert metrics["sound_power_level_a_difference_mean_rail"] == pytest.approx(-3.0, abs=1e-9)  # dB for dB
    assert metrics["sound_power_level_a_difference_std_rail"] < 1e-9
