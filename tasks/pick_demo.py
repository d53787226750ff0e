"""PickCube-v1's demo script: a top-down grasp matched to the cube's yaw, then the cube carried to
the goal, as one timed joint reference with a gripper command per step.

Phases (each a collision-free joint motion, timed by toppra and at rest at its end):

1. approach: from the start pose to ``grasp.pregrasp`` m above the grasp pose, fingers open, the
   cube an obstacle (straight joint path, else OMPL RRTConnect);
2. descend: straight down onto the grasp pose, the TCP ``grasp.height`` above the cube's centre (the cube is no
   obstacle now: the open fingers straddle it);
3. close: ``grasp.settle_steps`` periods at rest for the arm to catch up with the reference, then
   ``grasp.close_steps`` with the gripper closing;
4. lift: ``grasp.lift`` m straight up with the cube (which starts on the table, so only the hand
   is checked against it);
5. carry: to the pose that puts the cube's centre at the goal, the held cube (a box at the TCP)
   checked against the table too; then hold there, at rest, which
   PickCube-v1's success needs (cube within 2.5 cm of the goal, every arm joint under 0.2 rad/s).

Executed steps are checked too (:meth:`PickScript.free`): a demo whose hand came near the table
is not kept.

The grasp is full-pose IK (sacr2.planning.planner.MotionPlanner.pose_ik): the TCP's approach axis
(its z) points down and its closing axis (its y) is normal to one of the cube's side faces, the
one of the four that turns the wrist least from where it starts.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from sacr2.planning.naming import script_settings, settings_suffix
from sacr2.planning.plan import Plan
from sacr2.planning.planner import MotionPlanner, PlannerConfig
from sacr2.planning.robot_model import load_robot_model

FINGERS = ("panda_finger_joint1", "panda_finger_joint2")
FINGER_OPEN = 0.04  # m per finger: the Panda's full opening (the gripper action's +1)
OPEN, CLOSED = 1.0, -1.0  # normalized gripper actions: targets 0.04 and -0.01 m per finger
PLAN_PADDING = 0.01  # m over the table that plans keep: a margin for the PD drive's tracking error
EXECUTED_PADDING = 0.002  # m over the table that an executed demo's hand must keep


@dataclass(frozen=True)
class GraspConfig:
    """The grasp's settings (conf/task/pick.yaml, key ``grasp``)."""

    pregrasp: float = 0.05  # m above the grasp pose: where the approach ends and the descent starts
    height: float = 0.01  # m of the grasp's TCP above the cube's centre: the fingertips keep off the padded table
    settle_steps: int = 2  # control periods at rest at the grasp pose before closing: the drive lags the reference
    close_steps: int = 5  # control periods at rest while the fingers close on the cube
    lift: float = 0.05  # m straight up before the carry, so the cube leaves the table cleanly
    clearance: float = 0.005  # m: the held cube's lowest point stays this far above the padded table
    # The pick's own timing, in place of demo.planner's v_max / a_max: at the reach's 0.6 rad/s and
    # 4 rad/s^2 a pick takes 37-62 steps, past PickCube-v1's 50; faster than ~1 rad/s the drive lags
    # the reference by more than the grasp's margins (conf/task/pick.yaml).
    v_max: float = 1.0  # rad/s
    a_max: float = 10.0  # rad/s^2


def grasp_config(task: Mapping[str, Any]) -> GraspConfig:
    """GraspConfig from task.grasp (unknown keys are a user error)."""
    return script_settings(GraspConfig, task, "grasp")


def demo_params(task: Mapping) -> dict[str, Any]:
    """What the demos depend on in the task config beyond env, robot, control mode and horizon
    (part of the cache key): the grasp's settings."""
    return {"grasp": vars(grasp_config(task))}


def demo_name(task: Mapping) -> str:
    """The demo file name's task part: none for the default grasp, else ``_g`` and a hash of it."""
    return settings_suffix("_g", vars(grasp_config(task)), vars(GraspConfig()))


def top_down_rotation(closing_yaw: float) -> np.ndarray:
    """TCP rotation [x | y | z] with z (approach) pointing down and y (closing) at ``closing_yaw``
    about the world z axis; x = y cross z, as mani_skill's Panda.build_grasp_pose builds it."""
    approach = np.array([0.0, 0.0, -1.0])
    closing = np.array([math.cos(closing_yaw), math.sin(closing_yaw), 0.0])
    return np.stack([np.cross(closing, approach), closing, approach], axis=1)


def grasp_yaw(cube_yaw: float, hand_yaw: float) -> float:
    """The closing direction among the cube's four face normals (cube_yaw + k * 90 deg) that is
    nearest the hand's current closing direction, so the wrist turns at most 45 deg."""
    candidates = cube_yaw + np.arange(4) * (math.pi / 2)
    turn = (candidates - hand_yaw + math.pi) % (2 * math.pi) - math.pi
    return float(candidates[int(np.argmin(np.abs(turn)))])


