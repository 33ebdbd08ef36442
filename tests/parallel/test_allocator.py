"""The numerics' process settings: glibc keeps large temporaries in the heap, a small ufunc buffer
while chunks are computed (docs/performance.md, "Allocator and ufunc buffer (2026-12-17, second stop)")."""

from __future__ import annotations

import ctypes
import subprocess
import sys

import numpy as np
import pytest

import railfw.parallel.sweep as sweep
from railfw.parallel import allocator


class _MallInfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in (
        "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks", "keepcost")]


def _mmapped_blocks() -> int:
    """glibc's count of blocks served by mmap (mallinfo2, glibc >= 2.33)."""
    mallinfo2 = ctypes.CDLL(None).mallinfo2
    mallinfo2.restype = _MallInfo2
    return int(mallinfo2().hblks)


def _has_mallinfo2() -> bool:
    try:
        ctypes.CDLL(None).mallinfo2  # noqa: B018 - the lookup is the check
    except (OSError, AttributeError):
        return False
    return sys.platform.startswith("linux")


_RUN = """
import numpy as np, ctypes, json, sys
from railfw.parallel import allocator
class M(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks",
                                               "fsmblks", "uordblks", "fordblks", "keepcost")]
info = ctypes.CDLL(None).mallinfo2
info.restype = M
tuned = allocator.tune()
before = info().hblks
blocks = [np.ones(2**17 * k) for k in (1, 2, 8, 16)]  # 1, 2, 8, 16 MiB
middle = info().hblks
big = np.ones(2**23)  # 64 MiB: above the fixed threshold
print(json.dumps({"tuned": tuned, "heap": middle - before, "mapped": info().hblks - middle}))
"""


def _child(env_extra: dict[str, str]) -> dict:
    import json
    import os

    env = {k: v for k, v in os.environ.items() if k not in (*allocator._USER_SETTINGS, "GLIBC_TUNABLES")}
    env.pop("RAILFW_MALLOC_TUNING", None)
    env.update(env_extra)
    out = subprocess.run([sys.executable, "-c", _RUN], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


@pytest.mark.skipif(not _has_mallinfo2(), reason="needs glibc >= 2.33 (mallinfo2)")
def test_tuned_blocks_up_to_32_mib_come_from_the_heap_and_larger_ones_are_mapped():
    result = _child({})
    assert result == {"tuned": True, "heap": 0, "mapped": 1}
    untuned = _child({"RAILFW_MALLOC_TUNING": "0"})
    assert untuned["tuned"] is False and untuned["heap"] >= 1  # glibc's default maps a fresh 1 MiB block


@pytest.mark.skipif(not _has_mallinfo2(), reason="needs glibc >= 2.33 (mallinfo2)")
def test_the_users_own_glibc_settings_are_left_alone():
    assert _child({"MALLOC_TRIM_THRESHOLD_": "1048576"})["tuned"] is False
    assert _child({"GLIBC_TUNABLES": "glibc.malloc.mmap_threshold=4194304"})["tuned"] is False
    assert _child({"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX512F"})["tuned"] is True  # not malloc's


def test_tune_is_applied_once_per_process(monkeypatch):
    calls = []
    monkeypatch.setattr(allocator, "_TUNED", {})
    monkeypatch.setattr(allocator, "_apply", lambda: calls.append(1) or True)
    assert allocator.tune() and allocator.tune()
    assert calls == [1]


@pytest.mark.skipif(not _has_mallinfo2(), reason="needs glibc >= 2.33 (mallinfo2)")
def test_this_process_is_tuned_after_a_study():
    import railfw

    railfw.run_study(railfw.compose(["frequency.num=4", "study.tdr=false", "n_jobs=1"]))
    before = _mmapped_blocks()
    block = np.ones(2**18)  # 2 MiB
    assert _mmapped_blocks() == before
    del block


def test_chunks_are_computed_with_a_small_ufunc_buffer_which_is_restored_after():
    default = np.getbufsize()
    with sweep.computing():
        assert np.getbufsize() == sweep.UFUNC_BUFFER
    assert np.getbufsize() == default
    with pytest.raises(ZeroDivisionError), sweep.computing():
        1 / 0
    assert np.getbufsize() == default
    chunks = [slice(i, i + 1) for i in range(6)]
    for jobs in (1, 2):  # this process and a worker
        assert sweep.map_chunks(_bufsize, np.arange(6.0), chunks, n_jobs=jobs) == [sweep.UFUNC_BUFFER] * 6


def _bufsize(values):
    return np.getbufsize()
