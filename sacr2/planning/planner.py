"""Motion planning: IK (pinocchio) -> joint path (straight or OMPL RRTConnect, collision checks
with coal) -> time parametrization (toppra) sampled at the control period, for goals a task's demo
script states (a ball to reach, a grasp pose) in the world frame of its RobotModel.

RLBench, whose demos the paper uses (sec. 5), plans with OMPL the same way: sample a goal
configuration by IK, plan in joint space, then time it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sacr2.planning import _quiet
from sacr2.planning.ik import IKSettings, solve_pose, solve_position
from sacr2.planning.plan import Plan
from sacr2.planning.robot_model import RobotModel
from sacr2.planning.timing import time_parametrize


@dataclass(frozen=True)
class PlannerConfig:
    """Planner settings (conf/demo/planner.yaml, key ``planner``)."""

    ik_tol: float = 1e-3  # m, TCP-to-target distance that counts as solved
    ik_iters: int = 100  # damped least-squares iterations per attempt
    ik_damping: float = 0.01  # lambda of the DLS solve (m); keeps steps bounded near singularities
    ik_restarts: int = 10  # attempts from random configurations after the one from the start pose
    ik_null_gain: float = 0.1  # pull towards the start pose in the Jacobian's null space
    check_resolution: float = 0.01  # rad: largest joint step between two collision checks
    rrt_timeout: float = 1.0  # s for one RRTConnect query
    v_max: float = 0.6  # rad/s; pd_joint_delta_pos saturates (+-0.1 rad per step) near 0.7 rad/s
    a_max: float = 4.0  # rad/s^2
    dt: float = 0.05  # s, control period of the env (20 Hz)
    # m inside the ball's near surface (on the line from the start TCP to the centre) for the IK
    # goal; None: the ball's centre. Success is the TCP entering the ball, so the centre is
    # ball_radius - goal_depth further than a reach needs (conf/demo/planner_fast.yaml).
    goal_depth: float | None = None
    # With goal_depth: aim points tried on the sphere goal_depth inside the ball (the nearest one
    # first, the others on the hemisphere facing the start TCP); the IK goal kept is the one the
    # arm reaches first, the smallest max_i |q_i - q_start,i| (every joint has the same speed limit).
    goal_samples: int = 1
    seed: int = 0


class MotionPlanner:
    """Plans collision-free joint trajectories to put the TCP at a world position."""

    def __init__(self, robot: RobotModel, cfg: PlannerConfig | None = None) -> None:
        self.robot = robot
        self.cfg = cfg or PlannerConfig()
        self.rng = np.random.default_rng(self.cfg.seed)
        self._ik = IKSettings(tol=self.cfg.ik_tol, iters=self.cfg.ik_iters, damping=self.cfg.ik_damping,
                              null_gain=self.cfg.ik_null_gain)
        self._ompl = None  # built on first need: most reach queries are straight lines

    # ------------------------------------------------------------------ IK
    def ik(self, target: np.ndarray, q_start: np.ndarray) -> np.ndarray | None:
        """A collision-free configuration with the TCP within ik_tol of target, or None.

        First from q_start (so the goal stays close to it), then from random configurations.
        """
        for attempt in range(self.cfg.ik_restarts + 1):
            q0 = q_start if attempt == 0 else self.rng.uniform(self.robot.q_lower, self.robot.q_upper)
            q = solve_position(self.robot, np.asarray(target, float), np.array(q0, float), q_start, self._ik)
            if q is not None and not self.robot.in_collision(q):
                return q
        return None

    def pose_ik(self, position: np.ndarray, rotation: np.ndarray, q_seed: np.ndarray,
                q_rest: np.ndarray | None = None) -> np.ndarray | None:
        """A collision-free configuration with the TCP at a full world pose (within ik_tol and
        ik.POSE_ROT_TOL), from q_seed, then from random configurations; None if none is found."""
        q_rest = np.asarray(q_seed if q_rest is None else q_rest, float)
        for attempt in range(self.cfg.ik_restarts + 1):
            q0 = q_seed if attempt == 0 else self.rng.uniform(self.robot.q_lower, self.robot.q_upper)
            q = solve_pose(self.robot, np.asarray(position, float), np.asarray(rotation, float),
                           np.array(q0, float), q_rest, self._ik)
            if q is not None and not self.robot.in_collision(q):
                return q
        return None

    def quickest_pose_ik(self, position: np.ndarray, rotations: "list[np.ndarray]",
                         q_seed: np.ndarray) -> tuple[np.ndarray, int] | None:
        """Of several acceptable TCP rotations at one position (a grasp that any of a box's face
        pairs serves), the IK solution the arm reaches first from q_seed, the smallest
        max_i |q_i - q_seed,i| (every joint has the same speed limit), and its index; None if none
        is reachable."""
        best, best_cost = None, np.inf
        for k, R in enumerate(rotations):
            q = self.pose_ik(position, R, q_seed)
            if q is None:
                continue
            cost = float(np.max(np.abs(q - q_seed)))
            if cost < best_cost:
                best, best_cost = (q, k), cost
        return best

    # ------------------------------------------------------------------ paths
    def segment_free(self, qa: np.ndarray, qb: np.ndarray, resolution: float | None = None) -> bool:
        """Every configuration on the straight joint segment qa-qb (at the resolution) is free."""
        res = resolution or self.cfg.check_resolution
        n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / res))
        for s in np.linspace(0.0, 1.0, n + 1):
            if self.robot.in_collision(qa + s * (qb - qa)):
                return False
        return True

    def path(self, q_start: np.ndarray, q_goal: np.ndarray, *,
             straight_only: bool = False) -> tuple[np.ndarray, str] | None:
        """Waypoints [W, nq] of a collision-free joint path: the straight line if free, else
        RRTConnect (or, with ``straight_only``, None)."""
        if self.robot.in_collision(q_start) or self.robot.in_collision(q_goal):
            return None
        if self.segment_free(q_start, q_goal):
            return np.stack([q_start, q_goal]), "straight"
        if straight_only:
            return None
        waypoints = self._rrt_connect(q_start, q_goal)
        return None if waypoints is None else (waypoints, "rrtconnect")

    def _rrt_connect(self, q_start: np.ndarray, q_goal: np.ndarray) -> np.ndarray | None:
        ob, og, ss, space = self._ompl_setup()
        start, goal = space.allocState(), space.allocState()
        for i in range(self.robot.nq):
            start[i], goal[i] = float(q_start[i]), float(q_goal[i])
        ss.clear()
        ss.setStartAndGoalStates(start, goal)
        solved = ss.solve(self.cfg.rrt_timeout)
        if not solved or not ss.haveExactSolutionPath():
            return None
        ss.simplifySolution()  # one full shortcut pass (a duration would be spent whole)
        path = ss.getSolutionPath()
        wps = np.array([[path.getState(k)[i] for i in range(self.robot.nq)] for k in range(path.getStateCount())])
        # OMPL checks motions at its own resolution: re-check at ours before trusting the path.
        if not all(self.segment_free(a, b) for a, b in zip(wps[:-1], wps[1:])):
            return None
        return wps

    def _ompl_setup(self):
        if self._ompl is None:
            ob, og = _quiet.import_ompl(self.cfg.seed)
            space = ob.RealVectorStateSpace(self.robot.nq)
            bounds = ob.RealVectorBounds(self.robot.nq)
            for i, (lo, hi) in enumerate(zip(self.robot.q_lower, self.robot.q_upper)):
                bounds.setLow(i, float(lo))
                bounds.setHigh(i, float(hi))
            space.setBounds(bounds)
            ss = og.SimpleSetup(space)
            nq, robot = self.robot.nq, self.robot
            ss.setStateValidityChecker(lambda s: not robot.in_collision(np.array([s[i] for i in range(nq)])))
            # Motion-check step as a fraction of the space's extent, matching check_resolution (rad).
            ss.getSpaceInformation().setStateValidityCheckingResolution(
                self.cfg.check_resolution / space.getMaximumExtent())
            ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
            self._ompl = (ob, og, ss, space)
        return self._ompl

    # ------------------------------------------------------------------ timing
    def time_parametrize(self, waypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Time-optimal trajectory along the waypoints within v_max / a_max (and the robot's own
        velocity limits), sampled every dt: (q [T+1, nq], qd [T+1, nq], dense path [M, nq])."""
        v = np.minimum(self.robot.v_max, self.cfg.v_max)
        a = np.full(self.robot.nq, self.cfg.a_max)
        return time_parametrize(waypoints, v, a, self.cfg.dt)

    def aim_point(self, q_start: np.ndarray, target: np.ndarray, radius: float = 0.0) -> np.ndarray:
        """The IK goal for a ball of ``radius`` at ``target``: its centre, or with ``goal_depth`` the
        point ``goal_depth`` inside its surface that is nearest the start TCP."""
        target = np.asarray(target, float)
        if self.cfg.goal_depth is None or radius <= 0.0:
            return target
        if not 0.0 <= self.cfg.goal_depth <= radius:
            raise ValueError(f"demo.planner.goal_depth={self.cfg.goal_depth} is invalid: expected 0 <= goal_depth "
                             f"<= the ball's radius {radius}")
        away = self.robot.tcp_position(np.asarray(q_start, float)) - target
        dist = float(np.linalg.norm(away))
        depth_from_centre = radius - self.cfg.goal_depth
        if dist <= depth_from_centre:  # the TCP starts deeper than the goal already
            return target
        return target + away * (depth_from_centre / dist)

    def goal(self, q_start: np.ndarray, target: np.ndarray, radius: float = 0.0) -> np.ndarray | None:
        """The IK goal configuration: for the aim point, or the quickest of goal_samples aim points."""
        near = self.aim_point(q_start, target, radius)
        if self.cfg.goal_samples <= 1 or self.cfg.goal_depth is None or radius <= 0.0:
            return self.ik(near, q_start)
        target = np.asarray(target, float)
        axis = near - target
        rho = float(np.linalg.norm(axis))
        best, best_cost = None, np.inf
        for k in range(self.cfg.goal_samples):
            if k == 0 or rho == 0.0:
                aim = near
            else:
                d = self.rng.normal(size=3)
                d /= np.linalg.norm(d)
                if d @ axis < 0:
                    d = -d
                aim = target + rho * d
            q = solve_position(self.robot, aim, np.array(q_start, float), q_start, self._ik)
            if q is None or self.robot.in_collision(q):
                continue
            cost = float(np.max(np.abs(q - q_start)))
            if cost < best_cost:
                best, best_cost = q, cost
        return best if best is not None else self.ik(near, q_start)

    def plan(self, q_start: np.ndarray, target: np.ndarray, radius: float = 0.0) -> Plan | None:
        """Plan from q_start to a configuration whose TCP is at the aim point for a ball of
        ``radius`` at ``target`` (its centre unless ``goal_depth`` is set); None if IK or planning fail."""
        q_start = np.asarray(q_start, float)
        q_goal = self.goal(q_start, target, radius)
        if q_goal is None:
            return None
        return self.connect(q_start, q_goal)

    def connect(self, q_start: np.ndarray, q_goal: np.ndarray, *, straight_only: bool = False) -> Plan | None:
        """A timed collision-free trajectory from q_start to q_goal, at rest at both ends; None if
        none is found (``straight_only``: the straight joint segment or nothing)."""
        found = self.path(q_start, q_goal, straight_only=straight_only)
        if found is None:
            return None
        waypoints, method = found
        for _ in range(3):
            q, qd, dense = self.time_parametrize(waypoints)
            # A spline through several waypoints can leave the checked polyline: check what is run.
            if method == "straight" or all(self.segment_free(a, b) for a, b in zip(dense[:-1], dense[1:])):
                return Plan(q=q, qd=qd, waypoints=waypoints, q_goal=q_goal, method=method)
            waypoints = _subdivide(waypoints)
        return None

    def line(self, q_start: np.ndarray, position: np.ndarray, rotation: np.ndarray, *,
             spacing: float = 0.01) -> Plan | None:
        """A timed motion that keeps the TCP on the straight line from where it is at q_start to
        a world pose (IK waypoints every ``spacing`` m, each from the last): a joint-space
        segment bends in the world by millimetres over ten centimetres, more than a tight fit
        leaves. None if a waypoint has no IK solution near the last or a segment collides."""
        q_start = np.asarray(q_start, float)
        p0, _ = self.robot.tcp_pose(q_start)
        target = np.asarray(position, float)
        n = max(1, math.ceil(float(np.linalg.norm(target - p0)) / spacing))
        waypoints, q = [q_start], q_start
        for k in range(1, n + 1):
            q_next = solve_pose(self.robot, p0 + (target - p0) * k / n, np.asarray(rotation, float), q.copy(), q,
                                self._ik)
            if q_next is None or float(np.max(np.abs(q_next - q))) > 0.5 or not self.segment_free(q, q_next):
                return None  # no solution, or a jump to another branch of the arm's IK
            waypoints.append(q_next)
            q = q_next
        path = np.stack(waypoints)
        q_t, qd, dense = self.time_parametrize(path)
        if not all(self.segment_free(a, b) for a, b in zip(dense[:-1], dense[1:])):
            return None
        return Plan(q=q_t, qd=qd, waypoints=path, q_goal=q, method="line")


def _subdivide(waypoints: np.ndarray) -> np.ndarray:
    """Insert the midpoint of every segment, so a spline through them hugs the polyline."""
    mids = (waypoints[:-1] + waypoints[1:]) / 2
    out = np.empty((2 * len(waypoints) - 1, waypoints.shape[1]))
    out[0::2], out[1::2] = waypoints, mids
    return out
