"""A run folder belongs to one process and one config.

One process: a job holds ``fcntl.flock`` on ``run.lock`` in its folder for as long as it runs; the
kernel drops the lock when the process ends in any way (exit, crash, SIGKILL, preemption), so a
requeued job gets in while a second live process is refused. The lock file says who holds it.

One config: a folder's run continues only under a config equal to its own, up to the keys that
cannot change its ``metrics.csv`` (:data:`RUN_IGNORED_KEYS`).

Hydra writes ``.hydra/`` into the folder before the task function runs; :func:`restore_hydra`
puts back what was there before (see :func:`install_hydra_backup`), so that a refused process
leaves the folder as it found it.
"""
from __future__ import annotations

import errno
import fcntl
import logging
import os
import socket
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping

from sacr2.config_upgrade import flatten, upgrade_flat

log = logging.getLogger("sacr2")

LOCK = "run.lock"
# Hydra's job log in a run folder, <hydra.job.name>.log (conf/config.yaml names the job "train"),
# and the format of Hydra's default job logging, which resume= writes it in too.
RUN_LOG = "train.log"
LOG_FORMAT = "[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"

# Config keys (dotted, or a prefix ending in ".") that cannot change a run's metrics.csv: where it
# was launched from, what was logged and how often, the evaluations (an env and seeds of their own,
# sacr2.evaluation), the checkpoint cadence, and the preset's name
# (a label: algo=sac_demo with L_n and L_BC spelled out is algo=sac_demo_star, and their runs of
# one seed write the same metrics.csv, byte for byte).
RUN_IGNORED_KEYS = ("resume", "algo.name", "logger.", "eval.", "hydra.", "train.checkpoint_every", "train.log_every")
# ... and the keys that do not define an experiment (a *variant*, sacr2.figures.runs): the seed, how
# it was run (device, threads, denormals, the update compiled or eager: the same mathematics, with
# other float rounding) and the smoothing of the success_rate column.
VARIANT_IGNORED_KEYS = RUN_IGNORED_KEYS + ("seed", "device", "torch_threads", "flush_denormal", "algo.compile",
                                           "train.success_window")


class RunFolderError(RuntimeError):
    """A run folder that this process may not use; the message names the folder (one line)."""


def is_ignored(key: str, ignored: tuple[str, ...]) -> bool:
    """Whether a dotted key is one of ``ignored``, or under one of its prefixes ending in ``.``."""
    return any(key == k or (k.endswith(".") and key.startswith(k)) for k in ignored)


_ABSENT = object()


def config_differences(old: Mapping[str, Any], new: Mapping[str, Any],
                       ignored: tuple[str, ...] = RUN_IGNORED_KEYS) -> dict[str, tuple[Any, Any]]:
    """{dotted key: (old value, new value)} of two resolved configs (plain nested dicts), less the
    ``ignored`` keys."""
    a, b = upgrade_flat(flatten(old)), upgrade_flat(flatten(new))
    return {k: (a.get(k, _ABSENT), b.get(k, _ABSENT)) for k in sorted(a.keys() | b.keys())
            if not is_ignored(k, ignored) and a.get(k, _ABSENT) != b.get(k, _ABSENT)}


def describe(differences: Mapping[str, tuple[Any, Any]]) -> str:
    """``seed: 0 -> 5, algo.gamma: 0.99 -> 0.9``."""
    show = lambda v: "(absent)" if v is _ABSENT else ("null" if v is None else str(v))  # noqa: E731
    return ", ".join(f"{k}: {show(a)} -> {show(b)}" for k, (a, b) in differences.items())


# -- one process per folder -------------------------------------------------------------------------
def _holder(path: Path) -> str:
    try:
        text = path.read_text().strip()
    except OSError:
        text = ""
    return text or "a process that has not written its name yet"


