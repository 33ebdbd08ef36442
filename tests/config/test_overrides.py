"""Trust boundary: overrides that would run code or read configs outside conf/ are refused."""

from __future__ import annotations

import pytest

import railfw
from railfw.config.overrides import screen_overrides
from railfw.errors import ConfigError


@pytest.mark.parametrize("override", [
    "+hydra.callbacks.x._target_=shutil.copyfile",
    "hydra.callbacks.mlflow_sweep._target_=os.system",
    "~hydra.callbacks.mlflow_sweep",
    "++hydra={callbacks:{x:{_target_:os.system}}}",
    "hydra.searchpath=[file:///tmp]",
    "+thing._target_=os.system",
    "hydra.launcher._target_=os.system",
    "+experiment=../../x",
    "experiment=/etc/passwd",
    "+experiment=thesis/ch6_discrete,../../x",
    "hydra/launcher=../../evil",
    "rail=..\\..\\x",
])
def test_refused(override):
    with pytest.raises(ConfigError, match="refused"):
        screen_overrides(["frequency.num=20", override])


@pytest.mark.parametrize("override", [
    "+experiment=thesis/ch6_discrete", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "track.spacing=0.6",
    "~frequency", "paths.runs_dir=../elsewhere", "rail.E=${oc.env:E,2.1e11}", "-m", "--cfg", "job",
    "study.excitation=midspan,sleeper",
])
def test_allowed(override):
    screen_overrides([override])


def test_compose_refuses_callbacks_and_escaping_experiments(tmp_path):
    with pytest.raises(ConfigError, match=r"hydra\.callbacks"):
        railfw.compose(["+hydra.callbacks.x._target_=shutil.copyfile", f"+hydra.callbacks.x.src={__file__}",
                        f"+hydra.callbacks.x.dst={tmp_path / 'copy'}"])
    with pytest.raises(ConfigError, match="conf/experiment/"):
        railfw.compose(["+experiment=../../x"])
    assert not (tmp_path / "copy").exists()
