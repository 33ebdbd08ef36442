"""Keep the numerics' large temporaries in the heap: glibc ``malloc`` settings for this process.

The solvers' stacked operations allocate and free large arrays at every step. glibc serves
blocks above its mmap threshold (128 KiB, raised on the fly to the largest block freed) with a
fresh ``mmap`` and hands the top of the heap back to the system once more than twice that lies
free, so the same pages are mapped, zero-filled and faulted in over and over (what that cost,
and what each setting alone does: docs/performance.md, "Allocator and ufunc buffer (2026-12-17,
second stop)"). :func:`tune` fixes the mmap threshold at :data:`MMAP_THRESHOLD` and keeps up to
:data:`TRIM_THRESHOLD` of free heap (about the working memory of one frequency chunk,
:data:`railfw.parallel.policy.MEMORY_BUDGET`), once per process, before the first computation
(:func:`railfw.api.run_study`, and every chunk of :func:`railfw.parallel.sweep.map_chunks`, so in
each worker too).

Nothing is changed where it cannot apply or is not wanted: other C libraries (macOS, musl),
``RAILFW_MALLOC_TUNING=0``, or the user's own settings of the same (glibc's ``MALLOC_MMAP_THRESHOLD_``,
``MALLOC_TRIM_THRESHOLD_``, ``MALLOC_TOP_PAD_``, ``MALLOC_MMAP_MAX_`` or ``glibc.malloc`` tunables
in ``GLIBC_TUNABLES``, read at start-up). The cost: up to
:data:`TRIM_THRESHOLD` of freed memory stays with the process after a run instead of being
returned at once.
"""

from __future__ import annotations

import ctypes
import os
import sys

__all__ = ["tune", "MMAP_THRESHOLD", "TRIM_THRESHOLD"]

#: blocks up to this size (bytes) come from the heap: glibc's largest allowed value on 64 bits
MMAP_THRESHOLD = 32 * 2**20
#: free memory at the top of the heap (bytes) kept for the next allocations
TRIM_THRESHOLD = 256 * 2**20

# mallopt parameter numbers (glibc malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3

#: glibc's environment variables for the same settings (read at start-up)
_USER_SETTINGS = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_", "MALLOC_MMAP_MAX_")

_TUNED: dict[str, bool] = {}


def tune() -> bool:
    """Apply the settings once per process; True if glibc took them (False: left as they were)."""
    if "result" not in _TUNED:
        _TUNED["result"] = _apply()
    return _TUNED["result"]


def _apply() -> bool:
    if not sys.platform.startswith("linux") or os.environ.get("RAILFW_MALLOC_TUNING", "1") == "0":
        return False
    if any(name in os.environ for name in _USER_SETTINGS) or "glibc.malloc." in os.environ.get("GLIBC_TUNABLES", ""):
        return False  # the user's own glibc settings
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    # a libc whose mallopt is a stub (musl) answers 0 to both and changes nothing
    return mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1 and mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
