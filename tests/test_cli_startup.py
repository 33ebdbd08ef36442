"""The command line's start-up work: the study is prepared once, its warnings come once (and not
for a refused configuration), a config that turns tracking off stops the tracking worker."""

from __future__ import annotations

import logging
import os
import subprocess
import sys

import pytest

import railfw
from railfw.api import resolved_config
from railfw.cli import validate
from railfw.errors import ConfigError
from railfw.studies.receptance import ReceptanceStudy

WARNED = ["n_jobs=1", "frequency.num=10", "frequency.stop=6000", "study.tdr=false"]  # beyond Timoshenko's 5 kHz


def _warnings(caplog):
    return [r for r in caplog.records if r.levelno == logging.WARNING and "is meant for" in r.getMessage()]


def test_the_study_is_prepared_once_and_its_warning_logged_once(monkeypatch, caplog):
    calls = []
    original = ReceptanceStudy.prepare
    monkeypatch.setattr(ReceptanceStudy, "prepare", lambda self, cfg: calls.append(1) or original(self, cfg))
    plain = resolved_config(railfw.compose(WARNED))
    with caplog.at_level(logging.INFO):
        study = validate(plain)
        assert len(_warnings(caplog)) == 1  # emitted once validation succeeded
        ds = railfw.run_study(plain, study=study)
    assert calls == [1] and len(_warnings(caplog)) == 1
    reference = railfw.run_study(plain)  # a new instance prepares for itself: same result
    assert calls == [1, 1]
    assert ds["receptance"].equals(reference["receptance"])


def test_a_refused_configuration_logs_no_warning_of_its_preparation(caplog):
    plain = resolved_config(railfw.compose([*WARNED, "solver.name=dense", "track.num_supports=100000"]))
    with caplog.at_level(logging.INFO), pytest.raises(ConfigError):
        validate(plain)
    assert not [r for r in caplog.records if r.levelno <= logging.WARNING and r.name.startswith("railfw")]


def test_a_config_that_turns_tracking_off_stops_the_worker(tmp_path, runs_dir):
    env = {**os.environ, "RAILFW_TEST_TRACKING": "false"}
    proc = subprocess.run([sys.executable, "-m", "railfw", "frequency.num=10", "study.tdr=false", "n_jobs=1",
                           "tracking.enabled=${oc.env:RAILFW_TEST_TRACKING}"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr
    assert len(list(runs_dir.glob("*/*/result.nc"))) == 1
    assert not (runs_dir / "mlflow.db").exists() and "MLflow run" not in proc.stdout
