"""A preset that sweeps (``hydra.sweeper.params``), run without ``-m``, says in one WARNING line that it
computes one of its N cases and how to compute them all."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

import railfw
from railfw.app.cli import one_case_warning

ROOT = Path(railfw.__file__).resolve().parents[1]


def _hydra(overrides: list[str]):
    with initialize_config_dir(config_dir=str(railfw.CONFIG_DIR), version_base="1.3", job_name="railfw"):
        return compose(config_name="config", overrides=overrides, return_hydra_config=True).hydra


@pytest.mark.parametrize(("preset", "cases", "swept"), [
    ("fig4_11", 3, "track.preload.foundation=varying,uniform_soft,uniform_stiff"),
    ("figA2", 6, "track.pad.stiffness=70.0e6,270.0e6,1200.0e6; track.pad.length=null,0.15"),
    ("fig8_9", 3, "track/preload@track=soft_pad,medium_pad,stiff_pad"),
])
def test_sweeping_preset_names_its_cases_and_the_multirun(preset, cases, swept):
    text = one_case_warning(_hydra([f"+experiment=thesis/{preset}", "frequency.num=3"]))
    assert text == (f"+experiment=thesis/{preset} is a sweep of {cases} cases ({swept}): this run without -m "
                    f"computes one of them; for all {cases}: railfw -m +experiment=thesis/{preset} frequency.num=3")


def test_no_warning_without_a_sweep_or_with_the_swept_key_set():
    assert one_case_warning(_hydra(["+experiment=thesis/ch6_discrete"])) is None
    assert one_case_warning(_hydra([])) is None
    chosen = ["+experiment=thesis/fig4_11", "track.preload.foundation=uniform_soft"]
    assert one_case_warning(_hydra(chosen)) is None
    partly = one_case_warning(_hydra(["+experiment=thesis/figA2", "track.pad.length=0.15"]))
    assert partly is not None and "a sweep of 3 cases (track.pad.stiffness=" in partly


def test_cli_single_run_of_a_sweep_preset_warns_once(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           "RAILFW_RUNS_DIR": str(tmp_path / "runs")}
    proc = subprocess.run([sys.executable, "-m", "railfw", "+experiment=thesis/fig4_11", "frequency.num=3",
                           "tracking.enabled=false", "n_jobs=1"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=300, check=False)
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = [ln for ln in (proc.stdout + proc.stderr).splitlines() if "is a sweep of" in ln]
    assert len(lines) == 1 and "[WARNING]" in lines[0]
    assert lines[0].endswith("for all 3: railfw -m +experiment=thesis/fig4_11 frequency.num=3 "
                             "tracking.enabled=false n_jobs=1")
