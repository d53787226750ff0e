"""Time-optimal timing of a joint path (toppra) within velocity and acceleration limits, sampled
at the control period: the reference the recorder tracks step by step."""
from __future__ import annotations

import logging
import math

import numpy as np

# toppra reports every parametrization at INFO; under an INFO root logger (Hydra's) that is noise.
logging.getLogger("toppra").setLevel(logging.WARNING)


def time_parametrize(waypoints: np.ndarray, v_max: np.ndarray, a_max: np.ndarray,
                     dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-optimal trajectory along the waypoints [W, nq] within per-joint |qd| <= v_max and
    |qdd| <= a_max, sampled every dt, at rest at both ends.

    Returns (q [T+1, nq], qd [T+1, nq], dense geometric path [M, nq] the trajectory follows).
    """
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    seg = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s /= s[-1]
    geo = ta.SplineInterpolator(s, waypoints)
    # Grid density: enough points for the path's length, few enough to keep toppra ~ms.
    n_grid = int(np.clip(20 * s.size + 40 * np.max(np.abs(waypoints[-1] - waypoints[0])), 30, 200))
    instance = algo.TOPPRA(
        [constraint.JointVelocityConstraint(np.stack([-v_max, v_max], 1)),
         constraint.JointAccelerationConstraint(np.stack([-a_max, a_max], 1))],
        geo, gridpoints=np.linspace(0.0, 1.0, n_grid), parametrizer="ParametrizeConstAccel")
    traj = instance.compute_trajectory(0.0, 0.0)
    if traj is None:
        raise RuntimeError("toppra found no feasible time parametrization")
    steps = max(1, math.ceil(traj.duration / dt))
    t = np.minimum(np.arange(steps + 1) * dt, traj.duration)
    q, qd = traj(t), traj(t, 1)
    q[-1], qd[-1] = waypoints[-1], 0.0
    dense = geo(np.linspace(0.0, 1.0, max(2, 10 * n_grid)))
    return q, qd, dense
