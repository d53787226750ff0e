"""task=pick: ManiSkill's own PickCube-v1 through the project's env factory, with the paper's sparse
+100 success reward, ManiSkill's 50-step horizon, and its cube and goal in the logged rollouts."""
import subprocess

import pytest
import torch
from omegaconf import OmegaConf

from sacr2.envs import make_env, task_env_kwargs
from test_cli import RERUN, ROOT, read_rows, run_cli

PICK = OmegaConf.load(ROOT / "conf" / "task" / "pick.yaml")
REACH = OmegaConf.load(ROOT / "conf" / "task" / "reach.yaml")


def _goal_at_cube(env) -> None:
    """Move the (kinematic, collision-free) goal onto the resting cube: the task is then solved
    on the next step, with the robot at rest in its start pose."""
    base = env.unwrapped
    base.goal_site.set_pose(base.cube.pose)


def test_reward_is_the_papers_plus_100_on_success_and_ends_the_episode():
    env = make_env(PICK)
    try:
        env.reset(seed=0)
        zero = torch.zeros(1, 8)
        zero[:, -1] = 1.0   # gripper open, as it starts
        _, reward, term, trunc, info = env.step(zero)
        assert float(reward[0]) == 0.0 and not bool(term[0]) and not bool(info["success"][0])
        _goal_at_cube(env)
        _, reward, term, trunc, info = env.step(zero)
        assert bool(info["success"][0])
        assert float(reward[0]) == 100.0      # ManiSkill's sparse mode alone would give 1
        assert bool(term[0]) and not bool(trunc[0])
        # the demo loader's fast path reads the same scale off the env
        from sacr2.demos.loader import _sparse_success_reward

        assert _sparse_success_reward(env.unwrapped) == 100.0
    finally:
        env.close()


def test_cpu_vector_workers_get_the_same_reward():
    env = make_env(PICK, num_envs=2)
    try:
        env.reset(seed=[0, 1])
        states = env.get_state_dict()
        # goal onto the cube in sub-env 1 only (the goal site's pose is in the state dict)
        states["actors"]["goal_site"][1, :7] = states["actors"]["cube"][1, :7]
        env.set_state_dict(states)
        act = torch.zeros(2, 8)
        act[:, -1] = 1.0
        _, reward, term, _, info = env.step(act)
        assert reward.tolist() == [0.0, 100.0] and term.tolist() == [False, True]
    finally:
        env.close()


def test_constructor_kwargs_follow_what_the_task_takes():
    assert task_env_kwargs(REACH) == {k: OmegaConf.to_container(REACH)[k] for k in
                                      ("target_radius", "target_low", "target_high", "success_reward", "render_size")}
    assert task_env_kwargs(PICK) == {"success_reward": 100.0,
                                     "human_render_camera_configs": {"width": 256, "height": 256}}
    with pytest.raises(ValueError, match=r"task.target_radius: PickCube-v1 has no such parameter"):
        task_env_kwargs({**OmegaConf.to_container(PICK), "target_radius": 0.05})


def test_scene_points_are_the_tasks_objects():
    from sacr2.task_registry import scene_points

    for cfg, want in [(PICK, {"cube": 0.02, "goal": 0.025}), (REACH, {"target": 0.05})]:
        env = make_env(cfg)
        try:
            env.reset(seed=3)
            points = scene_points(env.unwrapped)
            assert {k: r for k, (_, r) in points.items()} == pytest.approx(want)
            base = env.unwrapped
            where = base.cube.pose.p if "cube" in want else base.target.pose.p
            first = next(iter(points.values()))[0]
            assert torch.equal(first, where)
        finally:
            env.close()


def test_each_task_states_the_robot_base_pose_its_env_uses():
    # The planner plans in the world frame from this pose: it must be where the simulator puts the robot.
    from sacr2.task_registry import planned_tasks, task_spec

    for cfg in (REACH, PICK):
        spec = task_spec(cfg.id)
        assert spec is not None and spec.env_id in planned_tasks()
        env = make_env(cfg)
        try:
            env.reset(seed=0)
            pose = env.unwrapped.agent.robot.pose
            assert torch.allclose(pose.p[0], torch.tensor(spec.robot_base_pos), atol=1e-6), cfg.id
            assert torch.allclose(pose.q[0].abs(), torch.tensor([1.0, 0.0, 0.0, 0.0]), atol=1e-6), cfg.id  # unrotated
        finally:
            env.close()


def test_planner_demos_for_a_task_without_a_demo_script_are_refused_in_one_line(tmp_path):
    proc = run_cli("task=pick", "task.id=PushCube-v1", "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert lines[-1].startswith("error: demo.source=planner: the motion planner plans demos for "
                                "ReachTarget-v1, PickCube-v1, StackCube-v1, PegInsertionSide-v1, not task.id=PushCube-v1")
    assert "Traceback" not in proc.stderr


def test_sac_trains_on_pick_and_records_cube_and_goal(tmp_path):
    run = tmp_path / "run"
    proc = run_cli("task=pick", "demo=none", "algo=sac", "budget=smoke", "budget.updates=100",
                   "logger.rollout_every=4", f"hydra.run.dir={run}", cwd=ROOT, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = read_rows(run / "metrics.csv")
    lengths = [int(r["length"]) for r in rows]
    assert rows and all(1 <= n <= 50 for n in lengths)          # ManiSkill's 50-step horizon
    assert all(float(r["return"]) == (100.0 if r["success"] == "1" else 0.0) for r in rows)
    rrd = run / "run.rrd"
    assert subprocess.run([RERUN, "rrd", "verify", rrd], capture_output=True).returncode == 0
    printed = subprocess.run([RERUN, "rrd", "print", "-v", rrd], capture_output=True, text=True).stdout
    for entity in ["/rollout/camera", "/rollout/world/tcp_path", "/rollout/world/cube", "/rollout/world/goal"]:
        assert f"- {entity} -" in printed, entity
