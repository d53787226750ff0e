"""Execute planned trajectories in the simulator in the agent's own action space and record them.

Recording goes through ManiSkill's ``RecordEpisode`` wrapper, so the files are exactly ManiSkill's
trajectory format (``.h5`` with ``traj_N`` groups + ``.json``) and ManiSkill's replay tools read them.
"""
from __future__ import annotations

import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import gymnasium as gym
import numpy as np
import torch
from tqdm import tqdm

from sacr2.planning.plan import Plan, PlanFailure


@dataclass
class GenerationStats:
    """What a generation run did; stored in the json under "sacr2" and printed by the CLI."""

    attempts: int = 0
    successes: int = 0
    plan_failures: int = 0  # IK or path planning found nothing
    execution_failures: int = 0  # planned, but the executed episode did not succeed
    lengths: list[int] = field(default_factory=list)  # env steps of each kept demo to its success
    seconds: float = 0.0

    @property
    def planner_success_rate(self) -> float:
        return self.successes / self.attempts if self.attempts else 0.0

    @property
    def mean_length(self) -> float:
        return float(np.mean(self.lengths)) if self.lengths else 0.0

    @property
    def std_length(self) -> float:
        return float(np.std(self.lengths)) if self.lengths else 0.0

    @property
    def demos_per_second(self) -> float:
        return self.successes / self.seconds if self.seconds > 0 else 0.0

    def summary(self) -> dict:
        return {
            "attempts": self.attempts,
            "successes": self.successes,
            "plan_failures": self.plan_failures,
            "execution_failures": self.execution_failures,
            "planner_success_rate": self.planner_success_rate,
            "mean_length": self.mean_length,
            "std_length": self.std_length,
            "min_length": int(min(self.lengths)) if self.lengths else 0,
            "max_length": int(max(self.lengths)) if self.lengths else 0,
            "seconds": self.seconds,
            "demos_per_second": self.demos_per_second,
        }


def delta_action(q_next: np.ndarray, qd_next: np.ndarray, q: np.ndarray, *, delta_max: float,
                 velocity_lead: float) -> np.ndarray:
    """Normalized ``pd_joint_delta_pos`` action that tracks the reference one step ahead.

    The controller sets the joint target to q + a * delta_max and its PD drive then lags: at steady
    velocity v it needs a target offset of (damping / stiffness) * v = velocity_lead * v. So the
    action is the position error to the next reference point plus that lead, clipped to the
    controller's box (ManiSkill's [-1, 1] = +-delta_max rad).
    """
    return np.clip((q_next - q + velocity_lead * qd_next) / delta_max, -1.0, 1.0)


class DemoScript(Protocol):
    """A task's demo planning (tasks/<task>_demo.py): what to do in an episode just reset.

    The recorder knows no task: the script reads the goal off the env and plans it. A script
    whose later motions depend on where the objects ended up (a peg that slid in the grasp) may
    also define ``next_plan(base, q, step) -> Plan | None``: called when the current reference
    ends, with the measured arm configuration; a Plan from q is tracked next, None holds the last
    point to the end, and :class:`~sacr2.planning.plan.PlanFailure` counts the episode as a plan
    failure."""

    def plan(self, base: Any, q: np.ndarray) -> Plan | None: ...

    def free(self, q_a: np.ndarray, q_b: np.ndarray, step: int) -> bool: ...


class DemoRecorder:
    """Runs plan-and-execute episodes on a ``RecordEpisode``-wrapped ManiSkill env."""

    def __init__(self, env: gym.Env, script: DemoScript, *, keep_failures: bool = False, hold: bool = False) -> None:
        from mani_skill.utils.wrappers.record import RecordEpisode

        if not isinstance(env, RecordEpisode):
            raise TypeError("DemoRecorder needs an env wrapped in mani_skill's RecordEpisode")
        self.env = env
        self.base = env.unwrapped
        self.script = script
        self.keep_failures = keep_failures
        self.hold = hold
        controllers = self.base.agent.controller.controllers
        self.arm_joints = controllers["arm"].active_joint_indices.cpu().numpy()
        self.has_gripper = "gripper" in controllers
        arm = controllers["arm"].config
        if not (arm.use_delta and arm.normalize_action):
            raise ValueError(f"demos are recorded for a normalized delta joint controller, got {self.base.control_mode}")
        self.delta_max = float(arm.upper)
        self.velocity_lead = float(arm.damping) / float(arm.stiffness)
        self.max_steps = int(self.env.max_episode_steps)

    def _qpos(self) -> np.ndarray:
        """The arm's joint positions (a gripper's fingers are not planned)."""
        return self.base.agent.robot.get_qpos()[0].cpu().numpy().astype(np.float64)[self.arm_joints]

    def run(self, seed: int) -> tuple[bool, int, Plan | None]:
        """One episode from a seeded reset: plan the task (the script), execute, flush.

        Returns (success, env steps to the success, plan). A successful episode is saved to the
        file (failures only with keep_failures); one whose planning failed takes no step.
        ``hold``: the episode goes on past its success to the time limit, holding the reference's
        last point (as ManiSkill's setting runs every episode, task.end_on_success=false); it
        succeeds if it is still solved at the limit.
        """
        self.env.reset(seed=int(seed))
        q = self._qpos()
        first = plan = self.script.plan(self.base, q)
        if plan is None:
            return False, 0, None
        success, steps, first_success = False, 0, None
        start = 0  # the env step at which the reference tracked now began
        staged = hasattr(self.script, "next_plan")
        for k in range(self.max_steps):
            if staged and k + 1 - start > plan.steps:
                try:
                    following = self.script.next_plan(self.base, q, k)
                except PlanFailure:
                    self.env.flush_trajectory(save=False)
                    return False, steps, None
                if following is None:
                    staged = False
                else:
                    plan, start = following, k
            i = min(k + 1 - start, plan.steps)  # after the reference ends, hold its last point
            a = delta_action(plan.q[i], plan.qd[i], q, delta_max=self.delta_max, velocity_lead=self.velocity_lead)
            if self.has_gripper:
                a = np.append(a, 1.0 if plan.gripper is None else plan.gripper[i])
            _, _, terminated, truncated, info = self.env.step(torch.as_tensor(a, dtype=torch.float32)[None])
            steps = k + 1
            q_prev, q = q, self._qpos()
            # Saturated actions (a reference faster than the drive) leave the planned, checked path:
            # check what was executed, so every kept demo is collision-free as run.
            if not self.script.free(q_prev, q, k):
                break
            solved = bool(info["success"][0])
            if solved and first_success is None:
                first_success = steps
            if bool(truncated[0]) or (bool(terminated[0]) and not self.hold):
                success = solved
                break
        self.env.flush_trajectory(save=success or self.keep_failures)
        return success, steps if first_success is None else first_success, first