@contextmanager
def hold_run_folder(run_dir: Path) -> Iterator[None]:
    """Hold the folder's lock for the block, or raise RunFolderError naming the holder.

    The lock file is opened without truncating it, so a refused process changes nothing; the
    holder writes ``pid PID host HOST since TIME`` into it once it has the lock (and puts the old
    line back if the block refuses the folder with RunFolderError). The file stays
    after the run (removing a lock file races with a process that opened it): its content is
    only read while the lock is held. Where the filesystem has no locks (ENOLCK, ENOTSUP, ...)
    the run goes on with a warning."""
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    path = run_dir / LOCK
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            locked = True
        except OSError as err:
            if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise RunFolderError(f"{run_dir}: in use by another process ({_holder(path)}); "
                                     "one process per run folder") from None
            log.warning("%s: cannot be locked (%s): running without the one-process-per-folder check",
                        path, err.strerror or err)
            locked = False
        previous = path.read_bytes()
        if locked:
            stamp = time.strftime("%Y-%m-%dT%H:%M:%S%z")
            _rewrite(fd, f"pid {os.getpid()} host {socket.gethostname()} since {stamp}\n".encode())
        try:
            yield
        except RunFolderError:  # refused after all (another config): the lock file as it was too
            _rewrite(fd, previous)
            raise
    finally:
        os.close(fd)  # releases the lock (the kernel does the same if the process dies)


def _rewrite(fd: int, data: bytes) -> None:
    os.ftruncate(fd, 0)
    os.pwrite(fd, data, 0)


# -- .hydra/ as it was --------------------------------------------------------------------------------
_before: dict[Path, bytes | None] = {}  # .hydra/ files as they were before this process's Hydra wrote them


def install_hydra_backup() -> None:
    """Wrap Hydra's ``_save_config`` (hydra.core.utils, called by ``run_job`` just before the task
    function) so that the first write of each file in this process remembers the bytes it
    replaces. ``sacr2.__main__`` calls it at import, so it holds in a launcher's worker process
    too (which imports the task function's module). Hydra's own files are never edited."""
    from hydra.core import utils

    save = getattr(utils, "_save_config", None)
    if save is None or getattr(save, "_sacr2_backup", False):
        return

    def save_config(cfg, filename: str, output_dir: Path) -> None:
        path = Path(output_dir) / filename
        if path not in _before:
            _before[path] = path.read_bytes() if path.is_file() else None
        save(cfg, filename, output_dir)

    save_config._sacr2_backup = True  # type: ignore[attr-defined]
    utils._save_config = save_config


def hydra_backup_installed() -> bool:
    from hydra.core import utils

    return getattr(getattr(utils, "_save_config", None), "_sacr2_backup", False)


def restore_hydra(run_dir: Path) -> None:
    """Put the run folder's ``.hydra/`` files back as they were before this process's Hydra wrote
    them (files it created are removed, and ``.hydra/`` itself if it is then empty and new)."""
    run_dir = Path(run_dir).resolve()
    created_dirs = set()
    for path, data in list(_before.items()):
        if path.resolve().parent.parent != run_dir:
            continue
        if data is None:
            path.unlink(missing_ok=True)
            created_dirs.add(path.parent)
        else:
            path.write_bytes(data)
        del _before[path]
    for d in created_dirs:
        try:
            d.rmdir()  # only if empty
        except OSError:
            pass


@contextmanager
def logging_to_run_log(run_dir: Path) -> Iterator[None]:
    """Append log records to the folder's :data:`RUN_LOG` meanwhile, as Hydra's job logging does
    for a job: ``resume=`` runs outside Hydra's job, and a continuation's lines belong with the
    run's first part (its wall time is read from them, ``sacr2.figures.wall_time``)."""
    handler = logging.FileHandler(Path(run_dir) / RUN_LOG, mode="a")
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    root = logging.getLogger()
    root.addHandler(handler)
    try:
        yield
    finally:
        root.removeHandler(handler)
        handler.close()
