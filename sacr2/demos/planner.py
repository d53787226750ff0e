"""Motion planning for the reach demos: IK (pinocchio) -> joint path (straight or OMPL RRTConnect,
collision checks with coal) -> time parametrization (toppra) sampled at the control period.

RLBench, whose demos the paper uses (sec. 5), plans with OMPL the same way: sample a goal
configuration by IK, plan in joint space, then time it.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from sacr2.demos import _quiet
from sacr2.demos.robot_model import RobotModel

POSE_ROT_TOL = 0.01  # rad of TCP orientation error that counts as solved for a full-pose goal (pose_ik)

# toppra reports every parametrization at INFO; under an INFO root logger (Hydra's) that is noise.
logging.getLogger("toppra").setLevel(logging.WARNING)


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


@dataclass
class Plan:
    """A timed joint trajectory from the start configuration to an IK solution of the target."""

    q: np.ndarray  # [T+1, nq] reference configurations at t = k * dt, q[0] = start
    qd: np.ndarray  # [T+1, nq] reference velocities
    waypoints: np.ndarray  # [W, nq] the geometric path that was timed (dense-checked)
    q_goal: np.ndarray  # [nq]
    method: str  # "straight" or "rrtconnect" (phases joined by Plan.then: theirs, joined by "+")
    # [T+1] normalized gripper action sent while tracking towards q[i] (+1 open, -1 closed);
    # None for a robot without a gripper
    gripper: np.ndarray | None = None

    def then(self, other: "Plan") -> "Plan":
        """This plan followed by ``other``, which starts where this one ends."""
        if not np.allclose(other.q[0], self.q[-1], atol=1e-9):
            raise ValueError("the next phase must start where this plan ends")
        return Plan(q=np.concatenate([self.q, other.q[1:]]), qd=np.concatenate([self.qd, other.qd[1:]]),
                    waypoints=np.concatenate([self.waypoints, other.waypoints[1:]]), q_goal=other.q_goal,
                    method=f"{self.method}+{other.method}",
                    gripper=None if self.gripper is None and other.gripper is None else
                    np.concatenate([self._commands(), other._commands()[1:]]))

    def hold(self, periods: int, gripper: float | None = None) -> "Plan":
        """This plan, then ``periods`` control periods at rest at its last point, with the gripper
        command ``gripper`` (default: the last one)."""
        g = self._commands()
        still = np.repeat(self.q[-1:], periods, axis=0)
        return Plan(q=np.concatenate([self.q, still]), qd=np.concatenate([self.qd, np.zeros_like(still)]),
                    waypoints=self.waypoints, q_goal=self.q_goal, method=self.method,
                    gripper=None if self.gripper is None and gripper is None else
                    np.concatenate([g, np.full(periods, g[-1] if gripper is None else gripper)]))

    def _commands(self) -> np.ndarray:
        """The gripper commands, open (+1, what the recorder sends for a plan without any) if None."""
        return np.ones(len(self.q)) if self.gripper is None else self.gripper

    @property
    def steps(self) -> int:
        """Number of control periods the reference takes."""
        return len(self.q) - 1


class MotionPlanner:
    """Plans collision-free joint trajectories to put the TCP at a world position."""

    def __init__(self, robot: RobotModel, cfg: PlannerConfig | None = None) -> None:
        self.robot = robot
        self.cfg = cfg or PlannerConfig()
        self.rng = np.random.default_rng(self.cfg.seed)
        self._ompl = None  # built on first need: most reach queries are straight lines

    # ------------------------------------------------------------------ IK
    def ik(self, target: np.ndarray, q_start: np.ndarray) -> np.ndarray | None:
        """A collision-free configuration with the TCP within ik_tol of target, or None.

        First from q_start (so the goal stays close to it), then from random configurations.
        """
        for attempt in range(self.cfg.ik_restarts + 1):
            q0 = q_start if attempt == 0 else self.rng.uniform(self.robot.q_lower, self.robot.q_upper)
            q = self._dls(np.asarray(target, float), np.array(q0, float), q_start)
            if q is not None and not self.robot.in_collision(q):
                return q
        return None

    def _dls(self, target: np.ndarray, q: np.ndarray, q_rest: np.ndarray) -> np.ndarray | None:
        lo, hi = self.robot.q_lower + 1e-4, self.robot.q_upper - 1e-4
        lam2 = self.cfg.ik_damping ** 2
        eye3 = np.eye(3)
        for _ in range(self.cfg.ik_iters):
            pos, J = self.robot.tcp_jacobian(q)
            err = target - pos
            dist = float(np.linalg.norm(err))
            if dist < self.cfg.ik_tol:
                return q
            if dist > 0.1:  # long steps leave the linear regime: walk there in 10 cm strides
                err *= 0.1 / dist
            J_pinv = J.T @ np.linalg.solve(J @ J.T + lam2 * eye3, eye3)
            null = np.eye(len(q)) - J_pinv @ J
            q = np.clip(q + J_pinv @ err + self.cfg.ik_null_gain * null @ (q_rest - q), lo, hi)
        pos = self.robot.tcp_position(q)
        return q if np.linalg.norm(target - pos) < self.cfg.ik_tol else None

    def pose_ik(self, position: np.ndarray, rotation: np.ndarray, q_seed: np.ndarray,
                q_rest: np.ndarray | None = None) -> np.ndarray | None:
        """A collision-free configuration with the TCP at a full world pose (within ik_tol and
        POSE_ROT_TOL), from q_seed, then from random configurations; None if none is found."""
        q_rest = np.asarray(q_seed if q_rest is None else q_rest, float)
        for attempt in range(self.cfg.ik_restarts + 1):
            q0 = q_seed if attempt == 0 else self.rng.uniform(self.robot.q_lower, self.robot.q_upper)
            q = self._dls_pose(np.asarray(position, float), np.asarray(rotation, float), np.array(q0, float), q_rest)
            if q is not None and not self.robot.in_collision(q):
                return q
        return None

    def _dls_pose(self, p_goal: np.ndarray, R_goal: np.ndarray, q: np.ndarray, q_rest: np.ndarray) -> np.ndarray | None:
        import pinocchio as pin

        lo, hi = self.robot.q_lower + 1e-4, self.robot.q_upper - 1e-4
        lam2 = self.cfg.ik_damping ** 2
        eye6 = np.eye(6)
        for _ in range(self.cfg.ik_iters):
            pos, R, J = self.robot.tcp_pose_jacobian(q)
            # 6-D error in world axes: translation, and the rotation vector log(R_goal R^T)
            err = np.concatenate([p_goal - pos, pin.log3(R_goal @ R.T)])
            if np.linalg.norm(err[:3]) < self.cfg.ik_tol and np.linalg.norm(err[3:]) < POSE_ROT_TOL:
                return q
            step = float(np.linalg.norm(err))
            if step > 0.1:  # stay in the linear regime, as _dls does
                err *= 0.1 / step
            J_pinv = J.T @ np.linalg.solve(J @ J.T + lam2 * eye6, eye6)
            null = np.eye(len(q)) - J_pinv @ J
            q = np.clip(q + J_pinv @ err + self.cfg.ik_null_gain * null @ (q_rest - q), lo, hi)
        pos, R = self.robot.tcp_pose(q)
        ok = np.linalg.norm(p_goal - pos) < self.cfg.ik_tol and np.linalg.norm(pin.log3(R_goal @ R.T)) < POSE_ROT_TOL
        return q if ok else None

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
        """Time-optimal trajectory along the waypoints within v_max / a_max, sampled every dt.

        Returns (q [T+1, nq], qd [T+1, nq], dense geometric path [M, nq] the trajectory follows).
        """
        import toppra as ta
        import toppra.algorithm as algo
        import toppra.constraint as constraint

        seg = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        s /= s[-1]
        geo = ta.SplineInterpolator(s, waypoints)
        v = np.minimum(self.robot.v_max, self.cfg.v_max)
        a = np.full(self.robot.nq, self.cfg.a_max)
        # Grid density: enough points for the path's length, few enough to keep toppra ~ms.
        n_grid = int(np.clip(20 * s.size + 40 * np.max(np.abs(waypoints[-1] - waypoints[0])), 30, 200))
        instance = algo.TOPPRA(
            [constraint.JointVelocityConstraint(np.stack([-v, v], 1)),
             constraint.JointAccelerationConstraint(np.stack([-a, a], 1))],
            geo, gridpoints=np.linspace(0.0, 1.0, n_grid), parametrizer="ParametrizeConstAccel")
        traj = instance.compute_trajectory(0.0, 0.0)
        if traj is None:
            raise RuntimeError("toppra found no feasible time parametrization")
        steps = max(1, math.ceil(traj.duration / self.cfg.dt))
        t = np.minimum(np.arange(steps + 1) * self.cfg.dt, traj.duration)
        q, qd = traj(t), traj(t, 1)
        q[-1], qd[-1] = waypoints[-1], 0.0
        dense = geo(np.linspace(0.0, 1.0, max(2, 10 * n_grid)))
        return q, qd, dense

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
            q = self._dls(aim, np.array(q_start, float), q_start)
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


def _subdivide(waypoints: np.ndarray) -> np.ndarray:
    """Insert the midpoint of every segment, so a spline through them hugs the polyline."""
    mids = (waypoints[:-1] + waypoints[1:]) / 2
    out = np.empty((2 * len(waypoints) - 1, waypoints.shape[1]))
    out[0::2], out[1::2] = waypoints, mids
    return out
