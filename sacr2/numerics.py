"""Which float kernels a run uses: this CPU's best (``numerics=native``), or the same ones on any
x86-64 CPU with AVX2 (``numerics=portable``), so that a record made on one CPU kind reproduces on
another (docs/numerics.md).

Four libraries pick their code by the CPU they find; each is capped (at x86-64-v3, AVX2 + FMA, where
the library allows it on every vendor):

- ATen's eager kernels (``ATEN_CPU_CAPABILITY``), which inductor's vector ISA also follows;
- MKL's BLAS and vector maths, under conditional numerical reproducibility (``MKL_CBWR``). MKL
  honours an ISA branch (AVX2, SSE4_2, ...) on Intel CPUs only: elsewhere it falls back to its
  AUTO branch (oneMKL developer guide, "Getting Started with Conditional Numerical
  Reproducibility"; measured on an AMD EPYC: ``mkl_serv_cbwr_get`` reports AUTO for both). The
  one branch that holds on every vendor's x86-64 is COMPATIBLE (SSE2); STRICT also pins the few
  functions that CNR alone leaves free;
- oneDNN (``ONEDNN_MAX_CPU_ISA``);
- the C++ that inductor compiles for ``algo.compile``: ``-march=native`` by default, so that the
  compiler's own vectorisation and FMA contraction follow the machine.

Each of them reads its setting once, when the process first needs it, so ``apply`` must run
before the first tensor operation of the process. The simulator (SAPIEN/PhysX) has no such switch.
"""
from __future__ import annotations

import os
import platform
from typing import Any, NamedTuple

from sacr2.config import ConfigError

MODES = ("native", "portable")
PORTABLE_ENV = {"ATEN_CPU_CAPABILITY": "avx2", "MKL_CBWR": "COMPATIBLE,STRICT", "ONEDNN_MAX_CPU_ISA": "AVX2"}
PORTABLE_MARCH = "x86-64-v3"  # the x86-64 psABI level with AVX2, FMA, BMI2: what ``avx2`` means to gcc
PORTABLE_SIMDLEN = 256
ATEN_ISA = "AVX2"  # torch.backends.cpu.get_cpu_capability() once capped


class CPUInfo(NamedTuple):
    """The first CPU of /proc/cpuinfo: its model name, its flags, and its vendor's family and model
    numbers, which tell generations apart that share a name ("AMD EPYC" is Zen 1 at family 23 and
    Zen 3 at family 25); the numbers are None where the file has none."""

    model: str
    flags: set[str]
    family: int | None = None
    model_number: int | None = None


def generation(family: int | None, model_number: int | None) -> str:
    """"family 23 model 1", or "" where the numbers are unknown: how reports name a CPU's generation."""
    return "" if family is None else f"family {family} model {model_number}"


# AMD's family numbers (0x17, 0x19, 0x1a) are AMD's own (Intel's x86-64 CPUs are family 6), so the pair
# names a generation without the vendor: the ones this project's machines have been
MICROARCHITECTURES = {(23, 1): "Zen 1", (25, 1): "Zen 3", (25, 17): "Zen 4", (26, 2): "Zen 5"}


def cpu_label(model: str, family: int | None, model_number: int | None) -> str:
    """"AMD EPYC Zen 4" where the generation is known, "Intel Xeon family 6 model 85" where only its
    numbers are, the model name alone where neither is: how a table names the CPU a figure came from."""
    name = MICROARCHITECTURES.get((family, model_number)) or generation(family, model_number)
    return f"{model} {name}" if name else model


def widest_vectors(flags: set[str] | list[str]) -> str:
    """"AVX-512", "AVX2" or "" (narrower or unknown): the widest vector unit the CPU has, which is not
    what a run used where portable mode caps the kernels at AVX2."""
    return "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else ""


