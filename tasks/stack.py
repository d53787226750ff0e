"""StackCube-v1: ManiSkill's own task, used as registered (conf/task/stack.yaml); what this project
states about it beside ManiSkill's code: where the robot stands, and the objects a rollout draws."""
from __future__ import annotations

from typing import Any

import torch

ENV_ID = "StackCube-v1"
# World position of the Panda's base (unrotated), as StackCubeEnv._load_agent places it
# (mani_skill/envs/tasks/tabletop/stack_cube.py); tests/test_task_suite.py checks it against the env.
ROBOT_BASE_POS = (-0.615, 0.0, 0.0)


def scene_points(base: Any) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the objects a logged rollout draws: both cubes."""
    half = float(base.cube_half_size[0])
    return {"cubeA": (base.cubeA.pose.p, half), "cubeB": (base.cubeB.pose.p, half)}
