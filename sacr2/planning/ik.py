"""Damped least-squares IK of the TCP on a RobotModel, from one start configuration: a position
goal (3-D) or a full pose (6-D), with a null-space pull towards a rest configuration so the
solution stays near where the arm is. Restarts and collision checks are the planner's."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sacr2.planning.robot_model import RobotModel

POSE_ROT_TOL = 0.01  # rad of TCP orientation error that counts as solved for a full-pose goal


@dataclass(frozen=True)
class IKSettings:
    """One solve's settings (PlannerConfig's ik_* fields)."""

    tol: float  # m, TCP-to-target distance that counts as solved
    iters: int  # iterations
    damping: float  # lambda (m): keeps steps bounded near singularities
    null_gain: float  # pull towards q_rest in the Jacobian's null space


def solve_position(robot: RobotModel, target: np.ndarray, q: np.ndarray, q_rest: np.ndarray,
                   ik: IKSettings) -> np.ndarray | None:
    """A configuration (within the joint limits, not checked for collisions) with the TCP within
    ik.tol of the world position ``target``, iterated from q; None if it does not converge."""
    lo, hi = robot.q_lower + 1e-4, robot.q_upper - 1e-4
    lam2 = ik.damping ** 2
    eye3 = np.eye(3)
    for _ in range(ik.iters):
        pos, J = robot.tcp_jacobian(q)
        err = target - pos
        dist = float(np.linalg.norm(err))
        if dist < ik.tol:
            return q
        if dist > 0.1:  # long steps leave the linear regime: walk there in 10 cm strides
            err *= 0.1 / dist
        J_pinv = J.T @ np.linalg.solve(J @ J.T + lam2 * eye3, eye3)
        null = np.eye(len(q)) - J_pinv @ J
        q = np.clip(q + J_pinv @ err + ik.null_gain * null @ (q_rest - q), lo, hi)
    pos = robot.tcp_position(q)
    return q if np.linalg.norm(target - pos) < ik.tol else None


def solve_pose(robot: RobotModel, p_goal: np.ndarray, R_goal: np.ndarray, q: np.ndarray, q_rest: np.ndarray,
               ik: IKSettings) -> np.ndarray | None:
    """As :func:`solve_position` for a full world pose (position within ik.tol, rotation within
    POSE_ROT_TOL)."""
    import pinocchio as pin

    lo, hi = robot.q_lower + 1e-4, robot.q_upper - 1e-4
    lam2 = ik.damping ** 2
    eye6 = np.eye(6)
    for _ in range(ik.iters):
        pos, R, J = robot.tcp_pose_jacobian(q)
        # 6-D error in world axes: translation, and the rotation vector log(R_goal R^T)
        err = np.concatenate([p_goal - pos, pin.log3(R_goal @ R.T)])
        if np.linalg.norm(err[:3]) < ik.tol and np.linalg.norm(err[3:]) < POSE_ROT_TOL:
            return q
        step = float(np.linalg.norm(err))
        if step > 0.1:  # stay in the linear regime, as solve_position does
            err *= 0.1 / step
        J_pinv = J.T @ np.linalg.solve(J @ J.T + lam2 * eye6, eye6)
        null = np.eye(len(q)) - J_pinv @ J
        q = np.clip(q + J_pinv @ err + ik.null_gain * null @ (q_rest - q), lo, hi)
    pos, R = robot.tcp_pose(q)
    ok = np.linalg.norm(p_goal - pos) < ik.tol and np.linalg.norm(pin.log3(R_goal @ R.T)) < POSE_ROT_TOL
    return q if ok else None
