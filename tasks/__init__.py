"""ManiSkill task definitions of this project; importing the package registers them with gym.

:func:`scene_points` is the one task-specific thing a logged rollout needs: the task's objects to
draw beside the TCP, for this project's tasks and the ManiSkill tasks it uses as registered.
:func:`demo_script` is the one task-specific thing the motion-planned demos need (sacr2.demos): a
module ``tasks/<task>_demo.py`` with the task's plan, the task config keys the demos depend on
(``DEMO_KEYS``) and the task's part of the demo file name (``demo_name``).
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType

import torch

from tasks import reach  # noqa: F401  (registers ReachTarget-v1)

__all__ = ["PLANNED_TASKS", "demo_script", "reach", "scene_points"]

# env id -> (unwrapped env -> {name: (positions [num_envs, 3], radius in m)})
_POINTS: dict[str, Callable[[object], dict[str, tuple[torch.Tensor, float]]]] = {
    reach.ENV_ID: lambda base: {"target": (base.target.pose.p, base.target_radius)},
    # ManiSkill's PickCube-v1 (conf/task/pick.yaml): the cube and its goal
    "PickCube-v1": lambda base: {"cube": (base.cube.pose.p, float(base.cube_half_size)),
                                 "goal": (base.goal_site.pose.p, float(base.goal_thresh))},
}


def scene_points(base) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the task's objects; {} for a task not listed."""
    points = _POINTS.get(base.spec.id) if getattr(base, "spec", None) is not None else None
    return points(base) if points is not None else {}


# env id -> the module of its demo script and the script's class
_DEMO_SCRIPTS = {
    reach.ENV_ID: ("tasks.reach_demo", "ReachScript"),
    "PickCube-v1": ("tasks.pick_demo", "PickScript"),
}
PLANNED_TASKS = tuple(_DEMO_SCRIPTS)


def demo_script(env_id: str) -> tuple[ModuleType, type]:
    """(module, script class) of the motion-planned demos of task ``env_id``."""
    if env_id not in _DEMO_SCRIPTS:
        raise ValueError(f"the motion planner plans demos for {', '.join(PLANNED_TASKS)}, not task.id={env_id}")
    module, cls = _DEMO_SCRIPTS[env_id]
    mod = importlib.import_module(module)
    return mod, getattr(mod, cls)
