"""Motion-planned demos: IK, collision-free paths, recording, ManiSkill format, loading, reset-to-demo.

Real simulator and planner throughout; one env and one small generated demo set are shared.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from sacr2.demos import DemoFileError, load_demos, obtain_demos, reset_to_demo
from sacr2.demos.generate import default_demo_path, generate_demos
from sacr2.envs import make_env
from sacr2.episode import mean_length
from sacr2.planning.planner import MotionPlanner
from sacr2.planning.robot_model import TABLE_CENTER, TABLE_HALF, load_robot_model
from tasks.reach import OBS_TARGET, ROBOT_BASE_POS

ROOT = Path(__file__).resolve().parents[1]
TASK = OmegaConf.load(ROOT / "conf" / "task" / "reach.yaml")
N_DEMOS = 10


def demo_cfg(**over):
    cfg = OmegaConf.load(ROOT / "conf" / "demo" / "planner.yaml")
    cfg.count = N_DEMOS
    for k, v in over.items():
        OmegaConf.update(cfg, k, v)
    return cfg


@pytest.fixture(scope="module")
def env():
    e = make_env(TASK)
    yield e
    e.close()


@pytest.fixture(scope="module")
def robot():
    return load_robot_model(base_pos=ROBOT_BASE_POS)


@pytest.fixture(scope="module")
def planner(robot):
    return MotionPlanner(robot)


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("demos") / "reach10.h5"
    stats = generate_demos(demo_cfg(), TASK, path)
    assert stats.successes == N_DEMOS
    return path


@pytest.fixture(scope="module")
def demos(demo_file, env):
    return load_demos(demo_file, env=env)


def _rest_q(env) -> np.ndarray:
    return np.asarray(env.unwrapped.agent.keyframes["rest"].qpos, dtype=float)


def _targets(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(list(TASK.target_low), list(TASK.target_high), size=(n, 3))


def _json(path: Path) -> dict:
    return json.loads(path.with_suffix(".json").read_text())


# --------------------------------------------------------------------------- model and planner
def test_table_obstacle_matches_the_simulated_table(env) -> None:
    ent = env.unwrapped.table_scene.table._objs[0]
    shape = next(s for c in ent.components if hasattr(c, "collision_shapes") for s in c.collision_shapes)
    # The table entity is turned 90 deg about z: world x/y half sizes swap.
    world_half = np.array([shape.half_size[1], shape.half_size[0], shape.half_size[2]])
    world_center = np.asarray(ent.pose.p) + np.array([0.0, 0.0, shape.local_pose.p[2]])
    assert np.allclose(world_half, TABLE_HALF, atol=1e-4)
    assert np.allclose(world_center, TABLE_CENTER, atol=1e-4)


def test_ik_reaches_sampled_targets_in_the_simulator(env, robot, planner) -> None:
    base = env.unwrapped
    env.reset(seed=0)
    for target in _targets(25, seed=1):
        q = planner.ik(target, _rest_q(env))
        assert q is not None, target
        assert not robot.in_collision(q)
        # Independent check: SAPIEN's forward kinematics of the same joint values.
        base.agent.robot.set_qpos(torch.tensor(q, dtype=torch.float32)[None])
        tcp = base.agent.tcp.pose.p[0].numpy()
        assert np.linalg.norm(tcp - target) < 0.1 * TASK.target_radius


def _dense_free(robot, qs: np.ndarray, step: float = 0.002) -> bool:
    for a, b in zip(qs[:-1], qs[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for s in np.linspace(0.0, 1.0, n + 1):
            if robot.in_collision(a + s * (b - a)):
                return False
    return True


def test_planned_trajectories_are_collision_free_densely(env, robot, planner) -> None:
    for target in _targets(10, seed=2):
        plan = planner.plan(_rest_q(env), target)
        assert plan is not None
        assert np.allclose(plan.q[0], _rest_q(env))
        assert np.linalg.norm(robot.tcp_position(plan.q[-1]) - target) < 0.1 * TASK.target_radius
        assert _dense_free(robot, plan.q)
        # The timed reference respects the velocity limit it was planned with (+ sampling slack).
        assert np.max(np.abs(np.diff(plan.q, axis=0))) <= planner.cfg.v_max * planner.cfg.dt * 1.05


def test_rrtconnect_detours_around_obstacles(robot, planner) -> None:
    # Two free configurations whose straight joint segment crosses the table / the arm itself.
    qa = np.array([0.80381659, -0.72017882, -0.32685165, -2.64734584, -0.54572648, 2.1262303, 0.17656878])
    qb = np.array([-2.30524818, 1.26935888, 1.23934096, -2.62500841, -2.25842999, 0.63608306, -0.52010479])
    assert not robot.in_collision(qa) and not robot.in_collision(qb)
    assert not planner.segment_free(qa, qb)
    found = planner.path(qa, qb)
    assert found is not None and found[1] == "rrtconnect"
    wps = found[0]
    assert np.allclose(wps[0], qa) and np.allclose(wps[-1], qb)
    assert _dense_free(robot, wps)
    q, qd, dense = planner.time_parametrize(wps)
    assert np.allclose(q[-1], qb, atol=1e-6)


def test_ompl_exit_noise_is_muted() -> None:
    # Without the muting, this OMPL use makes nanobind print "leaked instances" at exit.
    code = (
        "from sacr2.planning._quiet import import_ompl\n"
        "ob, og = import_ompl(0)\n"
        "space = ob.RealVectorStateSpace(2)\n"
        "b = ob.RealVectorBounds(2); b.setLow(0.0); b.setHigh(1.0); space.setBounds(b)\n"
        "ss = og.SimpleSetup(space)\n"
        "ss.setStateValidityChecker(lambda s: (s[0] - 0.5) ** 2 + (s[1] - 0.5) ** 2 > 0.04)\n"
        "ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))\n"
        "a, g = space.allocState(), space.allocState()\n"
        "a[0] = a[1] = 0.1; g[0] = g[1] = 0.9\n"
        "ss.setStartAndGoalStates(a, g)\n"
        "print(bool(ss.solve(1.0)) and ss.haveExactSolutionPath())\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True"
    assert out.stderr == "", out.stderr


# --------------------------------------------------------------------------- recording and format
def test_recorded_actions_replay_to_success_without_touching_the_table(demo_file, env) -> None:
    meta = _json(demo_file)
    base = env.unwrapped
    links = base.agent.robot.get_links()
    with h5py.File(demo_file, "r") as h5:
        for ep in meta["episodes"]:
            actions = h5[f"traj_{ep['episode_id']}"]["actions"][()]
            recorded_obs = h5[f"traj_{ep['episode_id']}"]["obs"][()]
            obs, _ = env.reset(seed=ep["reset_kwargs"]["seed"])
            assert np.allclose(obs[0].numpy(), recorded_obs[0], atol=1e-6)
            assert np.all(np.abs(actions) <= 1.0)
            for t, a in enumerate(actions):
                obs, reward, terminated, truncated, info = env.step(torch.as_tensor(a)[None])
                assert bool(terminated[0]) == (t == len(actions) - 1), (ep["episode_id"], t)
                for link in links:
                    force = base.scene.get_pairwise_contact_forces(link, base.table_scene.table)
                    assert float(torch.linalg.norm(force)) == 0.0, link.name
            assert bool(info["success"][0])
            assert float(reward[0]) == TASK.success_reward
            assert np.allclose(obs[0].numpy(), recorded_obs[-1], atol=1e-5)


def test_file_layout_is_maniskills_record_episode_format(demo_file) -> None:
    meta = _json(demo_file)
    assert meta["env_info"]["env_id"] == TASK.id
    assert meta["env_info"]["max_episode_steps"] == TASK.max_episode_steps
    kw = meta["env_info"]["env_kwargs"]
    assert kw["control_mode"] == TASK.control_mode and kw["robot_uids"] == TASK.robot
    assert kw["target_radius"] == TASK.target_radius and kw["target_low"] == list(TASK.target_low)
    assert len(meta["episodes"]) == N_DEMOS
    lengths = []
    with h5py.File(demo_file, "r") as h5:
        assert sorted(h5.keys()) == sorted(f"traj_{i}" for i in range(N_DEMOS))
        for i, ep in enumerate(meta["episodes"]):
            assert ep["episode_id"] == i and ep["control_mode"] == TASK.control_mode and ep["success"]
            assert ep["reset_kwargs"]["seed"] == ep["episode_seed"]
            g = h5[f"traj_{i}"]
            T = ep["elapsed_steps"]
            lengths.append(T)
            assert g["actions"].shape == (T, 7) and g["actions"].dtype == np.float32
            for k in ("terminated", "truncated", "success"):
                assert g[k].shape == (T,) and g[k].dtype == bool
            assert g["terminated"][-1] and g["success"][-1] and not g["success"][:-1].any()
            assert g["env_states"]["actors"]["target"].shape == (T + 1, 13)
            assert g["env_states"]["articulations"]["panda_stick"].shape[0] == T + 1
            assert g["obs"].shape == (T + 1, 24)
    seeds = [ep["episode_seed"] for ep in meta["episodes"]]
    assert len(set(seeds)) == N_DEMOS
    stats = meta["sacr2"]["stats"]
    assert stats["successes"] == N_DEMOS and 0 < stats["planner_success_rate"] <= 1
    assert meta["sacr2"]["mean_length"] == pytest.approx(np.mean(lengths))


def test_maniskill_tools_read_the_file(demo_file, env) -> None:
    from mani_skill.trajectory import utils as trajectory_utils
    from mani_skill.trajectory.dataset import ManiSkillTrajectoryDataset
    from mani_skill.trajectory.replay_trajectory import sanity_check_and_format_seed

    ds = ManiSkillTrajectoryDataset(str(demo_file), success_only=True)
    meta = _json(demo_file)
    assert len(ds) == sum(ep["elapsed_steps"] for ep in meta["episodes"])
    assert ds.env_id == TASK.id
    ep = dict(meta["episodes"][0])
    sanity_check_and_format_seed(ep)  # asserts the reset seed matches the episode seed
    with h5py.File(demo_file, "r") as h5:
        states = trajectory_utils.dict_to_list_of_dicts(h5["traj_0"]["env_states"])
    base = env.unwrapped
    env.reset(seed=ep["reset_kwargs"]["seed"])
    base.set_state_dict({k: {n: torch.as_tensor(v)[None] for n, v in d.items()} for k, d in states[-1].items()})
    assert bool(base.evaluate()["success"][0])


# --------------------------------------------------------------------------- loading
def test_loader_builds_demo_episodes(demos, demo_file, env) -> None:
    meta = _json(demo_file)
    assert len(demos) == N_DEMOS
    for d, ep in zip(demos, meta["episodes"]):
        T = ep["elapsed_steps"]
        assert len(d) == T and d.obs_dim == 24 and d.act_dim == 7
        assert d.is_demo and d.success and d.terminated and not d.truncated
        assert d.seed == ep["episode_seed"]
        expected = torch.zeros(T)
        expected[-1] = TASK.success_reward
        assert torch.equal(d.reward, expected)
        assert torch.equal(d.next_obs[:-1], d.obs[1:])
        assert d.env_states["actors"]["target"].shape == (T + 1, 13)
        obs0, _ = env.reset(seed=d.seed)
        assert torch.allclose(d.obs[0], obs0[0], atol=1e-6)
    assert mean_length(demos) == pytest.approx(meta["sacr2"]["mean_length"])


def test_held_demos_are_the_same_demos_run_on_to_the_time_limit(demos, env, tmp_path) -> None:
    """demo.hold: the same seeds and plans as the default demos, with the arm holding its last
    point past the success; the reach stays solved, so every step from the first success pays R."""
    n, limit, R = 3, int(TASK.max_episode_steps), float(TASK.success_reward)
    path = tmp_path / "held.h5"
    stats = generate_demos(demo_cfg(count=n, hold=True), TASK, path)
    held = load_demos(path, env=env)
    assert len(held) == n and stats.lengths == [len(d) for d in demos[:n]]  # steps to the success
    for h, d in zip(held, demos[:n]):
        S = len(d) - 1  # the default demo ends at its success, after transition S
        assert len(h) == limit and h.first_success == S and h.success and h.success_at_end
        assert h.truncated and not h.terminated  # it ends at its time limit
        assert torch.equal(h.action[: S + 1], d.action) and torch.allclose(h.obs[: S + 1], d.obs, atol=1e-6)
        assert h.reward.tolist() == [0.0] * S + [R] * (limit - S)
    assert mean_length(held) == pytest.approx(mean_length(demos[:n]))  # SACR2's N: to the success
    assert default_demo_path(demo_cfg(hold=True), TASK).stem == default_demo_path(demo_cfg(), TASK).stem + "_hold"


def test_loader_recomputes_obs_and_rewards_when_the_file_has_none(demo_file, demos, env, tmp_path) -> None:
    bare = tmp_path / "bare.h5"
    shutil.copy(demo_file, bare)
    shutil.copy(demo_file.with_suffix(".json"), bare.with_suffix(".json"))
    with h5py.File(bare, "r+") as h5:
        for name in h5:
            del h5[name]["obs"]
            del h5[name]["rewards"]
    again = load_demos(bare, env=env)
    for a, b in zip(again, demos):
        assert torch.allclose(a.obs, b.obs, atol=1e-6) and torch.allclose(a.next_obs, b.next_obs, atol=1e-6)
        assert torch.equal(a.reward, b.reward)


def test_loader_rewards_follow_the_current_task_config(demo_file) -> None:
    task = OmegaConf.merge(TASK, {"success_reward": 7.0})
    eps = load_demos(demo_file, task=task, limit=2)
    assert len(eps) == 2 and all(float(e.reward[-1]) == 7.0 and float(e.reward[:-1].sum()) == 0 for e in eps)


def _copy(demo_file: Path, dst: Path) -> Path:
    shutil.copy(demo_file, dst)
    shutil.copy(demo_file.with_suffix(".json"), dst.with_suffix(".json"))
    return dst


def _assert_refused(path: Path, env, *words: str) -> None:
    with pytest.raises(DemoFileError) as err:
        load_demos(path, env=env)
    msg = str(err.value)
    assert str(path) in msg and "\n" not in msg
    for w in words:
        assert w in msg, msg


def test_loader_refuses_missing_and_corrupt_files(demo_file, env, tmp_path) -> None:
    _assert_refused(tmp_path / "nope.h5", env, "no such file")
    garbage = tmp_path / "garbage.h5"
    garbage.write_bytes(b"this is not hdf5" * 10)
    shutil.copy(demo_file.with_suffix(".json"), garbage.with_suffix(".json"))
    _assert_refused(garbage, env, "HDF5")
    no_json = tmp_path / "nojson.h5"
    shutil.copy(demo_file, no_json)
    _assert_refused(no_json, env, "json")
    bad_json = _copy(demo_file, tmp_path / "badjson.h5")
    bad_json.with_suffix(".json").write_text("{not json")
    _assert_refused(bad_json, env, "JSON")
    no_keys = _copy(demo_file, tmp_path / "nokeys.h5")
    no_keys.with_suffix(".json").write_text(json.dumps({"episodes": []}))
    _assert_refused(no_keys, env, "env_id")
    lacking = _copy(demo_file, tmp_path / "lacking.h5")
    with h5py.File(lacking, "r+") as h5:
        del h5["traj_0"]["env_states"]
    _assert_refused(lacking, env, "env_states")


def test_loader_refuses_another_env_or_other_shapes(demo_file, env, tmp_path) -> None:
    other = _copy(demo_file, tmp_path / "other.h5")
    meta = _json(other)
    meta["env_info"]["env_id"] = "PushCube-v1"
    other.with_suffix(".json").write_text(json.dumps(meta))
    _assert_refused(other, env, "PushCube-v1", TASK.id)

    acts = _copy(demo_file, tmp_path / "acts.h5")
    with h5py.File(acts, "r+") as h5:
        a = h5["traj_0"]["actions"][()]
        del h5["traj_0"]["actions"]
        h5["traj_0"]["actions"] = a[:, :6]
    _assert_refused(acts, env, "actions", "7")

    obs = _copy(demo_file, tmp_path / "obs.h5")
    with h5py.File(obs, "r+") as h5:
        o = h5["traj_0"]["obs"][()]
        del h5["traj_0"]["obs"]
        h5["traj_0"]["obs"] = o[:, :22]
    _assert_refused(obs, env, "obs", "24")

    mode = _copy(demo_file, tmp_path / "mode.h5")
    meta = _json(mode)
    meta["episodes"][0]["control_mode"] = "pd_joint_pos"
    mode.with_suffix(".json").write_text(json.dumps(meta))
    _assert_refused(mode, env, "pd_joint_pos")


# --------------------------------------------------------------------------- reset to a demo
def test_reset_to_demo_puts_the_env_in_the_demo_state(demos, env) -> None:
    base = env.unwrapped
    demo = max(demos, key=len)
    k = len(demo) // 2
    env.reset(seed=12345)  # somewhere else first, with another target
    obs = reset_to_demo(env, demo, k)
    assert torch.allclose(obs[0], demo.obs[k], atol=1e-5)
    target = demo.env_states["actors"]["target"][k, :3]
    assert torch.allclose(base.target.pose.p[0], target, atol=1e-6)
    assert torch.allclose(obs[0, OBS_TARGET], target, atol=1e-6)
    assert torch.allclose(base.agent.robot.get_qpos()[0], demo.obs[k, :7], atol=1e-6)
    assert int(base.elapsed_steps[0]) == 0
    # The rest of the demo from there reaches the ball again.
    for t, a in enumerate(demo.action[k:]):
        _, reward, terminated, truncated, info = env.step(a[None])
    assert bool(info["success"][0]) and bool(terminated[0])


def test_reset_to_demo_rejects_bad_indices(demos, env) -> None:
    with pytest.raises(IndexError):
        reset_to_demo(env, demos[0], len(demos[0]) + 1)


# --------------------------------------------------------------------------- obtain_demos and CLI
def test_obtain_demos_sources(demo_file, env, tmp_path) -> None:
    assert obtain_demos(OmegaConf.load(ROOT / "conf" / "demo" / "none.yaml"), TASK) == []
    file_cfg = OmegaConf.load(ROOT / "conf" / "demo" / "file.yaml")
    file_cfg.path, file_cfg.count = str(demo_file), 3
    assert len(obtain_demos(file_cfg, TASK, env=env)) == 3

    # planner: generated when absent, reused (not regenerated) when present with the same params.
    target = tmp_path / "cache.h5"
    cfg = demo_cfg(count=2, path=str(target), seed=5)
    first = obtain_demos(cfg, TASK, env=env)
    assert len(first) == 2 and target.is_file()
    stamp = target.stat().st_mtime_ns
    second = obtain_demos(cfg, TASK, env=env)
    assert target.stat().st_mtime_ns == stamp
    assert [d.seed for d in second] == [d.seed for d in first]
    # The same explicit path with other parameters is refused, not overwritten.
    with pytest.raises(DemoFileError, match="parameters"):
        obtain_demos(demo_cfg(count=3, path=str(target), seed=5), TASK, env=env)


def test_default_path_is_keyed_by_the_parameters() -> None:
    a = default_demo_path(demo_cfg(count=1000), TASK)
    assert a.parts[:2] == ("outputs", "demos") and a.suffix == ".h5"
    assert "n1000" in a.name and "s0" in a.name and "r0.05" in a.name
    assert default_demo_path(demo_cfg(count=1000, seed=1), TASK) != a
    assert default_demo_path(demo_cfg(count=1000), OmegaConf.merge(TASK, {"target_radius": 0.03})) != a
    assert default_demo_path(demo_cfg(count=1000), OmegaConf.merge(TASK, {"target_high": [0.3, 0.3, 0.6]})) != a


def test_cli_writes_a_file_and_reports_n(tmp_path) -> None:
    path = tmp_path / "cli.h5"
    out = subprocess.run([sys.executable, "-m", "sacr2.demos", "task=reach", "demo.count=3", f"demo.path={path}"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "planner success rate" in out.stdout and "demo length N" in out.stdout
    assert path.is_file() and len(_json(path)["episodes"]) == 3
    assert not any(tmp_path.glob("*.log")) and not (tmp_path / "outputs").exists()


@pytest.mark.parametrize("first", ["run", "cli"])
def test_parallel_runs_share_one_generated_cache(first, tmp_path) -> None:
    """Two runs of a sweep starting together on one cache path, or the CLI with a run started
    beside it: one generates, the other waits and reads the same file (before the lock, two runs
    wrote the same partial file and h5py failed; before the CLI took it, a run beside the CLI
    broke the CLI's file)."""
    script = ("import sys; from omegaconf import OmegaConf; from sacr2.demos import obtain_demos\n"
              f"cfg = OmegaConf.load({str(ROOT / 'conf' / 'demo' / 'planner.yaml')!r}); cfg.count = 4\n"
              "cfg.path = sys.argv[1]\n"
              f"task = OmegaConf.load({str(ROOT / 'conf' / 'task' / 'reach.yaml')!r})\n"
              "print(*[d.seed for d in obtain_demos(cfg, task)])\n")
    target = tmp_path / "shared.h5"
    run = [sys.executable, "-c", script, str(target)]
    cli = [sys.executable, "-m", "sacr2.demos", "task=reach", "demo.count=4", f"demo.path={target}"]
    procs = [subprocess.Popen(cmd, cwd=ROOT, text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
             for cmd in ([run, run] if first == "run" else [cli, run])]
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err[-2000:]
    assert not list(tmp_path.glob("*.partial*"))
    seeds = outs[1][0].split()
    assert len(seeds) == 4
    assert [d.seed for d in load_demos(target)] == [int(s) for s in seeds]
    if first == "run":
        assert outs[0][0].split() == seeds


def test_cli_keeps_a_file_of_other_parameters_unless_forced(tmp_path) -> None:
    """demo.path names a file the user made with other parameters: the CLI once overwrote it."""
    path = tmp_path / "mine.h5"
    cmd = [sys.executable, "-m", "sacr2.demos", "task=reach", f"demo.path={path}"]
    assert subprocess.run([*cmd, "demo.count=2"], capture_output=True, cwd=tmp_path, timeout=120).returncode == 0
    before = path.read_bytes()
    out = subprocess.run([*cmd, "demo.count=3"], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1, out.stderr
    assert "not generated with these task/demo parameters" in out.stderr and str(path) in out.stderr
    assert path.read_bytes() == before
    out = subprocess.run([*cmd, "demo.count=3", "force=true"], capture_output=True, text=True, cwd=tmp_path,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert len(_json(path)["episodes"]) == 3
