"""Which code produced a run: ``provenance.yaml`` in its folder, one entry per process that trained.

Each entry holds the git commit of the source tree, the source files that differed from it (the
paths under :data:`SOURCE` with uncommitted changes: a run from such a tree is not reproducible from
the commit alone), the updates the process started from (0, or where a resume picked up), and the
versions of the packages that decide the numbers, and the CPU: a record reproduces exactly on
the CPU kind it was made on, and the vector ISA decides which kernels ran; and the numerics
mode (:mod:`sacr2.numerics`) with what the libraries made of it. Result records copy the file
(:mod:`sacr2.figures.archive`), so that records made in different sessions can be traced to their code.
"""
from __future__ import annotations

import platform
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

import yaml

from sacr2 import numerics

PROVENANCE = "provenance.yaml"
ROOT = Path(__file__).resolve().parents[2]
SOURCE = ("sacr2", "conf", "tasks")      # what decides a run's numbers; docs/ and tests/ do not
PACKAGES = ("torch", "mani_skill", "sapien", "numpy", "hydra-core")


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout if out.returncode == 0 else None


def _version(package: str) -> str | None:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def source_version() -> dict[str, Any]:
    """``{commit, modified}``: HEAD's hash (None outside a git checkout, as for an installed wheel)
    and the source paths whose working copy differs from it."""
    commit = (_git("rev-parse", "HEAD") or "").strip() or None
    status = _git("status", "--porcelain", "--", *SOURCE) if commit else None
    modified = sorted(line[3:] for line in (status or "").splitlines() if line.strip())  # "XY path"
    return {"commit": commit, "modified": modified}


# The /proc/cpuinfo flags that decide which float kernels the numeric libraries pick.
VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "f16c", "avx512f", "avx512bw", "avx512vl", "avx512_vnni",
                "avx512_bf16", "amx_tile")


def cpu() -> dict[str, Any]:
    """``{model, family, model_number, isa, flags}``: the CPU's model name, its vendor's family and
    model numbers (its generation), the ISA level ATen dispatches to
    (``torch.backends.cpu.get_cpu_capability``) and which of :data:`VECTOR_FLAGS` it has."""
    import torch

    info = numerics.cpuinfo()
    return {"model": info.model, "family": info.family, "model_number": info.model_number,
            "isa": torch.backends.cpu.get_cpu_capability(), "flags": [f for f in VECTOR_FLAGS if f in info.flags]}


def entry(start_update: int) -> dict[str, Any]:
    """This process's provenance entry."""
    return {**source_version(), "start_update": int(start_update), "python": platform.python_version(),
            "packages": {p: _version(p) for p in PACKAGES}, "cpu": cpu(), "numerics": numerics.describe()}


def read_provenance(run_dir: str | Path) -> list[dict[str, Any]]:
    """The entries of ``run_dir/provenance.yaml``; [] if there is none. Raises ValueError if it is
    not a YAML list."""
    path = Path(run_dir) / PROVENANCE
    if not path.is_file():
        return []
    try:
        loaded = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not YAML ({str(err).splitlines()[0]})") from None
    if not isinstance(loaded, list):
        raise ValueError(f"{path}: not a list of entries")
    return loaded


def record_provenance(run_dir: str | Path, start_update: int) -> Path:
    """Append this process's entry to ``run_dir/provenance.yaml`` (written whole, then renamed). A
    file that cannot be read is kept beside it as ``provenance.yaml.unreadable``, not overwritten."""
    path = Path(run_dir) / PROVENANCE
    try:
        earlier = read_provenance(run_dir)
    except ValueError:
        path.replace(path.with_name(PROVENANCE + ".unreadable"))
        earlier = []
    entries = earlier + [entry(start_update)]
    tmp = path.with_name(PROVENANCE + ".tmp")
    tmp.write_text(yaml.safe_dump(entries, sort_keys=False))
    tmp.replace(path)
    return path
