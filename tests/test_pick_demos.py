"""Motion-planned grasp demos for task=pick (tasks/pick_demo.py): the grasp geometry on hand-made
cases, the planning model's boxes, and a generated file replayed by ManiSkill's own tool and in the
simulator (no contact with the table, the cube held from the grasp to the goal)."""
from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir

from sacr2.demos.generate import default_demo_path, generate_demos
from sacr2.envs import make_env
from sacr2.planning.plan import Plan
from sacr2.planning.planner import MotionPlanner
from sacr2.planning.robot_model import load_robot_model
from tasks.pick import ROBOT_BASE_POS
from tasks.pick_demo import FINGERS, grasp_yaw, top_down_rotation

ROOT = Path(__file__).resolve().parents[1]
N_DEMOS = 8
REST = np.array([0.0, np.pi / 8, 0.0, -np.pi * 5 / 8, 0.0, np.pi * 3 / 4, np.pi / 4])  # Panda's rest keyframe


def _cfg(*overrides: str):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=["task=pick", "demo=planner", "algo=sac_demo", *overrides])


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    cfg = _cfg(f"demo.count={N_DEMOS}")
    path = tmp_path_factory.mktemp("pick") / "pick.h5"
    stats = generate_demos(cfg.demo, cfg.task, path)
    assert stats.successes == N_DEMOS and stats.planner_success_rate >= 0.75, stats.summary()
    assert max(stats.lengths) <= cfg.task.max_episode_steps
    return path


