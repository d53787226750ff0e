"""The one way from sacr2 to the project's tasks (tasks/): a task id -> its TaskSpec.

The layers import one way only, so a task's demo script can build on the planning library without
an import cycle::

    sacr2.planning  <-  tasks  <-  sacr2.task_registry  <-  envs, config, rollout, demos, ...

Nothing else under sacr2 imports ``tasks`` (tests/test_layers.py checks it); lower layers get what
they need from a spec as arguments (the planner gets the robot's base pose). ``tasks`` imports
mani_skill, so it is imported on first use here, not when this module is.
"""
from __future__ import annotations

import functools
import importlib
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import torch

__all__ = ["TASKS_PACKAGE", "TaskSpec", "demo_script", "planned_tasks", "register_envs", "scene_points", "task_spec"]

TASKS_PACKAGE = "tasks"  # for a preload list: importing it registers the project's envs (register_envs)

ScenePoints = Callable[[Any], "dict[str, tuple[torch.Tensor, float]]"]


@dataclass(frozen=True)
class TaskSpec:
    """What sacr2 knows of a task beyond its gym registration."""

    env_id: str
    robot_base_pos: tuple[float, float, float]  # world position of the robot base (unrotated)
    # unwrapped env -> {name: (positions [num_envs, 3], radius in m)}: the objects a rollout draws
    scene_points: ScenePoints
    demo_script: str | None = None  # "module:Class" of its motion-planned demos; None: it has none


@functools.cache
def _specs() -> dict[str, TaskSpec]:
    """Every task of the project, in the order error messages list them."""
    from tasks import peg, pick, reach, stack

    return {
        reach.ENV_ID: TaskSpec(reach.ENV_ID, reach.ROBOT_BASE_POS, reach.scene_points, "tasks.reach_demo:ReachScript"),
        pick.ENV_ID: TaskSpec(pick.ENV_ID, pick.ROBOT_BASE_POS, pick.scene_points, "tasks.pick_demo:PickScript"),
        stack.ENV_ID: TaskSpec(stack.ENV_ID, stack.ROBOT_BASE_POS, stack.scene_points, "tasks.stack_demo:StackScript"),
        peg.ENV_ID: TaskSpec(peg.ENV_ID, peg.ROBOT_BASE_POS, peg.scene_points, "tasks.peg_demo:PegScript"),
    }


def register_envs() -> None:
    """Register this project's ManiSkill tasks with gym (ManiSkill's own register on its import)."""
    import tasks  # noqa: F401


def task_spec(env_id: str) -> TaskSpec | None:
    """The spec of task ``env_id``; None for a ManiSkill task the project does not list."""
    return _specs().get(env_id)


def planned_tasks() -> tuple[str, ...]:
    """The ids of the tasks that have motion-planned demos."""
    return tuple(i for i, spec in _specs().items() if spec.demo_script is not None)


def demo_script(env_id: str) -> tuple[ModuleType, type]:
    """(module, script class) of the motion-planned demos of task ``env_id``: the module gives the
    demos' cache key part (``demo_params``) and file name part (``demo_name``), the class plans an
    episode (sacr2.planning.recorder.DemoScript)."""
    spec = task_spec(env_id)
    if spec is None or spec.demo_script is None:
        raise ValueError(f"the motion planner plans demos for {', '.join(planned_tasks())}, not task.id={env_id}")
    module_name, cls = spec.demo_script.split(":")
    module = importlib.import_module(module_name)
    return module, getattr(module, cls)


def scene_points(base: Any) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the task's objects; {} for a task not listed."""
    spec = task_spec(base.spec.id) if getattr(base, "spec", None) is not None else None
    return spec.scene_points(base) if spec is not None else {}
