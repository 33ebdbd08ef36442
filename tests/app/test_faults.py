"""The file system refuses (issue 20, items 13 and 14): a read-only runs directory or store, a full disk.

Each ends in one line naming the file and exit status 2, before computing where it can be known
before, and leaves no partial file and an intact store. The tests need real read-only and full file
systems: as root they mount a tmpfs (``chmod`` does not stop root) and a read-only bind mount; they
are skipped, with the reason, where mounting is not allowed.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from railfw.app import tracking

FAST = ["frequency.num=10", "track.num_supports=160", "study.tdr=false", "n_jobs=1"]
#: a result of about 2 MB (the issue's reproduction): larger than what a 2 MB file system has left
BIG = ["frequency.num=20000", "n_jobs=1", "study.tdr=false"]
NOISE = ("Traceback", "Exception ignored", "Logging error", "Segmentation", "SQLAlchemy", "sqlite3.")


def _railfw(args, runs_dir: Path, cwd: Path, env_extra=None, timeout=300):
    env = {**os.environ, "RAILFW_RUNS_DIR": str(runs_dir), **(env_extra or {})}
    env.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, check=False)


def _mount(*args: str) -> str | None:
    """Run ``mount args``; None if it worked, else why not."""
    if shutil.which("mount") is None:
        return "no mount command"
    done = subprocess.run(["mount", *args], capture_output=True, text=True, check=False)
    return None if done.returncode == 0 else (done.stderr.strip() or f"mount exited {done.returncode}")


def _umount(path: Path) -> None:
    if subprocess.run(["umount", str(path)], capture_output=True, check=False).returncode:
        subprocess.run(["umount", "-l", str(path)], capture_output=True, check=False)


@contextlib.contextmanager
def _tmpfs(path: Path, options: str):
    path.mkdir(parents=True, exist_ok=True)
    why = _mount("-t", "tmpfs", "-o", options, "tmpfs", str(path))
    if why is not None:
        pytest.skip(f"cannot mount a tmpfs ({options}) here: {why}; needs root in a machine that allows mounts")
    try:
        yield path
    finally:
        _umount(path)


@pytest.fixture
def read_only_dir(tmp_path):
    with _tmpfs(tmp_path / "ro", "ro,size=1m") as path:
        yield path


@pytest.fixture
def small_disk(tmp_path):
    with _tmpfs(tmp_path / "small", "size=2m") as path:
        yield path


def _one_line(proc) -> str:
    lines = [line for line in proc.stderr.splitlines() if line.strip() and "][INFO]" not in line]
    assert len(lines) == 1, proc.stderr[-4000:]
    assert not any(word in proc.stderr for word in NOISE), proc.stderr[-4000:]
    return lines[0]


# --- item 13: a read-only runs directory or store -------------------------------------------------------------


@pytest.mark.parametrize("args", [["tracking.enabled=false"], ["tracking.enabled=true"],
                                  ["-m", "tracking.enabled=false", "seed=1,2"]],
                         ids=["untracked", "tracked", "sweep-untracked"])
def test_a_read_only_runs_directory_is_one_line_with_status_2(tmp_path, read_only_dir, args):
    proc = _railfw([*args, *FAST], read_only_dir, tmp_path)
    assert proc.returncode == 2, proc.stderr[-3000:]
    line = _one_line(proc)
    assert line.startswith("railfw: error: ") and str(read_only_dir) in line and "read-only" in line.lower(), line


def _read_only_file(path: Path) -> contextlib.AbstractContextManager:
    """``path`` read-only for root too: a read-only bind mount over it, else ``chattr +i``."""

    @contextlib.contextmanager
    def bind():
        try:
            yield
        finally:
            _umount(path)

    @contextlib.contextmanager
    def immutable():
        try:
            yield
        finally:
            subprocess.run(["chattr", "-i", str(path)], check=False)

    if _mount("--bind", str(path), str(path)) is None:
        if _mount("-o", "remount,ro,bind", str(path)) is None:
            return bind()
        _umount(path)
    chattr = shutil.which("chattr")
    if chattr and subprocess.run([chattr, "+i", str(path)], capture_output=True, check=False).returncode == 0:
        return immutable()
    pytest.skip("cannot make a file read-only for root here (no read-only bind mount, no chattr +i)")


@pytest.fixture(scope="module")
def migrated_db(tmp_path_factory):
    runs_dir = tmp_path_factory.mktemp("template") / "runs"
    tracking.prepare_store(tracking.resolve_uri({}, runs_dir), "railfw", runs_dir)
    return runs_dir / "mlflow.db"


def test_a_read_only_store_is_refused_before_computing(tmp_path, migrated_db):
    runs = tmp_path / "runs"
    runs.mkdir()
    db = runs / "mlflow.db"
    shutil.copy(migrated_db, db)
    before = db.read_bytes()
    with _read_only_file(db):
        with pytest.raises(tracking.StoreError, match=r"mlflow\.db.*not writable"):
            tracking.check_store(tracking.resolve_uri({}, runs), runs)
        proc = _railfw(FAST, runs, tmp_path)
    assert proc.returncode == 2, proc.stderr[-3000:]
    line = _one_line(proc)
    assert line.startswith("railfw: error: ") and str(db) in line and "not writable" in line, line
    assert not list(runs.glob("*/*/result.nc"))  # refused before computing
    assert db.read_bytes() == before


# --- item 14: a full disk -----------------------------------------------------------------------------------


def _no_partial_files(root: Path) -> None:
    partial = [p for p in root.rglob("*") if p.name.endswith((".part", "-journal"))]
    assert not partial, partial


@pytest.mark.slow
@pytest.mark.parametrize("tracked", [False, True], ids=["untracked", "tracked"])
def test_a_full_disk_ends_in_one_line_naming_it_and_leaves_nothing_half_written(tmp_path, small_disk, tracked):
    proc = _railfw([*BIG, f"tracking.enabled={str(tracked).lower()}"], small_disk, tmp_path)
    assert proc.returncode == 2, proc.stderr[-3000:]
    line = _one_line(proc)
    assert line.startswith("railfw: error: no space left on device writing ") and "result.nc" in line, line
    assert "file system is full" in line, line
    _no_partial_files(small_disk)
    assert not list(small_disk.glob("*/*/result.nc")) and not list(small_disk.glob("*/*/result.png"))
    db = small_disk / "mlflow.db"
    if tracked and db.exists():  # the store, if it could be created, is whole and the run not a success
        assert db.stat().st_size > 0
        with sqlite3.connect(db) as con:
            assert con.execute("PRAGMA integrity_check").fetchone() == ("ok",)
            statuses = [s for (s,) in con.execute("SELECT status FROM runs")]
        assert "FINISHED" not in statuses, statuses


@pytest.mark.slow
def test_a_full_disk_keeps_an_existing_store_intact_and_the_run_failed(tmp_path, small_disk, migrated_db):
    db = small_disk / "mlflow.db"
    shutil.copy(migrated_db, db)
    proc = _railfw(BIG, small_disk, tmp_path)
    assert proc.returncode == 2, proc.stderr[-3000:]
    assert "no space left on device" in _one_line(proc)
    _no_partial_files(small_disk)
    with sqlite3.connect(db) as con:
        assert con.execute("PRAGMA integrity_check").fetchone() == ("ok",)
        statuses = [s for (s,) in con.execute("SELECT status FROM runs")]
    assert statuses == ["FAILED"], statuses


def test_a_fresh_store_that_cannot_be_created_leaves_no_empty_file(tmp_path, small_disk):
    filler = small_disk / "filler"
    with open(filler, "wb", buffering=0) as f, contextlib.suppress(OSError):
        while True:
            f.write(b"\0" * 65536)
    with pytest.raises(tracking.StoreError, match="no space left on device"):
        tracking.prepare_store(tracking.resolve_uri({}, small_disk), "railfw", small_disk)
    assert not (small_disk / "mlflow.db").exists()


def _fill(folder: Path, leave: int) -> None:
    """Fill the file system of ``folder`` but about ``leave`` bytes."""
    filler = folder / "filler"
    with open(filler, "wb", buffering=0) as f, contextlib.suppress(OSError):
        while True:
            f.write(b"\0" * 4096)
    os.truncate(filler, max(0, filler.stat().st_size - leave))


@pytest.mark.parametrize("leave", [7_000, 20_000, 300_000], ids=["hydra-files", "result", "plot"])
def test_a_disk_that_fills_at_any_step_ends_in_one_line(tmp_path, leave):
    """Space for none of Hydra's files, for them but not the result, for the result but not the plot."""
    with _tmpfs(tmp_path / "tiny", "size=1m") as disk:
        _fill(disk, leave)
        proc = _railfw(["frequency.num=2000", "n_jobs=1", "study.tdr=false", "tracking.enabled=false"], disk,
                       tmp_path)
        assert proc.returncode == 2, proc.stderr[-3000:]
        line = _one_line(proc)
        assert line.startswith("railfw: error: no space left on device writing ") and "file system is full" in line
        _no_partial_files(disk)
        assert not list(disk.glob("*/*/result.png"))
        for result in disk.glob("*/*/result.nc"):  # whatever was saved is whole
            from railfw.results.netcdf import open_result

            open_result(result)
        if leave == 7_000:  # nothing but Hydra's partial files: the run folder is removed
            assert not [p for p in disk.iterdir() if p.name != "filler"]