def cpuinfo() -> CPUInfo:
    """This machine's :class:`CPUInfo`; where /proc/cpuinfo cannot be read, the platform's processor
    or machine name and no flags."""
    fields: dict[str, str] = {}
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, value = line.partition(":")
                key = key.strip()
                if key == "flags":
                    fields[key] = value
                    break  # the first CPU's block ends with its flags
                fields.setdefault(key, value.strip())
    except OSError:
        pass

    def number(key: str) -> int | None:
        return int(fields[key]) if fields.get(key, "").isdigit() else None

    return CPUInfo(fields.get("model name") or platform.processor() or platform.machine(),
                   set(fields.get("flags", "").split()), number("cpu family"), number("model"))


def apply(mode: str) -> None:
    """Set this process's kernels for ``mode`` (``numerics``); ``native`` changes nothing.

    Raises ConfigError if the CPU lacks AVX2 or FMA, or if the process already chose its kernels
    otherwise (a tensor operation ran before, under another mode).
    """
    if mode not in MODES:
        raise ConfigError(f"numerics={mode!r} is invalid: expected one of {', '.join(MODES)}")
    if mode == "native":
        return
    missing = {"avx2", "fma"} - cpuinfo().flags
    if missing:
        raise ConfigError(f"numerics=portable pins x86-64 AVX2 kernels, and this CPU lacks {', '.join(sorted(missing))}; "
                          "use numerics=native")
    os.environ.update(PORTABLE_ENV)  # environment: also what the env workers and compile workers inherit
    import torch
    import torch._inductor.config as inductor

    inductor.cpp.march = PORTABLE_MARCH
    inductor.cpp.simdlen = PORTABLE_SIMDLEN
    isa = torch.backends.cpu.get_cpu_capability()
    torch.ones(2, 2) @ torch.ones(2, 2)  # MKL reads MKL_CBWR on its first call: this one, or an earlier
    mkl = mkl_branch()
    if isa != ATEN_ISA or (mkl is not None and mkl.split(",")[0] != PORTABLE_ENV["MKL_CBWR"].split(",")[0]):
        raise ConfigError(f"numerics=portable: this process already runs ATen {isa} and MKL {mkl} kernels (a tensor "
                          "operation ran before the mode was set, e.g. an earlier job of a sequential sweep with "
                          "numerics=native); run each mode in its own process")


def describe() -> dict[str, Any]:
    """This process's settings as a provenance entry records them: the mode they amount to, the
    variables of :data:`PORTABLE_ENV` as set, and inductor's ``-march``."""
    import torch._inductor.config as inductor

    env = {k: os.environ.get(k) for k in PORTABLE_ENV}
    mkl = mkl_branch()
    portable = env == PORTABLE_ENV and inductor.cpp.march == PORTABLE_MARCH and mkl in (None, PORTABLE_ENV["MKL_CBWR"])
    return {"mode": "portable" if portable else "native", "env": env, "inductor_march": inductor.cpp.march or "native",
            "mkl_branch": mkl}


# MKL's CNR branch codes (mkl_cbwr.h), the ones a run can meet
_MKL_BRANCHES = {0: "OFF", 1: "OFF", 2: "AUTO", 3: "COMPATIBLE", 4: "SSE2", 6: "SSSE3", 7: "SSE4_1", 8: "SSE4_2",
                 9: "AVX", 10: "AVX2", 12: "AVX512", 14: "AVX512_E1"}
_MKL_STRICT = 0x10000


def mkl_branch() -> str | None:
    """The CNR branch MKL runs (what it made of ``MKL_CBWR``, e.g. AUTO where the CPU is not
    Intel's), read from torch's bundled MKL; None where torch has no MKL. Call it after the
    first matrix product: MKL reads ``MKL_CBWR`` then."""
    import ctypes
    from pathlib import Path

    import torch

    try:
        lib = ctypes.CDLL(str(Path(torch.__file__).parent / "lib" / "libtorch_cpu.so"))
        get = lib.mkl_serv_cbwr_get
    except (OSError, AttributeError):
        return None
    get.argtypes, get.restype = [ctypes.c_int], ctypes.c_int
    code = get(-1)  # MKL_CBWR_ALL: the branch and the STRICT bit
    name = _MKL_BRANCHES.get(code & ~_MKL_STRICT, str(code & ~_MKL_STRICT))
    return name + (",STRICT" if code & _MKL_STRICT else "")
