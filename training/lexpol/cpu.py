"""Process-wide CPU settings that make training faster without changing what it computes."""

from __future__ import annotations

import ctypes
import ctypes.util
import os

__all__ = ["retain_freed_memory"]

_M_TRIM_THRESHOLD, _M_TOP_PAD, _M_MMAP_THRESHOLD = -1, -2, -3


def retain_freed_memory() -> bool:
    """Make glibc keep freed memory for reuse instead of handing it back to the kernel.

    A SAC update allocates and frees tensors of a few MB each. glibc serves those with fresh
    ``mmap`` pages, so every update page-faults and zeroes its activations again; on the
    project's CPU that made ReLU and dtype casts 2-4x slower than on warm memory. With the
    thresholds raised, freed blocks stay in the heap and the next update reuses them.
    ``LEXPOL_MALLOC=system`` leaves glibc's defaults (for comparisons). Returns whether the
    setting was applied (False off glibc or when turned off).
    """
    if os.environ.get("LEXPOL_MALLOC") == "system":
        return False
    name = ctypes.util.find_library("c")
    if not name:
        return False
    try:
        mallopt = ctypes.CDLL(name).mallopt
    except (OSError, AttributeError):  # not glibc
        return False
    ok = mallopt(_M_MMAP_THRESHOLD, 1 << 30)  # blocks below 1 GiB come from the heap
    ok &= mallopt(_M_TRIM_THRESHOLD, (1 << 31) - 1)  # never trim the heap's top
    ok &= mallopt(_M_TOP_PAD, 256 << 20)  # grow the heap in 256 MiB steps
    return bool(ok)