def episode_seeds(seed: int, n: int) -> list[int]:
    """n distinct episode seeds drawn from ``seed``, in [1e6, 2**31 - 1). Training's reset seeds
    (``derive_seed``) lie in [0, 2**31) and may meet one only by chance; ``sacr2.evaluate``'s lie above."""
    rng = np.random.default_rng(seed)
    out: list[int] = []
    seen: set[int] = set()
    while len(out) < n:
        s = int(rng.integers(1_000_000, 2**31 - 1))
        if s not in seen:
            seen.add(s)
            out.append(s)
    return out


def record_demos(env: gym.Env, script: DemoScript, count: int, seed: int, *, max_attempts: int | None = None,
                 keep_failures: bool = False, hold: bool = False, progress: bool = False) -> GenerationStats:
    """Record ``count`` successful demos (stops after ``max_attempts`` tries, default 2 * count + 10).

    ``hold``: each demo holds its last pose to the time limit (:meth:`DemoRecorder.run`); the
    lengths recorded are then the steps to each demo's success. ``progress`` shows a tqdm bar, and
    only when stderr is a terminal.
    """
    recorder = DemoRecorder(env, script, keep_failures=keep_failures, hold=hold)
    max_attempts = max_attempts or 2 * count + 10
    stats = GenerationStats()
    start = time.perf_counter()
    bar = tqdm(total=count, desc="demos", unit="demo", disable=not (progress and sys.stderr.isatty()))
    for s in episode_seeds(seed, max_attempts):
        if stats.successes >= count:
            break
        success, steps, plan = recorder.run(s)
        stats.attempts += 1
        if plan is None:
            stats.plan_failures += 1
        elif not success:
            stats.execution_failures += 1
        else:
            stats.successes += 1
            stats.lengths.append(steps)
            bar.update(1)
        bar.set_postfix(success_rate=f"{stats.planner_success_rate:.3f}", refresh=False)
    bar.close()
    stats.seconds = time.perf_counter() - start
    return stats


@contextmanager
def _json_writes_deferred():
    """RecordEpisode rewrites the whole json after every episode: O(n^2), ~25 s for 1000 demos.
    Within this block its module-level dump_json does nothing; close() writes the json once."""
    import importlib

    # (``import a.b.c as m`` trips over mani_skill's own name shadowing; import_module does not)
    record = importlib.import_module("mani_skill.utils.wrappers.record")

    real = record.dump_json
    record.dump_json = lambda *args, **kwargs: None
    try:
        yield
    finally:
        record.dump_json = real


def open_recording(env: gym.Env, path: Path, *, source_desc: str):
    """Wrap env so successful episodes go to path (.h5) and its .json, in ManiSkill's format.

    The json is complete once the wrapper is closed.
    """
    from mani_skill.utils.wrappers.record import RecordEpisode

    class _Recorder(RecordEpisode):
        def flush_trajectory(self, *args, **kwargs):
            with _json_writes_deferred():
                return super().flush_trajectory(*args, **kwargs)

    path = Path(path)
    if path.suffix != ".h5":
        raise ValueError(f"demo path must end in .h5, got {path}")
    path.parent.mkdir(parents=True, exist_ok=True)
    return _Recorder(env, output_dir=str(path.parent), trajectory_name=path.stem, save_video=False,
                         save_on_reset=False, record_reward=True, record_env_state=True,
                         source_type="motionplanning", source_desc=source_desc)
