"""Import OMPL without its noise: its log, and nanobind's "leaked instances" report at exit.

The OMPL 2.0 wheel (nanobind bindings) does not expose ``nanobind.set_leak_warnings``, and its
module objects are never freed, so at interpreter shutdown nanobind always writes a long "leaked"
report to stderr (fd 2) even for a correct program. It is written after ``atexit`` handlers run,
so the only handle is to point fd 2 at /dev/null from an ``atexit`` handler.
"""
from __future__ import annotations

import atexit
import os
import sys
from types import ModuleType

_state: dict[str, object] = {}


def _mute_stderr_at_exit() -> None:
    try:
        sys.stderr.flush()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
    except (OSError, ValueError):  # stderr already closed: nothing to mute
        pass


def import_ompl(seed: int | None = None) -> tuple[ModuleType, ModuleType]:
    """(ompl.base, ompl.geometric) with OMPL's log off and the exit report muted.

    ``seed`` seeds OMPL's global RNG; OMPL accepts that only before its first RNG exists, so only
    the first call's seed counts in a process.
    """
    if "modules" not in _state:
        from ompl import base as ob, geometric as og, util as ou

        ou.setLogLevel(ou.LOG_NONE)
        if seed is not None:
            ou.RNG.setSeed(int(seed) + 1)  # OMPL treats seed 0 as "pick one at random"
        atexit.register(_mute_stderr_at_exit)
        _state["modules"] = (ob, og)
    return _state["modules"]  # type: ignore[return-value]
