"""python -m sacr2.evaluate on a real smoke run: the deterministic policy on seeds disjoint from
training, the Wilson interval, eval.json, a recording Rerun's own CLI accepts, and refusals."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from sacr2.config import ConfigError
from sacr2.evaluate import EVAL_SEED_BASE, main, parse_args, reset_seed, wilson_interval
from sacr2.seeding import derive_seed

ROOT = Path(__file__).resolve().parents[1]
RERUN = Path(sys.executable).with_name("rerun")
STEPS = 20  # episode limit of the fixture's run: an untrained agent's episodes run to it, rendered


def run_module(module: str, *args, timeout: int = 600) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "0"}
    return subprocess.run([sys.executable, "-m", module, *map(str, args)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    # Short episodes and a small camera: every evaluation step is rendered, slow on a CPU renderer.
    out = tmp_path_factory.mktemp("eval") / "run"
    proc = run_module("sacr2", "algo=sac", "budget=smoke", "budget.updates=20", "logger.rollout_every=0",
                      f"task.max_episode_steps={STEPS}", "task.render_size=64", f"hydra.run.dir={out}")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out


@pytest.fixture(scope="module")
def recorded(run_dir) -> tuple[subprocess.CompletedProcess, dict]:
    proc = run_module("sacr2.evaluate", run_dir, "episodes=5")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc, json.loads((run_dir / "eval" / "eval.json").read_text())


def test_eval_json_holds_the_measure_and_its_episodes(recorded):
    proc, ev = recorded
    assert ev["episodes"] == 5 and ev["seed"] == 0 and len(ev["outcomes"]) == 5
    wins = [o for o in ev["outcomes"] if o["success"]]
    assert ev["success_rate"] == len(wins) / 5 == ev["successes"] / 5
    assert (ev["ci_low"], ev["ci_high"]) == pytest.approx(wilson_interval(len(wins), 5))
    assert ev["mean_success_length"] == (sum(o["length"] for o in wins) / len(wins) if wins else None)
    assert all(1 <= o["length"] <= STEPS for o in ev["outcomes"])
    assert [o["reset_seed"] for o in ev["outcomes"]] == [reset_seed(0, i) for i in range(5)]
    assert ev["checkpoint"]["updates"] == 20 and ev["recording"] == "eval.rrd"
    assert f"success rate {ev['success_rate']:.3f} [{ev['ci_low']:.3f}, {ev['ci_high']:.3f}]" in proc.stdout
    assert "mean length of successful episodes" in proc.stdout


def test_recording_has_frames_tcp_path_and_target_and_rerun_verifies_it(run_dir, recorded):
    rrd = run_dir / "eval" / "eval.rrd"
    verify = subprocess.run([RERUN, "rrd", "verify", rrd], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stderr
    printed = subprocess.run([RERUN, "rrd", "print", "-v", rrd], capture_output=True, text=True).stdout
    for entity in ["/rollout/camera", "/rollout/world/tcp_path", "/rollout/world/target", "/rollout/success"]:
        assert f"- {entity} -" in printed, entity
    assert "EncodedImage" in printed
    timelines = subprocess.run([RERUN, "rrd", "print", "-vv", rrd], capture_output=True, text=True).stdout
    assert "eval_episode" in timelines  # tells the episodes apart: all are stamped at the same training time


def test_the_policy_is_deterministic_record_false_writes_no_recording_seed_picks_other_episodes(run_dir, recorded):
    _, first = recorded
    try:
        assert main([str(run_dir), "episodes=5", "record=false"]) == 0
        again = json.loads((run_dir / "eval" / "eval.json").read_text())
        assert again["outcomes"] == first["outcomes"] and again["recording"] is None
        assert not (run_dir / "eval" / "eval.rrd").exists()
        assert main([str(run_dir), "episodes=2", "seed=1", "record=false"]) == 0
        other = json.loads((run_dir / "eval" / "eval.json").read_text())
        assert other["seed"] == 1
        assert [o["reset_seed"] for o in other["outcomes"]] == [reset_seed(1, i) for i in range(2)]
    finally:  # later tests of this module read the recorded evaluation
        (run_dir / "eval" / "eval.json").write_text(json.dumps(first))


def test_values_true_gives_every_step_the_critics_value_of_the_action_taken(run_dir, recorded):
    from sacr2.evaluate import build_agent, load_run
    from sacr2.values import critic_values, slope

    _, first = recorded
    try:
        assert main([str(run_dir), "episodes=2", "record=false", "values=true"]) == 0
        ev = json.loads((run_dir / "eval" / "eval.json").read_text())
    finally:  # later tests of this module read the recorded evaluation
        (run_dir / "eval" / "eval.json").write_text(json.dumps(first))
    # the same episodes as without values: the critic only looks
    assert [{k: v for k, v in o.items() if k != "q"} for o in ev["outcomes"]] == first["outcomes"][:2]
    assert [len(o["q"]) for o in ev["outcomes"]] == [o["length"] for o in ev["outcomes"]]
    # the first step's value, recomputed from the checkpoint at the reset observation and the
    # deterministic action there
    from sacr2.envs import make_env
    state, cfg = load_run(run_dir)
    env = make_env(cfg.task, render=False, num_envs=1)
    agent = build_agent(state, cfg, env, "cpu")
    obs, _ = env.reset(seed=ev["outcomes"][0]["reset_seed"])
    action = agent.act(obs.float(), deterministic=True)
    env.close()
    q0 = critic_values(agent, obs.float().numpy(), action.numpy())[0]
    assert ev["outcomes"][0]["q"][0] == pytest.approx(q0, abs=1e-3)
    wins = [o for o in ev["outcomes"] if o["success"]]
    assert [r["episodes"] for r in ev["values_by_steps_to_go"]][:1] == ([len(wins)] if wins else [])
    assert ev["value_slopes"] == {"1-10": slope(ev["values_by_steps_to_go"], 1, 10),
                                  "10-30": slope(ev["values_by_steps_to_go"], 10, 30)}
    # the checkpoint's temperature, moved by its 20 updates from algo.init_alpha = 1
    assert ev["alpha"] == pytest.approx(float(state["agent"]["log_alpha"].exp()), rel=1e-6)
    assert ev["alpha"] != pytest.approx(float(cfg.algo.init_alpha), rel=1e-4)


def test_a_folder_without_a_checkpoint_is_refused_in_one_line(tmp_path):
    (tmp_path / "not_a_run").mkdir()
    proc = run_module("sacr2.evaluate", tmp_path / "not_a_run", "episodes=5", timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"error: {tmp_path / 'not_a_run'}: no checkpoint there (expected checkpoint.pt); nothing to evaluate"]
    assert not (tmp_path / "not_a_run" / "eval").exists()


def test_policy_stochastic_acts_with_the_noise_and_noise_true_reports_it(run_dir, recorded):
    from sacr2.envs import make_env
    from sacr2.evaluate import build_agent, load_run
    from sacr2.rollout import rollout

    _, first = recorded
    try:
        assert main([str(run_dir), "episodes=2", "record=false", "policy=stochastic", "noise=true"]) == 0
        ev = json.loads((run_dir / "eval" / "eval.json").read_text())
        assert main([str(run_dir), "episodes=2", "record=false", "policy=stochastic"]) == 0
        again = json.loads((run_dir / "eval" / "eval.json").read_text())
    finally:  # later tests of this module read the recorded evaluation
        (run_dir / "eval" / "eval.json").write_text(json.dumps(first))
    assert ev["policy"].startswith("stochastic") and first["policy"].startswith("deterministic")
    assert [o["reset_seed"] for o in ev["outcomes"]] == [o["reset_seed"] for o in first["outcomes"][:2]]
    assert again["outcomes"] == ev["outcomes"]  # the noise is seeded
    noise = ev["noise"]["episodes"]
    assert noise["states"] == sum(o["length"] for o in ev["outcomes"])
    assert len(noise["spread"]) == len(noise["entropy_share"]) == len(noise["mean_abs"])
    assert all(0 < s < 1 for s in noise["spread"])
    assert "demos" not in ev["noise"]  # algo=sac: the replay holds no demo
    # from the same reset, the stochastic action is not the mean action, the deterministic one is
    state, cfg = load_run(run_dir)
    env = make_env(cfg.task, render=False, num_envs=1)
    agent = build_agent(state, cfg, env, "cpu")
    try:
        r_det = rollout(env, agent, reset_seed(0, 0), 2, "cpu", render=False)
        r_sto = rollout(env, agent, reset_seed(0, 0), 2, "cpu", render=False, deterministic=False)
    finally:
        env.close()
    mean0 = agent.act(torch.as_tensor(r_det.obs[:1]), deterministic=True).numpy()[0]
    assert (r_det.obs[0] == r_sto.obs[0]).all() and (r_det.action[0] == mean0).all()
    assert not (r_sto.action[0] == mean0).any()


@pytest.mark.parametrize("argv, message", [
    (["RUN", "episode=5"], "episode is not an option of sacr2.evaluate; the nearest is episodes"),
    (["RUN", "episodes=0"], "episodes=0 is invalid: expected a positive integer"),
    (["RUN", "record=maybe"], "record='maybe' is invalid: expected true or false"),
    (["RUN", "policy=random"], "policy='random' is invalid: expected deterministic or stochastic"),
    (["episodes=5"], "expected one RUN_DIR, got 0"),
])
def test_bad_options_are_refused(argv, message, capsys):
    with pytest.raises(ConfigError, match="^" + message.replace("(", r"\(")):
        parse_args(argv)
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(f"error: {message}")


def test_options_override_the_defaults():
    path, options = parse_args(["seed=3", "RUN", "record=false", "episodes=7"])
    assert (path, options) == (Path("RUN"), {"episodes": 7, "seed": 3, "record": False, "values": False,
                                             "policy": "deterministic", "noise": False, "device": "cpu"})


def test_reset_seeds_are_disjoint_from_training_rollouts_and_demos():
    # Training episodes and rollouts use derive_seed (31 bits), demos seeds below 2**31 - 1.
    seeds = [reset_seed(s, i) for s in range(3) for i in range(1000)]
    assert all(EVAL_SEED_BASE <= x < 2**32 for x in seeds) and len(set(seeds)) == len(seeds)
    assert all(derive_seed(s, stream, i) < EVAL_SEED_BASE for s in range(3) for i in range(100)
               for stream in ("episode", "rollout"))


@pytest.mark.parametrize("k, n, low, high", [
    (0, 10, 0.0, 0.2775),  # Wilson (1927); e.g. Brown, Cai & DasGupta (2001)
    (5, 10, 0.2366, 0.7634),
    (10, 10, 0.7225, 1.0),
    (93, 100, 0.8625, 0.9657),
])
def test_wilson_interval(k, n, low, high):
    assert wilson_interval(k, n) == pytest.approx((low, high), abs=1e-4)


def test_the_report_prints_the_value_profile_and_its_two_slopes():
    from sacr2.evaluate import report
    from sacr2.values import slopes

    # a critic that charges 2 per step, along successes of 10 steps: slope -2 over the last 10,
    # and too few rows (k = 10 only) for the 20 before them
    profile = [{"steps_to_go": k, "mean": 100.0 - 2 * k, "episodes": 4} for k in range(1, 11)]
    summary = {"run_dir": "RUN", "checkpoint": {"updates": 7, "env_steps": 14}, "success_rate": 1.0,
               "ci_low": 0.5, "ci_high": 1.0, "successes": 4, "episodes": 4, "seed": 0,
               "mean_success_length": 10.0, "values_by_steps_to_go": profile, "value_slopes": slopes(profile)}
    lines = report(summary).splitlines()
    assert lines[-2].endswith("k=1 98.0, k=2 96.0, k=3 94.0, k=4 92.0, k=5 90.0, k=6 88.0, k=7 86.0, "
                              "k=8 84.0, k=9 82.0, k=10 80.0")
    assert lines[-1] == "its change per step farther from the success (least squares): k=1-10 -2.00, k=10-30 -"
