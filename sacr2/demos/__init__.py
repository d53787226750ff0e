"""Demonstrations for training: motion-planned by the task's demo script on sacr2.planning,
cached in ManiSkill's trajectory format, loaded as ``Episode``s, and used to reset episodes to demo
states.

The training loop needs three things from here::

    demos = obtain_demos(cfg.demo, cfg.task)      # list[Episode], [] for demo=none
    N = mean_demo_length(demos)                   # SACR2's N (paper sec. 4)
    obs = reset_to_demo(env, demo, step_index)    # SACBC's reset to a demo state

Modules: generate (the cache key and file, a task's demo script run through
sacr2.planning.recorder), io / loader (the file format), reset, __main__ (CLI: ``python -m
sacr2.demos task=reach demo.count=1000 demo.path=FILE.h5``). What to plan in an episode is the
task's: its demo script in ``tasks/<task>_demo.py``, found through ``sacr2.task_registry``.
"""
from __future__ import annotations

import contextlib
import fcntl
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import gymnasium as gym

from sacr2.demos.io import DemoFileError
from sacr2.demos.loader import load_demos, mean_demo_length
from sacr2.demos.reset import reset_to_demo
from sacr2.episode import Episode

if TYPE_CHECKING:
    from sacr2.planning.recorder import GenerationStats

__all__ = ["DemoFileError", "load_demos", "mean_demo_length", "obtain_demos", "planned_demo_file", "reset_to_demo"]

SOURCES = ("none", "planner", "file")


def obtain_demos(demo_cfg: Mapping, task_cfg: Mapping, *, env: gym.Env | None = None,
                 progress: bool = False) -> list[Episode]:
    """The demos a run starts with, by ``demo.source``:

    - ``none``: no demos, [].
    - ``planner``: the file at demo.path (default: keyed by the parameters under outputs/demos/),
      generated first if absent or made with other parameters (an explicit demo.path made with
      other parameters is refused instead of overwritten).
    - ``file``: any ManiSkill trajectory file of this task at demo.path (at most demo.count demos).
    """
    from sacr2.demos.generate import resolve_path

    source = str(demo_cfg.get("source", "none"))
    if source not in SOURCES:
        raise ValueError(f"demo.source={source!r} is invalid: choose one of {', '.join(SOURCES)}")
    if source == "none":
        return []
    count = demo_cfg.get("count")
    if source == "file":
        if not demo_cfg.get("path"):
            raise ValueError("demo.source=file needs demo.path=FILE.h5")
        return load_demos(resolve_path(demo_cfg, task_cfg), env=env, task=task_cfg,
                          limit=None if count is None else int(count))
    path, _ = planned_demo_file(demo_cfg, task_cfg, progress=progress)
    return load_demos(path, env=env, task=task_cfg)


def planned_demo_file(demo_cfg: Mapping, task_cfg: Mapping, *, force: bool = False,
                      progress: bool = False) -> tuple[Path, GenerationStats | None]:
    """The planner's demo file for these parameters, generated first if absent, made with other
    parameters, or ``force``d: (its path, the new file's stats, or None where it was there already).

    Runs of a sweep and ``python -m sacr2.demos`` beside them all come here and hold the file's
    lock from the check to the last write: one generates, the others wait and read it. (A run
    started beside the CLI, before the CLI took the lock, failed to open the CLI's half-written
    file, and the CLI's next writes to it failed.) An explicit demo.path that holds demos of
    other parameters is refused unless ``force``: nothing a user made is overwritten by mistake."""
    from sacr2.demos.generate import cached_matches, generate_demos, resolve_path

    path = resolve_path(demo_cfg, task_cfg)
    with _exclusive(path):
        if not force and cached_matches(path, demo_cfg, task_cfg):
            return path, None
        if not force and demo_cfg.get("path") and path.exists():
            raise DemoFileError(path, "exists but was not generated with these task/demo parameters; "
                                      "delete it or choose another demo.path")
        return path, generate_demos(demo_cfg, task_cfg, path, progress=progress)


@contextlib.contextmanager
def _exclusive(path: Path) -> Iterator[None]:
    """An exclusive lock on ``path``'s ``.lock`` file, held for the block (released if the process dies)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
