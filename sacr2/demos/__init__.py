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

import gymnasium as gym

from sacr2.demos.io import DemoFileError
from sacr2.demos.loader import load_demos, mean_demo_length
from sacr2.demos.reset import reset_to_demo
from sacr2.episode import Episode

__all__ = ["DemoFileError", "load_demos", "mean_demo_length", "obtain_demos", "reset_to_demo"]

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
    from sacr2.demos.generate import cached_matches, generate_demos, resolve_path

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
    path = resolve_path(demo_cfg, task_cfg)
    with _exclusive(path):  # parallel runs of a sweep: one generates, the others wait and read it
        if not cached_matches(path, demo_cfg, task_cfg):
            if demo_cfg.get("path") and path.exists():
                raise DemoFileError(path, "exists but was not generated with these task/demo parameters; "
                                          "delete it or choose another demo.path")
            generate_demos(demo_cfg, task_cfg, path, progress=progress)
    return load_demos(path, env=env, task=task_cfg)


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
