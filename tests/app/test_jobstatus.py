"""Sweep failure accounting from per-job status files, independent of MLflow."""

from __future__ import annotations

from railfw.app import jobstatus


def _job(sweep, name):
    path = sweep / name
    (path / ".hydra").mkdir(parents=True)
    return path


def test_failed_and_dead_jobs_are_reported_finished_ones_not(tmp_path):
    sweep = tmp_path / "multirun"
    jobstatus.record(_job(sweep, "0"), "a=1", "FINISHED")
    jobstatus.record(_job(sweep, "1"), "a=2", "FAILED", "a=2: too large")
    _job(sweep, "2")  # started (Hydra wrote .hydra) but never wrote a status: the process died
    (sweep / "notes").mkdir()  # not a job directory
    jobstatus.record(sweep / "3", "a=4", "FAILED", "never started")  # by a launcher: the job made no folder
    assert jobstatus.failed_jobs(sweep) == ["a=2: a=2: too large", "2: no status (the job died)",
                                            "a=4: never started"]
    assert jobstatus.failed_jobs(tmp_path / "missing") == []
    assert not list(sweep.rglob("*.tmp"))
