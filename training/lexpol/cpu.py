"""Process-wide CPU settings that make training faster without changing what it computes."""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import os
import re
import warnings
from pathlib import Path

__all__ = ["bf16_is_native", "retain_freed_memory", "use_bf16"]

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


@functools.cache
def bf16_is_native() -> bool:
    """Whether this CPU has bf16 arithmetic in hardware (AMX or AVX512-BF16 in /proc/cpuinfo)."""
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return re.search(r"\b(amx_bf16|avx512_bf16)\b", info) is not None


def use_bf16(requested: bool, device_type: str = "cpu") -> bool:
    """Whether a run that asks for bf16 autocast gets it: on CUDA and on a CPU with bf16 in
    hardware, yes. Elsewhere torch emulates bf16: a 1280x400 @ 400x400 matmul took 221 ms in
    bf16 against 8.6 ms in fp32 on an AVX2-only EPYC (one thread), so the run falls back to fp32
    with a warning. ``LEXPOL_BF16=emulated`` keeps bf16 there (the tests cover that path)."""
    if not requested or device_type != "cpu" or bf16_is_native():
        return requested
    if os.environ.get("LEXPOL_BF16") == "emulated":
        return True
    warnings.warn("bf16 requested, but this CPU has no bf16 in hardware (AMX or AVX512-BF16), "
                  "where torch emulates it many times slower than fp32: running fp32 "
                  "(LEXPOL_BF16=emulated keeps bf16)", RuntimeWarning, stacklevel=2)
    return False
