"""StackCube-v1's demo script: cube A picked top-down as the pick picks its cube, carried over cube
B and set on it, then released, as one timed joint reference with a gripper command per step.

It plans what ManiSkill's own solution plans with mplib
(mani_skill/examples/motionplanning/panda/solutions/stack_cube.py): a grasp from cube A's box
(approach straight down, closing across the pair of faces nearest the hand's closing direction),
a reach 5 cm above it, the grasp, a lift, the move that puts A's centre one cube height above B's,
and the gripper opened. Phases (each a collision-free joint motion, timed by toppra and at rest at
its end):

1. approach: to ``grasp.pregrasp`` m above the grasp pose, fingers open, both cubes obstacles;
2. descend: straight down onto the grasp pose (cube A no obstacle now: the open fingers straddle it);
3. close: ``grasp.settle_steps`` periods at rest, then ``grasp.close_steps`` closing;
4. lift: ``grasp.lift`` m straight up with A (ManiSkill's solution lifts 10 cm);
5. carry: to ``grasp.hover`` m above the place pose, the held cube (a box at the TCP) checked
   against the table and against cube B grown by ``grasp.clearance``;
6. place: straight down until A's bottom is ``grasp.drop`` m over B's top (B no obstacle now);
7. release: ``grasp.settle_steps`` periods at rest for the arm to catch up, then the gripper opened and held for ``grasp.release_steps`` periods. StackCube-v1's success
   (A on B within 5 mm, A static, A not grasped) ends the episode there.

Executed steps are checked against the table as the pick's are (:meth:`StackScript.free`).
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
from tasks.pick_demo import CLOSED, EXECUTED_PADDING, FINGER_OPEN, FINGERS, OPEN, PLAN_PADDING, top_down_rotation

CARRY_YAWS = 5  # hand yaws tried for the placing, evenly over +-45 deg from the grasp's


@dataclass(frozen=True)
class StackGraspConfig:
    """The stack's settings (conf/task/stack.yaml, key ``grasp``)."""

    pregrasp: float = 0.03  # m above the grasp pose (ManiSkill's solution: 5 cm, slower than 50 steps allow)
    height: float = 0.01  # m of the grasp's TCP above A's centre: the fingertips keep off the padded table
    settle_steps: int = 2  # control periods at rest at the grasp pose before closing
    close_steps: int = 3  # control periods at rest while the fingers close on A
    lift: float = 0.07  # m straight up with A: its bottom above B's top plus clearance, so the carry is straight
    hover: float = 0.025  # m above the place pose where the carry ends and the straight placing starts
    drop: float = 0.002  # m between A's bottom and B's top when the fingers open
    release_steps: int = 2  # control periods at rest with the gripper opening
    # m the held cube keeps off B during the carry (B's planning box is this much larger): under A's
    # weight the drive sags ~2 cm below a fast carry, which set A against B's side
    clearance: float = 0.02
    # The short straight moves (descent, lift, placing; a few cm, limited by acceleration) at the
    # pick's speed (tasks/pick_demo.py) and twice its acceleration; the long moves (approach,
    # carry) at travel_v_max: the +-0.1 rad/step drive follows ~0.8 rad/s, faster it falls behind
    # a reference by up to 0.12 rad and sets A against B's side.
    v_max: float = 1.0  # rad/s
    a_max: float = 20.0  # rad/s^2
    travel_v_max: float = 0.8  # rad/s


def grasp_config(task: Mapping[str, Any]) -> StackGraspConfig:
    """StackGraspConfig from task.grasp (unknown keys are a user error)."""
    return script_settings(StackGraspConfig, task, "grasp")


def demo_params(task: Mapping) -> dict[str, Any]:
    """What the demos depend on in the task config beyond env, robot, control mode and horizon
    (part of the cache key): the grasp's and the placing's settings."""
    return {"grasp": vars(grasp_config(task))}


def demo_name(task: Mapping) -> str:
    """The demo file name's task part: none for the default settings, else ``_g`` and a hash of them."""
    return settings_suffix("_g", vars(grasp_config(task)), vars(StackGraspConfig()))


