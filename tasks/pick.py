"""PickCube-v1: ManiSkill's own task, used as registered (conf/task/pick.yaml); what this project
states about it beside ManiSkill's code: where the robot stands, and the objects a rollout draws."""
from __future__ import annotations

from typing import Any

import torch

ENV_ID = "PickCube-v1"
# World position of the Panda's base (unrotated), as PickCubeEnv._load_agent places it
# (mani_skill/envs/tasks/tabletop/pick_cube.py); tests/test_pick_task.py checks it against the env.
ROBOT_BASE_POS = (-0.615, 0.0, 0.0)


def scene_points(base: Any) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the objects a logged rollout draws: the cube and its goal."""
    return {"cube": (base.cube.pose.p, float(base.cube_half_size)),
            "goal": (base.goal_site.pose.p, float(base.goal_thresh))}
