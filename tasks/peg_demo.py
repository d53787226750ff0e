"""PegInsertionSide-v1's demo script: the peg grasped top-down near its tail, carried in front of
the box's side hole, aligned on where the peg really sits in the hand, and pushed in.

It plans what ManiSkill's own solution plans with mplib
(mani_skill/examples/motionplanning/panda/solutions/peg_insertion_side.py): a grasp from the peg's
box (approach straight down, closing across its width), set back from its centre towards the tail
by max(0.05, half length / 2 + 0.01) so the head sticks out; a reach 5 cm above it; the grasp; the
move to the pre-insert pose, the peg's head 1 cm in front of the hole; up to three refinements of
that pose from the peg's measured pose; the push in. Phases:

1. approach: to ``insert.pregrasp`` m above the grasp pose, fingers open, peg and box obstacles;
2. descend: straight down onto the grasp pose; close (``settle_steps``, then ``close_steps``);
3. lift: ``insert.lift`` m straight up with the peg;
4. carry: to the pre-insert pose (the peg a box at the TCP, checked against table and box walls),
   then ``settle_steps`` at rest;
5. align (:meth:`PegScript.next_plan`, up to ``insert.refine`` times): the peg's pose measured,
   the pre-insert target moved by its error, while it is off by more than ``insert.tolerance``;
6. insert: the aligned target moved on a straight line (MotionPlanner.line) along the hole's axis by the peg's half length,
   the standoff and ``insert.push``; PegInsertionSide-v1's success (the head within
   1.5 cm of the hole's centre, inside its radius) ends the episode on the way.

The peg's and the box's sizes are drawn per episode (the env reconfigures at each reset): the
planning boxes are resized each episode (RobotModel.resize).
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from sacr2.planning.naming import script_settings, settings_suffix
from sacr2.planning.plan import Plan, PlanFailure
from sacr2.planning.planner import MotionPlanner, PlannerConfig
from sacr2.planning.robot_model import load_robot_model
from tasks.pick_demo import CLOSED, EXECUTED_PADDING, FINGER_OPEN, FINGERS, OPEN, top_down_rotation

PLAN_PADDING = 0.005  # m over the table that plans keep: the thinnest peg's centre is 1.5 cm up
PEG_HALF_WIDTH_MAX = 0.025  # m: PegInsertionSideEnv draws the half width in [0.015, 0.025]
WALLS = tuple(f"wall{i}" for i in range(4))


@dataclass(frozen=True)
class InsertConfig:
    """The insertion's settings (conf/task/peg.yaml, key ``insert``)."""

    pregrasp: float = 0.05  # m above the grasp pose: ManiSkill's reach pose (grasp * Pose([0, 0, -0.05]))
    height: float = 0.005  # m of the grasp's TCP above the peg's centre
    settle_steps: int = 2  # control periods at rest before closing and at the end of each move
    close_steps: int = 5  # control periods at rest while the fingers close on the peg
    lift: float = 0.05  # m straight up with the peg before the carry
    standoff: float = 0.01  # m of the head in front of the hole at the pre-insert pose (ManiSkill's 0.01)
    refine: int = 3  # measured re-alignments of the pre-insert pose at most (ManiSkill's 3)
    tolerance: float = 0.001  # m of the peg's measured misalignment that needs no re-alignment
    push: float = 0.01  # m past the goal pose that the insertion aims (success is met on the way)
    v_max: float = 0.8  # rad/s: what the +-0.1 rad/step drive follows (tasks/stack_demo.py)
    a_max: float = 10.0  # rad/s^2
    insert_v_max: float = 0.3  # rad/s for the alignment and the push: the hole leaves 3 mm


def insert_config(task: Mapping[str, Any]) -> InsertConfig:
    """InsertConfig from task.insert (unknown keys are a user error)."""
    return script_settings(InsertConfig, task, "insert")


def demo_params(task: Mapping) -> dict[str, Any]:
    """What the demos depend on in the task config beyond env, robot, control mode and horizon
    (part of the cache key): the insertion's settings."""
    return {"insert": vars(insert_config(task))}


def demo_name(task: Mapping) -> str:
    """The demo file name's task part: none for the default settings, else ``_i`` and a hash of them."""
    return settings_suffix("_i", vars(insert_config(task)), vars(InsertConfig()))


def _pose(actor_pose: Any) -> tuple[np.ndarray, np.ndarray]:
    """(position, rotation matrix) of env 0 of a ManiSkill Pose."""
    T = actor_pose.to_transformation_matrix()[0].cpu().numpy().astype(np.float64)
    return T[:3, 3], T[:3, :3]


