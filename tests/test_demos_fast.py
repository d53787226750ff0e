"""demo=planner_fast: demos timed like the agent (aim just inside the ball, quickest IK goal, a
reference the drive cannot outrun), against the default planner on the same episode seeds."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from sacr2.demos.generate import default_demo_path, generate_demos
from sacr2.envs import make_env
from sacr2.planning.planner import MotionPlanner, PlannerConfig
from sacr2.planning.robot_model import load_robot_model
from tasks.reach import ROBOT_BASE_POS

ROOT = Path(__file__).resolve().parents[1]
TASK = OmegaConf.load(ROOT / "conf" / "task" / "reach.yaml")
N_DEMOS = 12


def _demo(name: str, **over):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("config", overrides=[f"demo={name}", "algo=sac_demo"]).demo
    cfg.count = N_DEMOS
    for k, v in over.items():
        OmegaConf.update(cfg, k, v)
    return cfg


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    out = {}
    for name in ("planner", "planner_fast"):
        path = tmp_path_factory.mktemp(name) / f"{name}.h5"
        assert generate_demos(_demo(name), TASK, path).successes == N_DEMOS
        out[name] = path
    return out


def _lengths(path: Path) -> dict[int, int]:
    meta = json.loads(path.with_suffix(".json").read_text())
    return {ep["episode_seed"]: ep["elapsed_steps"] for ep in meta["episodes"]}


def test_fast_demos_are_shorter_on_the_same_targets(files):
    slow, fast = _lengths(files["planner"]), _lengths(files["planner_fast"])
    assert set(slow) == set(fast)  # the same episode seeds, so the same targets
    assert all(fast[s] <= slow[s] for s in slow), (slow, fast)
    assert np.mean(list(fast.values())) <= np.mean(list(slow.values())) - 2


def test_maniskills_replay_tool_replays_every_fast_demo_to_success(files):
    script = ("import tasks; from mani_skill.trajectory.replay_trajectory import main, parse_args; "
              f"main(parse_args(['--traj-path', {str(files['planner_fast'])!r}]))")
    out = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert f"{N_DEMOS}/{N_DEMOS}=100.00% demos saved" in out.stdout + out.stderr


def test_fast_demos_never_touch_the_table(files):
    env = make_env(TASK)
    base = env.unwrapped
    meta = json.loads(files["planner_fast"].with_suffix(".json").read_text())
    with h5py.File(files["planner_fast"], "r") as h5:
        for ep in meta["episodes"]:
            env.reset(seed=ep["reset_kwargs"]["seed"])
            for a in h5[f"traj_{ep['episode_id']}"]["actions"][()]:
                *_, info = env.step(torch.as_tensor(a)[None])
                for link in base.agent.robot.get_links():
                    force = base.scene.get_pairwise_contact_forces(link, base.table_scene.table)
                    assert float(torch.linalg.norm(force)) == 0.0, (ep["episode_id"], link.name)
            assert bool(info["success"][0])
    env.close()


@pytest.fixture(scope="module")
def robot():
    return load_robot_model(base_pos=ROBOT_BASE_POS)


def test_aim_point_lies_goal_depth_inside_the_near_surface(robot):
    q0 = np.zeros(robot.nq)
    tcp = robot.tcp_position(q0)
    centre = tcp + np.array([0.3, 0.0, 0.4])  # 0.5 m away: the near surface point is 0.45 m from the TCP
    aim = MotionPlanner(robot, PlannerConfig(goal_depth=0.02)).aim_point(q0, centre, 0.05)
    assert np.allclose(aim, centre - 0.03 * np.array([0.6, 0.0, 0.8]))
    assert np.allclose(MotionPlanner(robot).aim_point(q0, centre, 0.05), centre)  # default: the centre
    inside = tcp + np.array([0.01, 0.0, 0.0])  # the TCP starts deeper than the goal: aim at the centre
    assert np.allclose(MotionPlanner(robot, PlannerConfig(goal_depth=0.02)).aim_point(q0, inside, 0.05), inside)
    with pytest.raises(ValueError, match="goal_depth"):
        MotionPlanner(robot, PlannerConfig(goal_depth=0.06)).aim_point(q0, centre, 0.05)


def test_sampled_goal_is_never_slower_than_the_nearest_point(robot):
    env = make_env(TASK)
    q0 = np.asarray(env.unwrapped.agent.keyframes["rest"].qpos, dtype=float)
    env.close()
    rng = np.random.default_rng(3)
    one = MotionPlanner(robot, PlannerConfig(goal_depth=0.03))
    many = MotionPlanner(robot, PlannerConfig(goal_depth=0.03, goal_samples=16))
    gains = []
    for target in rng.uniform(list(TASK.target_low), list(TASK.target_high), size=(8, 3)):
        qa, qb = one.goal(q0, target, 0.05), many.goal(q0, target, 0.05)
        ca, cb = np.max(np.abs(qa - q0)), np.max(np.abs(qb - q0))
        assert cb <= ca + 1e-12
        assert np.linalg.norm(robot.tcp_position(qb) - target) <= 0.05  # still inside the ball
        gains.append(ca - cb)
    assert max(gains) > 0.01  # and somewhere strictly quicker


def test_other_planner_settings_get_their_own_cache_file():
    plain, fast = default_demo_path(_demo("planner"), TASK), default_demo_path(_demo("planner_fast"), TASK)
    assert plain.name.endswith("_n12_s0.h5")  # the default set keeps its name (dvc.yaml's out)
    assert fast != plain and fast.name.startswith(plain.stem + "_p")
    assert default_demo_path(_demo("planner", **{"planner.v_max": 0.7}), TASK) not in (plain, fast)
