"""Sweeps through Hydra's submitit launcher (``hydra/launcher=submitit_local``: submitit's own job
processes on this machine, the code path of ``submitit_slurm`` but ``sbatch``): each job in its own
pickled process, its run folder and its run in the one store, failures counted as with any launcher."""

from __future__ import annotations

import json
import os
import shutil
import signal
import time

import pytest
from railfw_process import RailfwProcess

from railfw.app.jobstatus import STATUS_FILE

pytest.importorskip("hydra_plugins.hydra_submitit_launcher", reason="hydra-submitit-launcher is not installed "
                    "(pip install 'railfw[slurm]')")
pytestmark = pytest.mark.slow

FAST = ["frequency.num=20", "study.tdr=false"]


def _runs(runs_dir, experiment):
    from mlflow.tracking import MlflowClient

    client = MlflowClient(tracking_uri=f"sqlite:///{runs_dir / 'mlflow.db'}")
    found = client.get_experiment_by_name(experiment)
    return client.search_runs([found.experiment_id]) if found is not None else []


def _job_dirs(runs_dir):
    return sorted(p.parent for p in runs_dir.glob("multirun/*/*/*/.hydra"))


def test_submitit_local_sweeps_track_each_job_and_count_failed_and_dead_ones(tmp_path):
    """Three sweeps side by side. One of 2 jobs: each job in its own process, its run folder, status and
    run FINISHED under the sweep's run. The other: job 0 is refused (too few supports), job 1's
    process is killed while it computes (as by the out-of-memory killer or a time limit): exit status
    1, one line naming both, the killed job's run ended FAILED (never left RUNNING). The third cannot
    be submitted (submitit's folder cannot be made): both its jobs failed, one line, no traceback."""
    good_runs, bad_runs = tmp_path / "good", tmp_path / "bad"
    long = ["frequency.num=1000000", "solver.far_field=free", "study.tdr=false"]
    good = RailfwProcess(["-m", "hydra/launcher=submitit_local", *FAST, "seed=1,2", "tracking.experiment=sub"],
                         good_runs, tmp_path)
    bad = RailfwProcess(["-m", "hydra/launcher=submitit_local", *long, "track.num_supports=20,2000",
                         "tracking.experiment=died"], bad_runs, tmp_path)
    unsent = RailfwProcess(["-m", "hydra/launcher=submitit_local", "hydra.launcher.submitit_folder=/proc/railfw/%j",
                            *FAST, "seed=1,2", "tracking.enabled=false"], tmp_path / "unsent", tmp_path)
    try:
        bad.wait_for(r"submitit local: 2 job\(s\)")  # the store is made (the sweep's run): reading it is safe
        deadline = time.monotonic() + 180
        running = []
        while not running and time.monotonic() < deadline and bad.process.poll() is None:
            time.sleep(0.5)
            running = [r for r in _runs(bad_runs, "died") if r.info.status == "RUNNING" and "mlflow.parentRunId"
                       in r.data.tags]
        assert running, bad.text()
        os.kill(int(running[0].data.tags["railfw.pid"]), signal.SIGKILL)  # the job's own process
        assert bad.finish(timeout=180) == 1, bad.text()
        assert good.finish(timeout=300) == 0, good.text()
        assert unsent.finish(timeout=120) == 1, unsent.text()
    finally:
        for process in (good, bad, unsent):
            process.kill()
    unsent_line = unsent.errors[-1]  # Hydra writes the jobs' booleans as False
    assert unsent_line.startswith("railfw: error: 2 sweep job(s) failed: frequency.num=20,seed=1,study.tdr=False,"
                                  "tracking.enabled=False: could not be submitted ("), unsent.errors

    folders = _job_dirs(good_runs)
    assert [f.name for f in folders] == ["0", "1"]
    for folder in folders:
        assert json.loads((folder / STATUS_FILE).read_text())["status"] == "FINISHED"
        assert (folder / "result.nc").is_file() and (folder / "result.png").is_file()
    assert len(list(folders[0].parent.glob(".submitit/*/*_result.pkl"))) == 2  # submitit ran them
    runs_found = _runs(good_runs, "sub")
    [parent] = [r for r in runs_found if "mlflow.parentRunId" not in r.data.tags]
    jobs = [r for r in runs_found if r.data.tags.get("mlflow.parentRunId") == parent.info.run_id]
    assert len(jobs) == 2 and {r.info.status for r in runs_found} == {"FINISHED"}
    pids = {r.data.tags["railfw.pid"] for r in jobs}
    assert len(pids) == 2 and parent.data.tags["railfw.pid"] not in pids  # each job its own process
    assert {r.data.tags["railfw.output_dir"] for r in jobs} == {str(f) for f in folders}

    last = bad.errors[-1]
    assert last.startswith("railfw: error: 2 sweep job(s) failed: "), bad.errors
    assert "track.num_supports=20: " in last and "its process ended without a result" in last, last
    assert "Traceback" not in "\n".join(bad.errors)
    killed = [r for r in _runs(bad_runs, "died") if r.info.run_id == running[0].info.run_id]
    assert killed[0].info.status == "FAILED" and "railfw.error" in killed[0].data.tags


def test_submitit_slurm_without_sbatch_is_refused_before_tracking(tmp_path):
    if shutil.which("sbatch"):
        pytest.skip("sbatch is installed here: the refusal is for machines without Slurm")
    sweep = RailfwProcess(["-m", "hydra/launcher=submitit_slurm", "hydra.launcher.partition=cpu", *FAST, "seed=1,2"],
                          tmp_path / "runs", tmp_path)
    try:
        assert sweep.finish(timeout=120) == 2, sweep.text()
    finally:
        sweep.kill()
    assert sweep.errors == ["railfw: error: hydra/launcher=submitit_slurm: Slurm's sbatch is not on PATH (run the "
                            "sweep on a machine that submits Slurm jobs; hydra/launcher=submitit_local tries the same "
                            "on this one)"]
    assert not (tmp_path / "runs" / "mlflow.db").exists()
