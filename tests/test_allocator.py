"""sacr2.allocator.keep_freed_memory: buffers freed and allocated again, as an update's activations
are, come back without page faults. Each case runs in a fresh process, as malloc's settings are the
process's own."""
from __future__ import annotations

import platform
import subprocess
import sys

import pytest

from skips import NOT_GLIBC

pytestmark = pytest.mark.skipif(platform.system() != "Linux" or platform.libc_ver()[0] != "glibc",
                                reason=NOT_GLIBC)

TENSORS, ROUNDS = 8, 10
PAGES = 10 * 256 * 256 * 4 // 4096  # one [10, 256, 256] float tensor: an RLPD critic layer's activations

# Eight such buffers live together, then all freed: the pattern of one update's activations.
# glibc's threshold starts at 128 KiB and slides up as blocks are freed; where it settles depends on
# the process's history (in some processes an update faulted every round, in others not), so both
# cases pin it at its starting value first: the control shows that the count sees the faults.
SCRIPT = f"""
import ctypes, resource, sys, torch
from sacr2.allocator import M_MMAP_THRESHOLD, keep_freed_memory
assert ctypes.CDLL(None).mallopt(M_MMAP_THRESHOLD, 128 * 1024)
if sys.argv[1] == "keep":
    assert keep_freed_memory()

def one_round():
    xs = [torch.empty(10, 256, 256) for _ in range({TENSORS})]
    for x in xs:
        x.fill_(1.0)  # touch every page

for _ in range(3):  # the heap settles in a couple of rounds
    one_round()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range({ROUNDS}):
    one_round()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def page_faults(mode: str) -> int:
    out = subprocess.run([sys.executable, "-c", SCRIPT, mode], capture_output=True, text=True, check=True)
    return int(out.stdout.strip())


def test_freed_buffers_are_reused_without_page_faults() -> None:
    touched = TENSORS * ROUNDS * PAGES
    # blocks served by their own mmap go back to the kernel when freed: each round faults them in again
    assert page_faults("mmap") >= touched // 2
    # kept, they come back from the heap: at most a one-time growth of it (one buffer, now and then),
    # not a round's worth of faults in every round
    assert page_faults("keep") < TENSORS * PAGES
