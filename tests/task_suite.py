"""Shared checks of the tasks with planned demos (tests/test_stack_task.py, tests/test_peg_task.py):
ManiSkill's values in the task config, the robot base pose, and planned demos replayed by
ManiSkill's own tool."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir

from sacr2.envs import make_env
from sacr2.task_registry import planned_tasks, task_spec

ROOT = Path(__file__).resolve().parents[1]


def compose_task(name: str, *overrides: str):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=[f"task={name}", "demo=planner", "algo=sac_demo", *overrides])


def planned_demos(tmp_path_factory, name: str, count: int) -> Path:
    """``count`` demos of task ``name`` planned into a fresh file; each a success within the task's
    time limit."""
    from sacr2.demos.generate import generate_demos

    cfg = compose_task(name, f"demo.count={count}")
    path = tmp_path_factory.mktemp(name) / f"{name}.h5"
    stats = generate_demos(cfg.demo, cfg.task, path)
    assert stats.successes == count, stats.summary()
    assert max(stats.lengths) <= cfg.task.max_episode_steps
    return path


def check_registered_values(task, horizon: int, robot: str) -> None:
    """The task config holds ManiSkill's registration, and the env it builds keeps it."""
    from mani_skill.utils.registration import REGISTERED_ENVS

    import mani_skill.envs  # noqa: F401

    assert REGISTERED_ENVS[task.id].max_episode_steps == horizon == task.max_episode_steps
    assert robot in REGISTERED_ENVS[task.id].cls.SUPPORTED_ROBOTS and task.robot == robot
    assert task.control_mode == "pd_joint_delta_pos" and task.reward_mode == "sparse"
    assert task.end_on_success is True
    spec = task_spec(task.id)
    assert spec is not None and task.id in planned_tasks()
    env = make_env(task)
    try:
        env.reset(seed=0)
        base = env.unwrapped
        assert base.control_mode == "pd_joint_delta_pos" and base.reward_mode == "sparse"
        pose = base.agent.robot.pose
        assert torch.allclose(pose.p[0], torch.tensor(spec.robot_base_pos), atol=1e-6)
        assert torch.allclose(pose.q[0].abs(), torch.tensor([1.0, 0.0, 0.0, 0.0]), atol=1e-6)  # unrotated
    finally:
        env.close()


def replayed(path: Path) -> int:
    """How many of the file's demos ManiSkill's replay_trajectory replays to success (CPU sim)."""
    script = ("import tasks; from mani_skill.trajectory.replay_trajectory import main, parse_args; "
              f"main(parse_args(['--traj-path', {str(path)!r}, '--sim-backend', 'cpu']))")
    out = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    tail = (out.stdout + out.stderr).rsplit("Replayed", 1)[-1]
    return int(tail.split("/")[0].split()[-1])


def at_least(fraction: float, n: int) -> int:
    return math.ceil(fraction * n)