def test_top_down_rotation_points_down_and_closes_along_the_yaw():
    # closing along world x: y = (1, 0, 0), z = (0, 0, -1), x = y cross z = (0, 1, 0)
    assert np.allclose(top_down_rotation(0.0), [[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    R = top_down_rotation(0.7)
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R[:, 1], [math.cos(0.7), math.sin(0.7), 0.0]) and np.allclose(R[:, 2], [0, 0, -1])


def test_grasp_yaw_takes_the_cube_face_that_turns_the_wrist_least():
    # cube at 0.1 rad, hand closing along -y (-pi/2): faces at 0.1 + k pi/2; the nearest is 0.1 - pi/2
    got = grasp_yaw(0.1, -math.pi / 2)
    assert math.isclose(math.remainder(got - (0.1 - math.pi / 2), 2 * math.pi), 0.0, abs_tol=1e-12)
    for cube, hand in [(2.9, 0.3), (-1.2, 3.0), (0.0, 0.78)]:
        turn = abs(math.remainder(grasp_yaw(cube, hand) - hand, 2 * math.pi))
        assert turn <= math.pi / 4 + 1e-12
        assert math.isclose(math.remainder(grasp_yaw(cube, hand) - cube, math.pi / 2), 0.0, abs_tol=1e-9)


@pytest.fixture(scope="module")
def hand():
    return load_robot_model("panda", base_pos=ROBOT_BASE_POS, urdf_name="panda_v2", locked=dict.fromkeys(FINGERS, 0.04))


def test_pose_ik_reaches_a_top_down_grasp_pose(hand):
    planner = MotionPlanner(hand)
    target, R = np.array([0.05, -0.04, 0.03]), top_down_rotation(0.4)
    q = planner.pose_ik(target, R, REST)
    assert q is not None and not hand.in_collision(q)
    pos, rot = hand.tcp_pose(q)
    assert np.linalg.norm(pos - target) < 1e-3
    assert np.arccos(np.clip((np.trace(rot.T @ R) - 1) / 2, -1, 1)) < 0.01


def test_boxes_are_checked_only_while_switched_on(hand):
    pos, _ = hand.tcp_pose(REST)
    hand.add_box("probe", [0.02] * 3)
    hand.place("probe", pos + [0.0, 0.0, 0.08])  # inside the hand, 8 cm above the fingertips
    assert not hand.in_collision(REST)
    hand.enable("probe")
    assert hand.in_collision(REST)
    hand.enable("probe", False)
    assert not hand.in_collision(REST)
    held = load_robot_model("panda", base_pos=ROBOT_BASE_POS, urdf_name="panda_v2",
                            locked=dict.fromkeys(FINGERS, 0.02))
    held.add_box("held", [0.02] * 3, at_tcp=True)
    held.enable("held")
    low = MotionPlanner(held).pose_ik(pos * [1, 1, 0] + [0, 0, 0.02], top_down_rotation(-math.pi / 2), REST)
    assert low is None  # a held 4 cm cube centred 2 cm above the (padded) table collides
    assert not held.in_collision(REST)  # 17 cm up it does not


def test_plan_phases_join_with_holds_and_gripper_commands():
    a = Plan(q=np.array([[0.0], [1.0]]), qd=np.array([[0.0], [0.0]]), waypoints=np.array([[0.0], [1.0]]),
             q_goal=np.array([1.0]), method="straight", gripper=np.array([1.0, 1.0]))
    b = Plan(q=np.array([[1.0], [1.5], [2.0]]), qd=np.zeros((3, 1)), waypoints=np.array([[1.0], [2.0]]),
             q_goal=np.array([2.0]), method="rrtconnect", gripper=np.array([-1.0, -1.0, -1.0]))
    joined = a.hold(2).hold(1, -1.0).then(b)
    assert joined.q[:, 0].tolist() == [0.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0]
    assert joined.gripper.tolist() == [1.0, 1.0, 1.0, 1.0, -1.0, -1.0, -1.0]
    assert joined.steps == 6 and joined.method == "straight+rrtconnect"
    with pytest.raises(ValueError, match="start where"):
        b.then(a)


def test_maniskills_replay_tool_replays_the_pick_demos_to_success(demo_file):
    script = ("import tasks; from mani_skill.trajectory.replay_trajectory import main, parse_args; "
              f"main(parse_args(['--traj-path', {str(demo_file)!r}]))")
    out = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    tail = (out.stdout + out.stderr).rsplit("Replayed", 1)[-1]
    saved = int(tail.split("/")[0].split()[-1])
    assert saved >= math.ceil(0.95 * N_DEMOS), tail


def test_pick_demos_never_touch_the_table_and_hold_the_cube_to_the_goal(demo_file):
    env = make_env(_cfg().task)
    base = env.unwrapped
    meta = json.loads(demo_file.with_suffix(".json").read_text())
    with h5py.File(demo_file, "r") as h5:
        for ep in meta["episodes"]:
            env.reset(seed=ep["reset_kwargs"]["seed"])
            z0 = float(base.cube.pose.p[0, 2])
            grasped, heights = [], []
            for a in h5[f"traj_{ep['episode_id']}"]["actions"][()]:
                *_, info = env.step(torch.as_tensor(a)[None])
                for link in base.agent.robot.get_links():
                    force = base.scene.get_pairwise_contact_forces(link, base.table_scene.table)
                    assert float(torch.linalg.norm(force)) == 0.0, (ep["episode_id"], link.name)
                grasped.append(bool(info["is_grasped"][0]))
                heights.append(float(base.cube.pose.p[0, 2]))
            assert bool(info["success"][0])
            first = grasped.index(True)
            assert all(grasped[first:]), ep["episode_id"]  # once grasped, held to the end
            assert all(h <= z0 + 1e-3 for h in heights[:first])  # not lifted before the grasp
            assert max(heights) > z0 + 0.04  # the 5 cm lift (task.grasp.lift) carried the cube
    env.close()


def test_pick_demos_get_their_own_cache_file():
    plain = default_demo_path(_cfg().demo, _cfg().task)
    assert plain.name == "PickCube-v1_panda_T50_n1000_s0.h5"
    other = default_demo_path(_cfg().demo, _cfg("task.grasp.lift=0.08").task)
    assert other != plain and other.name.startswith("PickCube-v1_panda_g")
