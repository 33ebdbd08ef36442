"""Writing a result where the file system refuses, and reading a damaged one quietly (issue 20, item 14).

A full disk is a real 2 MB tmpfs (mounted as root; skipped with the reason where mounting is not
allowed): HDF5 used to write into it directly, leave ``result.nc.part`` and crash the interpreter.
"""

from __future__ import annotations

import contextlib
import gc
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest
import xarray as xr

import railfw
from railfw.errors import RailfwError, ResultFileError
from railfw.results.netcdf import ResultWriteError, open_result, save_result


@pytest.fixture(scope="module")
def small():
    return railfw.run_study(railfw.compose(["n_jobs=1", "frequency.num=20", "track.num_supports=160",
                                            "study.tdr=false"]))


@pytest.fixture(scope="module")
def big(small):
    """About 3 MB of data: more than the whole test file system."""
    n = 200_000
    return xr.Dataset({"receptance": ("frequency", np.linspace(1, 2, n) * (1 - 1j),
                                      {"units": "m/N", "long_name": "point receptance"})},
                      coords={"frequency": ("frequency", np.linspace(1, 1e4, n), {"units": "Hz", "long_name": "f"})},
                      attrs={"study": "receptance"})


@pytest.fixture
def small_disk(tmp_path):
    path = tmp_path / "small"
    path.mkdir()
    if shutil.which("mount") is None:
        pytest.skip("no mount command: cannot make a small file system")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", str(path)], capture_output=True,
                          text=True, check=False)
    if done.returncode:
        pytest.skip(f"cannot mount a 2 MB tmpfs here ({done.stderr.strip()}); needs root where mounts are allowed")
    try:
        yield path
    finally:
        if subprocess.run(["umount", str(path)], capture_output=True, check=False).returncode:
            subprocess.run(["umount", "-l", str(path)], capture_output=True, check=False)


def test_a_full_disk_is_one_error_naming_the_file_and_keeps_the_earlier_result(small, big, small_disk):
    path = save_result(small, small_disk / "run" / "result.nc")
    digest = path.with_name("result.nc.sha256").read_text()
    with pytest.raises(ResultWriteError) as info:
        save_result(big, path)
    assert isinstance(info.value, RailfwError) and isinstance(info.value, OSError)
    assert str(info.value).startswith(f"no space left on device writing {path} (the file system is full")
    assert sorted(p.name for p in path.parent.iterdir()) == ["result.nc", "result.nc.sha256"]  # no .part
    assert path.with_name("result.nc.sha256").read_text() == digest
    xr.testing.assert_identical(open_result(path), small)  # the earlier result, whole and verified


def test_a_result_that_fills_the_disk_exactly_still_fails_cleanly(small, big, small_disk):
    """The disk fills up while writing (little space left, no reservation refusing it first)."""
    filler = small_disk / "filler"
    with open(filler, "wb", buffering=0) as f, contextlib.suppress(OSError):
        while True:
            f.write(b"\0" * 4096)
    os.truncate(filler, filler.stat().st_size - 60_000)  # about 60 kB left: the small result may not fit
    target = small_disk / "result.nc"
    for ds in (big, small):
        try:
            save_result(ds, target)
        except ResultWriteError as exc:
            assert "no space left on device" in str(exc)
        assert not list(small_disk.glob("*.part"))
    if target.exists():
        open_result(target)  # whatever is there is whole


def test_a_read_only_target_is_one_error(small, tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=1m", "tmpfs", str(folder)], capture_output=True,
                          text=True, check=False) if shutil.which("mount") else None
    if done is None or done.returncode:
        pytest.skip("cannot mount a read-only tmpfs here (needs root where mounts are allowed)")
    try:
        with pytest.raises(ResultWriteError, match=r"cannot write .*result\.nc: Read-only file system"):
            save_result(small, folder / "result.nc")
    finally:
        subprocess.run(["umount", str(folder)], capture_output=True, check=False)


def test_the_saved_file_is_whole_and_its_digest_matches(small, tmp_path):
    import hashlib

    path = save_result(small, tmp_path / "result.nc")
    recorded = path.with_name("result.nc.sha256").read_text().split()
    assert recorded == [hashlib.sha256(path.read_bytes()).hexdigest(), "result.nc"]
    with h5py.File(path, "r") as f:  # plain HDF5, readable by any tool
        assert "receptance__real" in f
    xr.testing.assert_identical(open_result(path), small)


def test_a_file_that_fails_half_way_through_opening_prints_nothing(small, tmp_path, monkeypatch, capfd):
    """h5netcdf's File whose opening failed after HDF5 opened it (a damaged root attribute) used to
    print "Exception ignored in: <function File.close ...> AttributeError: ... '_writable'"."""
    path = save_result(small, tmp_path / "result.nc")
    original = h5py.AttributeManager.get

    def damaged(self, name, default=None):
        if name == "_nc3_strict":
            raise OSError("Unable to synchronously read attribute (damaged)")
        return original(self, name, default)

    monkeypatch.setattr(h5py.AttributeManager, "get", damaged)
    reported = []
    monkeypatch.setattr(sys, "unraisablehook", reported.append)  # what Python would print
    with contextlib.suppress(Exception):  # the control: without open_result the complaint comes
        xr.load_dataset(path, engine="h5netcdf")
    gc.collect()
    assert [type(r.exc_value) for r in reported] == [AttributeError] and "_writable" in str(reported[0].exc_value)
    reported.clear()
    with pytest.raises(ResultFileError, match=r"result\.nc: not a readable railfw result file \(OSError: .*damaged"):
        open_result(path, verify=False)
    gc.collect()
    assert reported == [] and "Exception ignored" not in capfd.readouterr().err
