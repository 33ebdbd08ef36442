"""Result files that were corrupted, edited or truncated after saving fail loudly, naming the file."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import xarray as xr

import railfw
from railfw.errors import RailfwError, ResultFileError
from railfw.results.netcdf import CHECKSUM_ATTR, data_checksum, open_result, save_result


@pytest.fixture(scope="module")
def result():
    return railfw.run_study(railfw.compose(["n_jobs=1", "frequency.num=60", "track.num_supports=160"]))


@pytest.fixture
def saved(result, tmp_path):
    """A saved result travelling alone (as an MLflow artifact): only the in-file checksums guard it."""
    path = save_result(result, tmp_path / "result.nc")
    path.with_name("result.nc.sha256").unlink()
    return path


@pytest.fixture
def saved_with_digest(result, tmp_path):
    """A saved result with its whole-file digest beside it, as save_result leaves it."""
    return save_result(result, tmp_path / "result.nc")


def test_round_trip_is_identical_and_every_variable_carries_a_checksum(result, saved):
    xr.testing.assert_identical(open_result(saved), result)
    with h5py.File(saved, "r") as f:
        for name in ("receptance__real", "receptance__imag", "tdr", "frequency", "band_label"):
            assert len(f[name].attrs[CHECKSUM_ATTR]) == 64


def test_checksum_is_independent_of_dtype_and_byte_order():
    x = np.arange(7) / 8  # exact in float32
    assert data_checksum(x) == data_checksum(x.astype(">f8")) == data_checksum(x.astype(np.float32))
    assert data_checksum(np.arange(3, dtype=">i4")) == data_checksum(np.arange(3))
    assert data_checksum(x) != data_checksum(x[::-1]) and data_checksum(x) != data_checksum(x.reshape(1, 7))


def test_changed_variable_data_fail_their_checksum(saved):
    with h5py.File(saved, "r+") as f:  # rewrite the stored data in place, attributes untouched
        f["receptance__real"][5] *= 1e11
    with pytest.raises(ResultFileError, match=r"result\.nc.*'receptance__real'.*checksum"):
        open_result(saved)
    assert open_result(saved, verify=False)["receptance"].values[5].real != 0  # opt-out still reads


def test_changed_configuration_attribute_fails(saved):
    with h5py.File(saved, "r+") as f:
        f.attrs["spacing"] = 0.65
    with pytest.raises(ResultFileError, match=r"result\.nc.*global attributes"):
        open_result(saved)


def _flip(path, start, count=64):
    raw = bytearray(path.read_bytes())
    for i in range(start, start + count):
        raw[i] ^= 0xFF
    path.write_bytes(bytes(raw))


def test_flipped_bytes_inside_variable_data_fail_the_checksum(saved):
    with h5py.File(saved, "r") as f:
        offset = f["transfer_receptance__real"].id.get_offset()  # contiguous, uncompressed data
    _flip(saved, offset + 8 * 100)
    with pytest.raises(ResultFileError, match=rf"{saved}: variable 'transfer_receptance__real' fails its checksum"):
        open_result(saved)


@pytest.mark.parametrize("name", ["receptance__imag", "decay_rate", "tdr_narrowband", "frequency"])
def test_flipped_bytes_in_any_variable_fail_its_checksum(saved, name):
    with h5py.File(saved, "r") as f:
        offset, size = f[name].id.get_offset(), f[name].id.get_storage_size()
    _flip(saved, offset + size // 2 - 8, count=16)
    with pytest.raises(ResultFileError, match=rf"{saved}: variable '{name}' fails its checksum"):
        open_result(saved)


@pytest.mark.parametrize("where", [0.05, 0.3, 0.5, 0.7, 0.95])
def test_flipped_bytes_anywhere_fail_the_file_digest_before_hdf5_reads_them(saved_with_digest, where):
    # without the digest some flips in the HDF5 metadata make the HDF5 library loop for ever
    path = saved_with_digest
    _flip(path, int(where * (path.stat().st_size - 64)))
    with pytest.raises(ResultFileError, match=rf"{path}: the file differs from the SHA-256 recorded in result.nc"):
        open_result(path)


def test_digest_beside_an_intact_file_passes_and_is_replaced_on_save(result, saved_with_digest):
    digest = saved_with_digest.with_name("result.nc.sha256")
    assert digest.read_text().split()[1:] == ["result.nc"]
    xr.testing.assert_identical(open_result(saved_with_digest), result)
    save_result(result.isel(frequency=slice(0, 10)), saved_with_digest)
    assert open_result(saved_with_digest).sizes["frequency"] == 10


@pytest.mark.parametrize(("drop", "left"), [("receptance__imag", "__real"), ("receptance__real", "__imag")])
def test_lone_complex_part_is_an_error(saved, drop, left):
    with h5py.File(saved, "r+") as f:
        del f[drop]
    with pytest.raises(ResultFileError, match=rf"result\.nc: variable 'receptance' has its {left} part"):
        open_result(saved)


@pytest.mark.parametrize("keep", [0.5, 0.1])
def test_truncated_or_foreign_files_raise_a_railfw_error_naming_the_file(saved, keep):
    raw = saved.read_bytes()
    saved.write_bytes(raw[: int(keep * len(raw))])
    with pytest.raises(RailfwError, match=r"result\.nc: not a readable railfw result file"):
        open_result(saved)
    saved.write_text("receptance = 1\n")
    with pytest.raises(ResultFileError, match=r"result\.nc"):
        open_result(saved)


def test_files_without_checksums_still_open(result, tmp_path):
    path = save_result(result, tmp_path / "plain.nc")
    path.with_name("plain.nc.sha256").unlink()
    with h5py.File(path, "r+") as f:
        for name in f:
            del f[name].attrs[CHECKSUM_ATTR]
    np.testing.assert_array_equal(open_result(path)["receptance"].values, result["receptance"].values)
