"""Files named by config keys (issue 20, items 7 and 11): regular UTF-8 text files only, with a size limit.

Every file input -- ``track.layout_file``, ``vehicle.wheel.modes_file``, ``track.preload.pad_table_file``,
the tabulated roughness and radiation ``file`` -- goes through :func:`railfw.parameter_tables.read_text_file`:
a directory, a FIFO, a device, a binary file or an oversized file is refused in one line naming the key
and saying what the path is, never read without end nor waited on. A layout (file or list) has at most
as many supports as ``track.num_supports`` allows.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import railfw
from railfw import registry
from railfw.errors import ConfigError
from railfw.parameter_tables import TEXT_FILE_LIMIT, read_text_file

#: a binary file: bytes that are not UTF-8 text
BINARY = bytes(range(128, 256)) * 8
#: the cap of track.num_supports (plausibility table)
MAX_SUPPORTS = 100_000


def _cli(args: list[str], cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    env = {**os.environ, "RAILFW_RUNS_DIR": str(cwd / "runs")}
    env.pop("MLFLOW_TRACKING_URI", None)
    return subprocess.run([sys.executable, "-m", "railfw", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout, check=False)


def _bad_paths(tmp_path: Path) -> dict[str, tuple[str, str]]:
    """kind -> (path, words the message must hold)."""
    binary = tmp_path / "binary.dat"
    binary.write_bytes(BINARY)
    folder = tmp_path / "folder"
    folder.mkdir()
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    big = tmp_path / "big.csv"
    with big.open("wb") as handle:  # sparse: no disk used
        handle.truncate(TEXT_FILE_LIMIT + 1_000_000)
    return {
        "binary": (str(binary), "is not UTF-8 text"),
        "directory": (str(folder), "is a directory"),
        "fifo": (str(fifo), "is a FIFO"),
        "device": ("/dev/zero", "is a character device"),
        "big": (str(big), "more than the 16 MB limit"),
        "missing": (str(tmp_path / "none.csv"), "no such file"),
    }


CLI_KEYS = {
    "track.layout_file": ["track.layout=file", "frequency.num=5"],
    "vehicle.wheel.modes_file": ["vehicle.wheel.model=modal", "frequency.num=5"],
    "track.preload.pad_table_file": ["study=preload", "vehicle=single_75kN"],
}


@pytest.mark.parametrize("key", list(CLI_KEYS))
def test_cli_refuses_files_that_are_not_regular_text(tmp_path, key):
    """One line, exit 2, naming the key and what the path is; a FIFO or /dev/zero does not hang the command."""
    for kind, (path, words) in _bad_paths(tmp_path).items():
        start = time.monotonic()
        proc = _cli([*CLI_KEYS[key], f"{key}={path}"], tmp_path, timeout=120)
        took = time.monotonic() - start
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2, (kind, proc.returncode, proc.stderr[-2000:])
        assert len(lines) == 1 and lines[0].startswith(f"railfw: error: {key}="), (kind, proc.stderr[-2000:])
        assert words in lines[0], (kind, lines[0])
        assert "Traceback" not in proc.stderr
        assert took < 60, (kind, took)


def test_read_text_file_kinds(tmp_path):
    for kind, (path, words) in _bad_paths(tmp_path).items():
        with pytest.raises(ConfigError) as info:
            read_text_file(path, "some.file")
        assert info.value.key == "some.file" and words in info.value.expected, (kind, info.value.expected)
    good = tmp_path / "good.csv"
    good.write_text("\ufeffposition\n0.0\n", encoding="utf-8")  # a byte-order mark is not part of the text
    assert read_text_file(good, "some.file") == "position\n0.0\n"
    assert read_text_file(str(good), "some.file", limit=100) == "position\n0.0\n"
    with pytest.raises(ConfigError, match=r"is 16 bytes, more than the 10 bytes limit"):
        read_text_file(good, "some.file", limit=10)
    nul = tmp_path / "nul.csv"
    nul.write_bytes(b"position\n\0\0\0\n")
    with pytest.raises(ConfigError, match="is not a text file"):
        read_text_file(nul, "some.file")
    with pytest.raises(ConfigError, match="a path"):
        read_text_file("", "some.file")


def test_binary_message_names_the_line(tmp_path):
    path = tmp_path / "latin1.csv"
    path.write_bytes("position\n0.0\n# caf\u00e9\n".encode("latin-1"))
    with pytest.raises(ConfigError, match=r"is not UTF-8 text \(line 3"):
        read_text_file(path, "track.layout_file")


@pytest.mark.parametrize("model,kind", [("roughness", "tabulated"), ("radiation", "tabulated")])
def test_csv_tables_refuse_files_that_are_not_regular_text(tmp_path, model, kind):
    cls = registry.load(model, kind)
    for name, (path, words) in _bad_paths(tmp_path).items():
        with pytest.raises(ConfigError) as info:
            cls({"file": path}, prefix="study.x")
        assert info.value.key == "study.x.file", name
        assert words in info.value.expected, (name, info.value.expected)


def test_layout_file_over_the_support_cap_is_refused_quickly(tmp_path):
    """10^6 rows: refused by the cap of track.num_supports, before the rows are parsed."""
    path = tmp_path / "long.csv"
    rows = np.round((np.arange(1_000_001) - 500_000) * 0.6, 1)
    path.write_text("position\n" + "\n".join(f"{z:.1f}" for z in rows) + "\n")
    assert path.stat().st_size < TEXT_FILE_LIMIT
    cfg = railfw.compose(["track.layout=file", f"track.layout_file={path}"])
    start = time.monotonic()
    with pytest.raises(ConfigError) as info:
        railfw.prepare(cfg)
    assert time.monotonic() - start < 10
    assert info.value.key == "track.layout_file"
    assert "1000001 supports" in info.value.expected and f"at most {MAX_SUPPORTS}" in info.value.expected


def test_layout_file_at_the_cap_is_read_and_checked_quickly(tmp_path):
    """10^5 supports with every column: read and checked (vectorised) within seconds."""
    n = MAX_SUPPORTS
    z = np.round((np.arange(n) - n // 2) * 0.6, 1)
    columns = "position,pad_stiffness,pad_loss_factor,sleeper_mass,ballast_stiffness,ballast_loss_factor"
    rows = "\n".join(f"{v:.1f},1.2e8,0.25,150,1.51e8,0.6" for v in z)
    path = tmp_path / "cap.csv"
    path.write_text(f"{columns}\n{rows}\n")
    assert path.stat().st_size < TEXT_FILE_LIMIT
    from railfw.assembly.layout import read_layout_file

    start = time.monotonic()
    positions, values = read_layout_file(path)
    assert time.monotonic() - start < 10
    assert positions.size == n and set(values) == set(columns.split(",")[1:])
    bad = path.read_text().replace("1.51e8,0.6\n", "1.51e8,-0.6\n", 1)
    (tmp_path / "bad.csv").write_text(bad)
    with pytest.raises(ConfigError, match=r"line 2: ballast_loss_factor -0.6 must be non-negative"):
        read_layout_file(tmp_path / "bad.csv")


def test_explicit_positions_over_the_support_cap_are_refused():
    from railfw.assembly.layout import check_positions

    z = (np.arange(MAX_SUPPORTS + 1) - MAX_SUPPORTS // 2) * 0.6
    with pytest.raises(ConfigError, match=f"{MAX_SUPPORTS + 1} supports.*at most {MAX_SUPPORTS}"):
        check_positions(z, "track.positions")