def _yaw(q_wxyz: np.ndarray) -> float:
    w, _, _, z = q_wxyz  # a yaw-only rotation (the cubes lie flat)
    return 2 * math.atan2(z, w)


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class StackScript:
    """Plans a stack demo for an env just reset (sacr2.planning.recorder runs it)."""

    def __init__(self, cfg: PlannerConfig, task: Mapping[str, Any], robot_base_pos: Sequence[float], *,
                 cube_half_size: float = 0.02) -> None:
        self.grasp = grasp_config(task)
        self.horizon = int(task["max_episode_steps"])
        cfg = replace(cfg, v_max=self.grasp.v_max, a_max=self.grasp.a_max)
        self.half = float(cube_half_size)
        robot = str(task["robot"])
        if robot != "panda":
            raise ValueError(f"task.robot={robot}: the stack demos are planned for ManiSkill's panda")

        def model(width: float, padding: float = PLAN_PADDING):
            return load_robot_model(robot, base_pos=robot_base_pos, urdf_name="panda_v2", table_padding=padding,
                                    locked=dict.fromkeys(FINGERS, width))

        free = model(FINGER_OPEN)
        free.add_box("cubeA", [self.half] * 3)
        free.add_box("cubeB", [self.half] * 3)
        held = model(self.half)
        # added before cube B, so B is checked against the held cube too (RobotModel.add_box)
        held.add_box("held", [self.half] * 3, at_tcp=True, offset=[0.0, 0.0, self.grasp.height])
        held.add_box("cubeB", [self.half] * 3)  # the lift's: A may start within clearance of B
        held.add_box("cubeB_wide", [self.half + self.grasp.clearance] * 3)  # the carry's
        if self.grasp.hover <= self.grasp.clearance:
            raise ValueError(f"task.grasp.hover={self.grasp.hover} must exceed task.grasp.clearance="
                             f"{self.grasp.clearance}: the carry ends above B's padded box")
        self.open_hand = MotionPlanner(free, cfg)
        self.holding = MotionPlanner(held, cfg)
        travel = replace(cfg, v_max=self.grasp.travel_v_max)
        self.travel_open, self.travel_holding = MotionPlanner(free, travel), MotionPlanner(held, travel)
        self._executed_open = MotionPlanner(model(FINGER_OPEN, EXECUTED_PADDING), cfg)
        self._executed_closed = MotionPlanner(model(self.half, EXECUTED_PADDING), cfg)
        self._grasped_at = 0  # reference index where the close starts
        self._released_at = 0  # reference index where the gripper opens again

    def plan(self, base: Any, q: np.ndarray) -> Plan | None:
        """The whole stack from arm configuration q; None if a phase finds no motion."""
        a_p = base.cubeA.pose.p[0].cpu().numpy().astype(np.float64)
        b_p = base.cubeB.pose.p[0].cpu().numpy().astype(np.float64)
        a_yaw = _yaw(base.cubeA.pose.q[0].cpu().numpy().astype(np.float64))
        b_yaw = _yaw(base.cubeB.pose.q[0].cpu().numpy().astype(np.float64))
        for planner in (self.open_hand, self.holding):
            planner.robot.place("cubeB", b_p, _rot_z(b_yaw))
        self.holding.robot.place("cubeB_wide", b_p, _rot_z(b_yaw))
        self.open_hand.robot.place("cubeA", a_p, _rot_z(a_yaw))
        up = np.array([0.0, 0.0, 1.0])
        g = self.grasp
        grasp_p = a_p + g.height * up
        # A's centre one cube height (and the drop) above B's; the TCP grasp.height above that
        place_p = b_p + (2 * self.half + g.drop + g.height) * up

        self.open_hand.robot.enable("cubeA")
        self.open_hand.robot.enable("cubeB")
        # any of A's four side faces serves: the one the arm turns to first
        faces = [top_down_rotation(a_yaw + k * math.pi / 2) for k in range(4)]
        found = self.open_hand.quickest_pose_ik(grasp_p + g.pregrasp * up, faces, q)
        approach = None if found is None else self.travel_open.connect(q, found[0])
        self.open_hand.robot.enable("cubeA", False)
        if approach is None:
            return None
        q_pre, R = found[0], faces[found[1]]
        q_grasp = self.open_hand.pose_ik(grasp_p, R, q_pre)
        descend = None if q_grasp is None else self.open_hand.connect(q_pre, q_grasp, straight_only=True)
        self.open_hand.robot.enable("cubeB", False)
        if descend is None:
            return None
        self.holding.robot.enable("held", False)  # A starts on the table: only the hand is checked
        self.holding.robot.enable("cubeB")
        q_lift = self.holding.pose_ik(grasp_p + g.lift * up, R, q_grasp)
        lift = None if q_lift is None else self.holding.connect(q_grasp, q_lift, straight_only=True)
        if lift is None:
            return None
        self.holding.robot.enable("cubeB", False)
        self.holding.robot.enable("held")
        self.holding.robot.enable("cubeB_wide")
        # A's yaw on B is free (success asks for A on B, not aligned with it): the hand turns as
        # little as the arm's swing from A to B lets it
        yaw = math.atan2(R[1, 1], R[0, 1])
        turns = [top_down_rotation(yaw + d) for d in np.linspace(-math.pi / 4, math.pi / 4, CARRY_YAWS)]
        found = self.holding.quickest_pose_ik(place_p + g.hover * up, turns, q_lift)
        carry = None if found is None else self.travel_holding.connect(q_lift, found[0])
        self.holding.robot.enable("cubeB_wide", False)  # A comes down onto B: the placing touches it
        if carry is None:
            return None
        q_hover, R = found[0], turns[found[1]]
        q_place = self.holding.pose_ik(place_p, R, q_hover)
        place = None if q_place is None else self.holding.connect(q_hover, q_place, straight_only=True)
        if place is None:
            return None
        for phase, cmd in ((approach, OPEN), (descend, OPEN), (lift, CLOSED), (carry, CLOSED), (place, CLOSED)):
            phase.gripper = np.full(len(phase.q), cmd)
        grasped = approach.then(descend).hold(g.settle_steps).hold(g.close_steps, CLOSED)
        placed = grasped.then(lift).then(carry).then(place).hold(g.settle_steps)
        self._grasped_at, self._released_at = grasped.steps, placed.steps
        whole = placed.hold(g.release_steps, OPEN)
        # a reference past the horizon cannot succeed: a plan failure, not an episode run in vain
        return whole if whole.steps < self.horizon else None

    def free(self, q_a: np.ndarray, q_b: np.ndarray, step: int) -> bool:
        """The executed motion from q_a to q_b (control step ``step``) keeps the hand
        EXECUTED_PADDING off the table: open up to the grasp and after the release, closed between."""
        closed = self._grasped_at <= step < self._released_at
        return (self._executed_closed if closed else self._executed_open).segment_free(q_a, q_b)
