"""``algo.compile``: whether the SAC update runs as one ``torch.compile`` graph or eagerly.

``auto`` compiles a run long enough to repay the compilation (tens of seconds on a CPU; every
committed paper result ran compiled) where a C++ compiler is there for inductor's CPU kernels,
and keeps a short run (``budget=smoke``, tests) and a machine without one eager. Both paths
compute the same update; their float rounding differs, so a compiled and an eager run of one seed
part ways early (README, Results).
"""
from __future__ import annotations

import os
import shutil

AUTO_MIN_UPDATES = 10_000  # ~1 min of updates here, a few times the compile time


def cxx_compiler() -> str | None:
    """The C++ compiler inductor would use ($CXX, else c++, g++ or clang++ on PATH), or None."""
    for name in (os.environ.get("CXX"), "c++", "g++", "clang++"):
        path = shutil.which(name) if name else None
        if path:
            return path
    return None


def choose_compile(setting: bool | str, updates: int) -> tuple[bool, str]:
    """(compile or not, the reason, for the run's log) for ``algo.compile`` = true, false or auto."""
    if setting is True or setting is False:
        return setting, f"algo.compile={str(setting).lower()}"
    if updates < AUTO_MIN_UPDATES:
        return False, f"algo.compile=auto: {updates} updates, too few to repay compiling"
    compiler = cxx_compiler()
    if compiler is None:
        return False, "algo.compile=auto: no C++ compiler found for torch.compile"
    return True, f"algo.compile=auto: {updates} updates, C++ compiler {compiler}"
