"""ManiSkill task definitions of this project; importing the package registers them with gym.

:func:`scene_points` is the one task-specific thing a logged rollout needs: the task's objects to
draw beside the TCP, for this project's tasks and the ManiSkill tasks it uses as registered.
"""
from __future__ import annotations

from collections.abc import Callable

import torch

from tasks import reach  # noqa: F401  (registers ReachTarget-v1)

__all__ = ["reach", "scene_points"]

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