def hole_walls(inner: float, outer: float, depth: float, center: Sequence[float]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(half size, centre in the box's frame) of the four walls around the hole, as
    peg_insertion_side.py's _build_box_with_hole builds them (the hole along the box's x)."""
    thickness = (outer - inner) * 0.5
    hc = [c * 0.5 for c in center]
    offset = thickness + inner
    return [(np.array([depth, thickness - hc[0], outer]), np.array([0.0, offset + hc[0], 0.0])),
            (np.array([depth, thickness + hc[0], outer]), np.array([0.0, -offset + hc[0], 0.0])),
            (np.array([depth, outer, thickness - hc[1]]), np.array([0.0, 0.0, offset + hc[1]])),
            (np.array([depth, outer, thickness + hc[1]]), np.array([0.0, 0.0, -offset + hc[1]]))]


class PegScript:
    """Plans a peg-insertion demo for an env just reset, in stages (sacr2.planning.recorder runs it)."""

    def __init__(self, cfg: PlannerConfig, task: Mapping[str, Any], robot_base_pos: Sequence[float]) -> None:
        self.ins = insert_config(task)
        robot = str(task["robot"])
        if robot != "panda_wristcam":
            raise ValueError(f"task.robot={robot}: PegInsertionSide-v1 supports ManiSkill's panda_wristcam only")
        cfg = replace(cfg, v_max=self.ins.v_max, a_max=self.ins.a_max)

        def model(width: float, padding: float = PLAN_PADDING):
            return load_robot_model(robot, base_pos=robot_base_pos, urdf_name="panda_v3", table_padding=padding,
                                    locked=dict.fromkeys(FINGERS, width))

        free = model(FINGER_OPEN)
        free.add_box("peg", [0.01] * 3)
        held = model(PEG_HALF_WIDTH_MAX)  # the widest peg's: a hand at least as wide as the real one
        held.add_box("held", [0.01] * 3, at_tcp=True)
        for m in (free, held):  # added after the held peg, so the walls are checked against it too
            for name in WALLS:
                m.add_box(name, [0.01] * 3)
        self.open_hand = MotionPlanner(free, cfg)
        self.holding = MotionPlanner(held, cfg)
        self.aligning = MotionPlanner(held, replace(cfg, v_max=self.ins.insert_v_max))
        self._executed_open = MotionPlanner(model(FINGER_OPEN, EXECUTED_PADDING), cfg)
        self._executed_closed = MotionPlanner(model(PEG_HALF_WIDTH_MAX, EXECUTED_PADDING), cfg)
        self._grasped_at = 0
        self._stage = 0  # alignments done; refine + 1 once the push is planned
        self._R = np.eye(3)  # the TCP's rotation at the grasp

    # ------------------------------------------------------------------ geometry
    def _scene(self, base: Any) -> None:
        """Resize and place the episode's peg and box walls in both planning models."""
        L, r = (float(v) for v in base.peg_half_sizes[0, :2])
        peg_p, peg_R = _pose(base.peg.pose)
        box_p, box_R = _pose(base.box.pose)
        centre = base.box_hole_offsets.p[0, 1:].cpu().numpy().astype(np.float64)
        # outer radius and depth are the peg's half length (PegInsertionSideEnv._load_scene)
        walls = hole_walls(float(base.box_hole_radii[0]), L, L, centre)
        self.open_hand.robot.resize("peg", [L, r, r])
        self.open_hand.robot.place("peg", peg_p, peg_R)
        for m in (self.open_hand.robot, self.holding.robot):
            for name, (half, at) in zip(WALLS, walls):
                m.resize(name, half)
                m.place(name, box_p + box_R @ at, box_R)
        self._L = L

    def _walls(self, model: Any, on: bool) -> None:
        for name in WALLS:
            model.enable(name, on)

    def _tcp_target(self, base: Any, offset: np.ndarray, R_tp: np.ndarray, along: float) -> tuple[np.ndarray, np.ndarray]:
        """The TCP pose that puts the peg (at ``offset`` from the TCP and ``R_tp`` to it, in the
        TCP's frame) ``along`` m along the hole's axis from the goal pose (head at the hole's centre)."""
        goal_p, goal_R = _pose(base.goal_pose)
        peg_p = goal_p + along * goal_R[:, 0]
        R = goal_R @ R_tp.T
        return peg_p - R @ offset, R

    # ------------------------------------------------------------------ stages
    def plan(self, base: Any, q: np.ndarray) -> Plan | None:
        """Approach, grasp, lift and carry to the pre-insert pose, from arm configuration q."""
        self._scene(base)
        self._stage = 0
        ins, up = self.ins, np.array([0.0, 0.0, 1.0])
        peg_p, peg_R = _pose(base.peg.pose)
        axis = peg_R[:, 0]  # towards the head
        L = self._L
        grasp_p = peg_p - max(0.05, L / 2 + 0.01) * axis + ins.height * up
        yaw = math.atan2(axis[1], axis[0])
        across = [top_down_rotation(yaw + s * math.pi / 2) for s in (1, -1)]  # closing across the peg

        hand = self.open_hand.robot
        hand.enable("peg")
        self._walls(hand, True)
        found = self.open_hand.quickest_pose_ik(grasp_p + ins.pregrasp * up, across, q)
        approach = None if found is None else self.open_hand.connect(q, found[0])
        hand.enable("peg", False)
        if approach is None:
            self._walls(hand, False)
            return None
        q_pre, R = found[0], across[found[1]]
        q_grasp = self.open_hand.pose_ik(grasp_p, R, q_pre)
        descend = None if q_grasp is None else self.open_hand.connect(q_pre, q_grasp, straight_only=True)
        self._walls(hand, False)
        if descend is None:
            return None

        offset, R_tp = R.T @ (peg_p - grasp_p), R.T @ peg_R
        held = self.holding.robot
        held.resize("held", np.abs(R_tp) @ np.array([L, *base.peg_half_sizes[0, 1:].tolist()]), offset=offset)
        held.enable("held", False)  # the peg starts on the table: only the hand is checked
        self._walls(held, True)
        q_lift = self.holding.pose_ik(grasp_p + ins.lift * up, R, q_grasp)
        lift = None if q_lift is None else self.holding.connect(q_grasp, q_lift, straight_only=True)
        held.enable("held")
        carry = None
        if lift is not None:
            p_pre, R_pre = self._tcp_target(base, offset, R_tp, -(L + ins.standoff))
            self._target = (p_pre, R_pre)
            goal_p, goal_R = _pose(base.goal_pose)
            self._wanted = (goal_p - (L + ins.standoff) * goal_R[:, 0], goal_R)  # the peg's pre-insert pose
            q_ready = self.holding.pose_ik(p_pre, R_pre, q_lift)
            carry = None if q_ready is None else self.holding.connect(q_lift, q_ready)
        self._walls(held, False)
        if carry is None:
            return None
        for phase, cmd in ((approach, OPEN), (descend, OPEN), (lift, CLOSED), (carry, CLOSED)):
            phase.gripper = np.full(len(phase.q), cmd)
        grasped = approach.then(descend).hold(ins.settle_steps).hold(ins.close_steps, CLOSED)
        self._grasped_at = grasped.steps
        return grasped.then(lift).then(carry).hold(ins.settle_steps)

    def next_plan(self, base: Any, q: np.ndarray, step: int) -> Plan | None:
        """After the carry: move the pre-insert target by the peg's measured error (up to
        insert.refine times, while it is off by more than insert.tolerance), then the push; None
        once the push is planned (hold to the end).

        As ManiSkill's solution does, the correction is applied to the target, not to the
        measured pose: the drive falls short of a target under the peg's weight by the same
        amount each time, so the target is what must move."""
        ins = self.ins
        if self._stage > ins.refine:
            return None
        push = self._stage >= ins.refine or self._aligned(base)
        p_t, R_t = self._target
        if not push:
            want_p, want_R = self._wanted
            peg_p, peg_R = _pose(base.peg.pose)
            dR = want_R @ peg_R.T
            p_t, R_t = dR @ p_t + want_p - dR @ peg_p, dR @ R_t
            self._target = (p_t, R_t)
            self._stage += 1
        else:
            _, goal_R = _pose(base.goal_pose)
            p_t = p_t + (self._L + ins.standoff + ins.push) * goal_R[:, 0]
            self._stage = ins.refine + 1
        # the peg goes into the hole (3 mm of clearance): the walls are no obstacle for these moves
        move = self.aligning.line(q, p_t, R_t)
        if move is None:
            raise PlanFailure("no straight move to the aligned or inserted pose")
        move.gripper = np.full(len(move.q), CLOSED)
        # measured at rest: a pose taken while the arm still moves overcorrects the next target
        return move if push else move.hold(2 * ins.settle_steps)

    def _aligned(self, base: Any) -> bool:
        """The peg's head and centre lie within insert.tolerance of the hole's axis."""
        goal_p, goal_R = _pose(base.goal_pose)
        peg_p, peg_R = _pose(base.peg.pose)
        head = peg_p + self._L * peg_R[:, 0]
        for point in (peg_p, head):
            off = goal_R.T @ (point - goal_p)
            if np.linalg.norm(off[1:]) > self.ins.tolerance:
                return False
        return True

    def free(self, q_a: np.ndarray, q_b: np.ndarray, step: int) -> bool:
        """The executed motion keeps the hand EXECUTED_PADDING off the table (open up to the
        grasp, closed after)."""
        return (self._executed_open if step < self._grasped_at else self._executed_closed).segment_free(q_a, q_b)
