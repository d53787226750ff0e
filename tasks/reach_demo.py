"""The reach's demo script: one collision-free motion from the start pose into the ball
(sacr2.planning.planner.MotionPlanner.plan), for the panda stick, which has no gripper."""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from sacr2.planning.plan import Plan
from sacr2.planning.planner import MotionPlanner, PlannerConfig
from sacr2.planning.robot_model import load_robot_model


def demo_params(task: Mapping) -> dict[str, Any]:
    """What the demos depend on in the task config beyond env, robot, control mode and horizon
    (part of the cache key): the ball's radius and the box its centre is drawn from."""
    return {"target_radius": float(task["target_radius"]),
            "target_low": [float(v) for v in task["target_low"]],
            "target_high": [float(v) for v in task["target_high"]]}


def demo_name(task: Mapping) -> str:
    """The demo file name's task part: ``_r<radius>_box<low,high>``."""
    box = ",".join(f"{float(v):g}" for v in list(task["target_low"]) + list(task["target_high"]))
    return f"_r{float(task['target_radius']):g}_box{box}"


class ReachScript:
    """Plans a reach demo for an env just reset (sacr2.planning.recorder runs it)."""

    def __init__(self, cfg: PlannerConfig, task: Mapping[str, Any], robot_base_pos: Sequence[float]) -> None:
        self.planner = MotionPlanner(load_robot_model(str(task["robot"]), base_pos=robot_base_pos), cfg)

    def plan(self, base: Any, q: np.ndarray) -> Plan | None:
        """The timed motion into this episode's ball from arm configuration q; None if none is found."""
        target = base.target.pose.p[0].cpu().numpy().astype(np.float64)
        return self.planner.plan(q, target, float(base.target_radius))

    def free(self, q_a: np.ndarray, q_b: np.ndarray, step: int) -> bool:
        """The executed motion from q_a to q_b (at control step ``step``) is collision-free."""
        return self.planner.segment_free(q_a, q_b)
