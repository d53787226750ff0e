"""PegInsertionSide-v1: ManiSkill's own task, used as registered (conf/task/peg.yaml); what this
project states about it beside ManiSkill's code: where the robot stands, and the objects a rollout
draws."""
from __future__ import annotations

from typing import Any

import torch

ENV_ID = "PegInsertionSide-v1"
# World position of the Panda's base (unrotated), as PegInsertionSideEnv._load_agent places it and
# _initialize_episode sets it again (mani_skill/envs/tasks/tabletop/peg_insertion_side.py);
# tests/test_task_suite.py checks it against the env.
ROBOT_BASE_POS = (-0.615, 0.0, 0.0)


def scene_points(base: Any) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the objects a logged rollout draws: the peg's
    head (the end that goes in) and the hole."""
    return {"peg_head": (base.peg_head_pos, float(base.peg_half_sizes[0, 1])),
            "hole": (base.box_hole_pose.p, float(base.box_hole_radii[0]))}
