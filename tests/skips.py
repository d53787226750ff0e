"""The skips CI accepts: each a fact of the platform that no set-up step of CI can change.

Under ``CI=true`` (``.ci/run``) every other skip fails the run (``tests/conftest.py``): a missing
extra or tool, which ``make test`` installs, would otherwise remove tests without a red run. A test
that skips for one of these reasons names it from here, so the reason reads the same in both places.
"""
from __future__ import annotations

# the allocator's settings are glibc's mallopt; another C library has no such call
NOT_GLIBC = "mallopt is glibc's"
# mounting a tmpfs needs CAP_SYS_ADMIN, which an unprivileged container cannot be given from inside
NO_TMPFS = "cannot mount a small tmpfs here (needs root)"

PLATFORM_SKIPS: dict[str, str] = {
    NOT_GLIBC: "a Linux without glibc (musl, e.g. Alpine) or another OS has no mallopt",
    NO_TMPFS: "the machine's privileges: an unprivileged runner or container cannot mount",
}


def allowed(reason: str) -> bool:
    """Whether CI accepts a skip with this reason (pytest's "Skipped: " prefix or not)."""
    return reason.removeprefix("Skipped: ").strip() in PLATFORM_SKIPS
