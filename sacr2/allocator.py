"""glibc's malloc, told to keep the memory a process frees (``keep_freed_memory``).

By default glibc serves a block of 128 KiB or more with its own ``mmap``, hands it back to the
kernel when it is freed, and trims freed memory off the top of its heap; its threshold for both
slides up as large blocks are freed. An update allocates its activations anew at every call
(RLPD's sample-efficient critics: [10, 256, 256] floats, 2.6 MB a layer). Whether the threshold
settles above them depends on what the process allocated before: in some processes it never did,
and the kernel zeroed fresh pages for every buffer of every update, about 5,000 page faults an
update and 0.8x the speed of the same update without them (README, Speed). Kept, the freed blocks
are reused from the heap in every process: no page faults, the same arithmetic bit for bit.
"""
from __future__ import annotations

import ctypes
import platform

# <malloc.h>: the parameters mallopt sets
M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3
# glibc's largest mmap threshold on 64 bits (DEFAULT_MMAP_THRESHOLD_MAX): blocks above it (a
# replay's storage) still get their own mapping, made once
MMAP_THRESHOLD = 32 * 1024 * 1024
TRIM_THRESHOLD = 1 << 30  # hand nothing back to the kernel short of 1 GiB free at the heap's top


def keep_freed_memory() -> bool:
    """Serve blocks up to 32 MiB from the heap and keep freed memory in the process. Setting
    either value turns glibc's sliding mmap threshold off, so both are set. Returns False, and
    changes nothing, where the C library is not glibc (macOS, musl)."""
    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return False
    libc = ctypes.CDLL(None)
    kept = libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
    return libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1 and kept
