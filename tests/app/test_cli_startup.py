"""The command line's start-up work: the configuration is validated and the study prepared once, its
warnings come once (and not for a refused configuration), a config that turns tracking off stops the
tracking worker."""

from __future__ import annotations

import logging
import os
import subprocess
import sys

import numpy as np
import pytest

import railfw
from railfw.api import resolved_config
from railfw.app.cli import prepare_run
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
        prepared = prepare_run(plain)
        assert len(_warnings(caplog)) == 1  # emitted once preparing succeeded
        ds = railfw.run_study(prepared)
    assert calls == [1] and len(_warnings(caplog)) == 1
    reference = railfw.run_study(plain)  # prepared afresh: same result
    assert calls == [1, 1]
    assert ds["receptance"].equals(reference["receptance"])


def test_a_refused_configuration_logs_no_warning_of_its_preparation(caplog):
    plain = resolved_config(railfw.compose([*WARNED, "solver.name=dense", "track.num_supports=100000"]))
    with caplog.at_level(logging.INFO), pytest.raises(ConfigError):
        prepare_run(plain)
    assert not [r for r in caplog.records if r.levelno <= logging.WARNING and r.name.startswith("railfw")]


def test_a_config_that_turns_tracking_off_stops_the_worker(tmp_path, runs_dir):
    env = {**os.environ, "RAILFW_TEST_TRACKING": "false"}
    proc = subprocess.run([sys.executable, "-m", "railfw", "frequency.num=10", "study.tdr=false", "n_jobs=1",
                           "tracking.enabled=${oc.env:RAILFW_TEST_TRACKING}"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr
    assert len(list(runs_dir.glob("*/*/result.nc"))) == 1
    assert not (runs_dir / "mlflow.db").exists() and "MLflow run" not in proc.stdout


def _counted(args, tmp_path, *targets: str) -> tuple[list[int], subprocess.CompletedProcess]:
    """Run the command line in a child process with the calls of each target (``module:attribute``
    or ``module:Class.attribute``) counted; the counts, printed by the child at exit, in order."""
    script = "import importlib, sys\ncalls = {}\n"
    for target in targets:
        module, _, path = target.partition(":")
        owner, _, attribute = path.rpartition(".")
        script += (
            f"owner = importlib.import_module({module!r})\n"
            + (f"owner = getattr(owner, {owner!r})\n" if owner else "")
            + f"calls[{target!r}] = []\n"
            f"def counted(*a, _original=getattr(owner, {attribute!r}), _calls=calls[{target!r}], **k):\n"
            "    _calls.append(1)\n"
            "    return _original(*a, **k)\n"
            f"setattr(owner, {attribute!r}, counted)\n"
        )
    script += (
        "from railfw.app.cli import main\n"
        "sys.argv = ['railfw', *sys.argv[1:]]\n"
        "try:\n"
        "    main()\n"
        "finally:\n"
        "    print('calls', *(len(c) for c in calls.values()), file=sys.stderr)\n"
    )
    proc = subprocess.run([sys.executable, "-c", script, *args], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300, check=False)
    [line] = [x for x in proc.stderr.splitlines() if x.startswith("calls ")]
    return [int(n) for n in line.split()[1:]], proc


def _composition_count(args, tmp_path) -> tuple[int, subprocess.CompletedProcess]:
    """Run the command line with Hydra's compose_config counted."""
    [count], proc = _counted(args, tmp_path, "hydra._internal.hydra:Hydra.compose_config")
    return count, proc


def test_a_single_run_composes_its_configuration_once(tmp_path, runs_dir):
    run = ["frequency.num=10", "study.tdr=false", "n_jobs=1", "tracking.enabled=false"]
    count, proc = _composition_count(run, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert count == 1 and len(list(runs_dir.glob("*/*/result.nc"))) == 1
    count, proc = _composition_count([*run, "hydra.mode=RUN"], tmp_path)  # Hydra's own reading of the mode
    assert proc.returncode == 0 and count == 2, proc.stderr


def test_a_single_run_validates_its_configuration_once(tmp_path, runs_dir):
    run = ["frequency.num=10", "study.tdr=false", "n_jobs=1", "tracking.enabled=false"]
    counts, proc = _counted(run, tmp_path, "railfw.config.validation:validate_keys",
                            "railfw.studies.receptance:ReceptanceStudy.prepare")
    assert proc.returncode == 0, proc.stderr
    assert counts == [1, 1] and len(list(runs_dir.glob("*/*/result.nc"))) == 1


def test_the_command_exits_with_mains_status_after_flushing(tmp_path, runs_dir):
    """``railfw`` leaves by os._exit after a single run: the log is complete and the status kept."""
    proc = subprocess.run([sys.executable, "-m", "railfw", "frequency.num=10", "study.tdr=false", "n_jobs=1",
                           "tracking.enabled=false"], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          check=False)
    assert proc.returncode == 0 and "max_receptance_db" in proc.stdout, proc.stderr
    [log] = runs_dir.glob("*/*/cli.log")
    assert "max_receptance_db" in log.read_text()  # Hydra's file handler flushed before the exit
    bad = subprocess.run([sys.executable, "-m", "railfw", "track.spacing=0"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300, check=False)
    assert bad.returncode == 2 and bad.stderr.startswith("railfw: error: track.spacing")


@pytest.mark.parametrize(("grid", "outside"), [
    ((50.0, 1500.0), "500-1500 Hz"),
    ((5.0, 400.0), "5-20 Hz"),
    ((5.0, 600.0), "5-20 Hz and 500-600 Hz"),
    ((600.0, 900.0), "600-900 Hz"),
])
def test_the_validity_warning_names_the_frequencies_outside_the_range(grid, outside, caplog):
    from types import SimpleNamespace

    from railfw.assembly.frequency import warn_outside_validity

    model = SimpleNamespace(name="short_rail", valid_frequency_range=(20.0, 500.0))
    with caplog.at_level(logging.WARNING):
        warn_outside_validity(model, np.linspace(*grid, 11))
        warn_outside_validity(model, np.linspace(20.0, 500.0, 11))  # inside: nothing
    [record] = _warnings(caplog)
    assert record.getMessage() == (f"rail model 'short_rail' is meant for 20-500 Hz: its results at {outside} "
                                   "are outside that range (see its documentation)")