class PickScript:
    """Plans a pick demo for an env just reset (sacr2.planning.recorder runs it)."""

    def __init__(self, cfg: PlannerConfig, task: Mapping[str, Any], robot_base_pos: Sequence[float], *,
                 cube_half_size: float = 0.02) -> None:
        self.grasp = grasp_config(task)
        cfg = replace(cfg, v_max=self.grasp.v_max, a_max=self.grasp.a_max)
        self.half = float(cube_half_size)
        robot = str(task["robot"])
        if robot != "panda":
            raise ValueError(f"task.robot={robot}: the pick demos are planned for ManiSkill's panda")
        free = load_robot_model(robot, base_pos=robot_base_pos, urdf_name="panda_v2", table_padding=PLAN_PADDING,
                                locked=dict.fromkeys(FINGERS, FINGER_OPEN))
        free.add_box("cube", [self.half] * 3)
        # Fingers on the cube's faces, the cube held at the TCP: what the carry must keep off the table.
        held = load_robot_model(robot, base_pos=robot_base_pos, urdf_name="panda_v2", table_padding=PLAN_PADDING,
                                locked=dict.fromkeys(FINGERS, self.half))
        # the TCP's z axis points down at the grasp, so the cube's centre is grasp.height along it
        held.add_box("held", [self.half] * 3, at_tcp=True, offset=[0.0, 0.0, self.grasp.height])
        self.open_hand = MotionPlanner(free, cfg)
        self.holding = MotionPlanner(held, cfg)
        self._executed_open, self._executed_closed = (
            MotionPlanner(load_robot_model(robot, base_pos=robot_base_pos, urdf_name="panda_v2",
                                           table_padding=EXECUTED_PADDING, locked=dict.fromkeys(FINGERS, width)), cfg)
            for width in (FINGER_OPEN, self.half))
        self._grasped_at = 0  # reference index where the close starts

    def plan(self, base: Any, q: np.ndarray) -> Plan | None:
        """The whole pick from arm configuration q; None if a phase finds no motion."""
        cube_p = base.cube.pose.p[0].cpu().numpy().astype(np.float64)
        w, _, _, z = base.cube.pose.q[0].cpu().numpy().astype(np.float64)  # wxyz, a yaw-only rotation
        cube_yaw = 2 * math.atan2(z, w)
        goal = base.goal_site.pose.p[0].cpu().numpy().astype(np.float64)
        c, s = math.cos(cube_yaw), math.sin(cube_yaw)
        self.open_hand.robot.place("cube", cube_p, np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
        _, R0 = self.open_hand.robot.tcp_pose(q)
        R = top_down_rotation(grasp_yaw(cube_yaw, math.atan2(R0[1, 1], R0[0, 1])))
        up = np.array([0.0, 0.0, 1.0])
        lowest = self.half + PLAN_PADDING + self.grasp.clearance  # the held cube's centre, at least
        # the TCP's target: the held cube's centre lies grasp.height below it
        carry_to = np.array([goal[0], goal[1], max(goal[2], lowest) + self.grasp.height])

        self.open_hand.robot.enable("cube")
        grasp_p = cube_p + self.grasp.height * up
        q_pre = self.open_hand.pose_ik(grasp_p + self.grasp.pregrasp * up, R, q)
        approach = None if q_pre is None else self.open_hand.connect(q, q_pre)
        self.open_hand.robot.enable("cube", False)
        if approach is None:
            return None
        q_grasp = self.open_hand.pose_ik(grasp_p, R, q_pre)
        descend = None if q_grasp is None else self.open_hand.connect(q_pre, q_grasp, straight_only=True)
        if descend is None:
            return None
        self.holding.robot.enable("held", False)
        q_lift = self.holding.pose_ik(grasp_p + self.grasp.lift * up, R, q_grasp)
        lift = None if q_lift is None else self.holding.connect(q_grasp, q_lift, straight_only=True)
        if lift is None:
            return None
        self.holding.robot.enable("held")
        q_goal = self.holding.pose_ik(carry_to, R, q_lift)
        carry = None if q_goal is None else self.holding.connect(q_lift, q_goal)
        if carry is None:
            return None
        for phase, g in ((approach, OPEN), (descend, OPEN), (lift, CLOSED), (carry, CLOSED)):
            phase.gripper = np.full(len(phase.q), g)
        grasped = approach.then(descend).hold(self.grasp.settle_steps).hold(self.grasp.close_steps, CLOSED)
        lifted = grasped.then(lift)
        self._grasped_at = grasped.steps
        return lifted.then(carry)

    def free(self, q_a: np.ndarray, q_b: np.ndarray, step: int) -> bool:
        """The executed motion from q_a to q_b (control step ``step``, towards reference index
        step + 1) keeps the hand EXECUTED_PADDING off the table: open up to the grasp, closed after.

        Plans keep PLAN_PADDING; under the held cube's weight the PD drive sags up to ~1.5 cm
        below a planned carry, so a carry to a goal near the table sets the cube down on it, which
        is fine, while the fingers stay clear of it."""
        model = self._executed_open if step < self._grasped_at else self._executed_closed
        return model.segment_free(q_a, q_b)
