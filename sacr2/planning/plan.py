"""A timed joint reference (what the recorder tracks), and the joining of planned phases into one."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class PlanFailure(Exception):
    """A motion planned after the episode started (a demo script's ``next_plan``) found no path."""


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
