"""Demonstrations for training: motion-planned by the task's demo script on sacr2.planning,
cached in ManiSkill's trajectory format, loaded as ``Episode``s, and used to reset episodes to demo
states.

The training loop needs two things from here (SACR2's N is ``sacr2.replay.mean_demo_length``)::

    demos = obtain_demos(cfg.demo, cfg.task)      # list[Episode], [] for demo=none
    obs = reset_to_demo(env, demo, step_index)    # SACBC's reset to a demo state

Modules: request (the configs resolved once: source, file, the task's demo script, the cache
key), generate (a request planned and recorded through sacr2.planning.recorder), io / loader (the
file format), reset, __main__ (CLI: ``python -m sacr2.demos task=reach demo.count=1000
demo.path=FILE.h5``). What to plan in an episode is the
task's: its demo script in ``tasks/<task>_demo.py``, found through ``sacr2.task_registry``.
"""
from __future__ import annotations

import contextlib
import fcntl
import logging
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import gymnasium as gym

from sacr2.demos.io import DemoFileError, read_json
from sacr2.demos.loader import load_demos
from sacr2.demos.request import SOURCES, DemoRequest, resolve
from sacr2.demos.reset import reset_to_demo
from sacr2.episode import Episode

if TYPE_CHECKING:
    from sacr2.planning.recorder import GenerationStats

__all__ = ["SOURCES", "DemoFileError", "check_env_id", "load_demos", "obtain_demos",
           "planned_demo_file", "reset_to_demo"]

log = logging.getLogger(__name__)


def obtain_demos(demo_cfg: Mapping, task_cfg: Mapping, *, env: gym.Env | None = None,
                 progress: bool = False) -> list[Episode]:
    """The demos a run starts with, by ``demo.source``:

    - ``none``: no demos, [].
    - ``planner``: the file at demo.path (default: keyed by the parameters under outputs/demos/),
      generated first if absent or made with other parameters (an explicit demo.path made with
      other parameters is refused instead of overwritten).
    - ``file``: any ManiSkill trajectory file of this task at demo.path (at most demo.count demos).

    One way through: the request is resolved once (sacr2.demos.request: the task's spec and the
    file's key), then the file is checked, planned and recorded if need be, and loaded.
    """
    request = resolve(demo_cfg, task_cfg)
    if request.source == "none":
        return []
    if request.source == "file":
        check_env_id(request.path, request.env_id)
        demos = load_demos(request.path, env=env, task=request.task, limit=request.count)
    else:
        path, _ = _planned(request, progress=progress)
        demos = load_demos(path, env=env, task=request.task)
    if request.count is not None and len(demos) < request.count:
        log.warning("%s: %d demos, fewer than the demo.count=%d asked for", request.path, len(demos), request.count)
    return demos


def check_env_id(path: Path, env_id: str) -> None:
    """Refuse, in one line naming both, a file recorded for another env than task.id (before any
    env is built for it)."""
    file_id = read_json(path)["env_info"]["env_id"]
    if file_id != env_id:
        raise DemoFileError(path, f"recorded for env {file_id!r}, the environment is {env_id!r} (task.id)")


def planned_demo_file(demo_cfg: Mapping, task_cfg: Mapping, *, force: bool = False,
                      progress: bool = False) -> tuple[Path, GenerationStats | None]:
    """The planner's demo file for these parameters, generated first if absent, made with other
    parameters, or ``force``d: (its path, the new file's stats, or None where it was there already)."""
    request = resolve(demo_cfg, task_cfg)
    if request.source != "planner":
        raise ValueError(f"demo.source={request.source}: only demo=planner generates a demo file")
    return _planned(request, force=force, progress=progress)


def _planned(request: DemoRequest, *, force: bool = False,
             progress: bool = False) -> tuple[Path, GenerationStats | None]:
    """Runs of a sweep and ``python -m sacr2.demos`` beside them all come here and hold the file's
    lock from the check to the last write: one generates, the others wait and read it. (A run
    started beside the CLI, before the CLI took the lock, failed to open the CLI's half-written
    file, and the CLI's next writes to it failed.) An explicit demo.path that holds demos of
    other parameters is refused unless ``force``: nothing a user made is overwritten by mistake."""
    from sacr2.demos.generate import matches, record

    path = request.path
    with _exclusive(path):
        if not force and matches(path, request.params):
            return path, None
        if not force and request.explicit_path and path.exists():
            raise DemoFileError(path, "exists but was not generated with these task/demo parameters; "
                                      "delete it or choose another demo.path")
        stats = record(request, path, progress=progress)
    if stats.successes < request.count:
        log.warning("%s: the planner made %d of the demo.count=%d demos asked for in %d attempts "
                    "(%d plan failures, %d execution failures)", path, stats.successes, request.count,
                    stats.attempts, stats.plan_failures, stats.execution_failures)
    return path, stats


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
