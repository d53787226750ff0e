"""One trainer step that ends an episode, against a hand computation of what it stores: a 3-step
successful episode of the reach task in the real simulator, driven by a policy whose action is a
known constant, with its SACR2 rewards, n-step targets, relabelled count and demo flag, and the
demonstration the same step tops the replay up with."""
import csv
import math

import pytest
import torch
from hydra import compose, initialize_config_dir

from test_cli import ROOT

GAMMA, N, BONUS, HORIZON, R = 0.99, 2, 5.0, 3, 100.0
MU = 0.5  # the policy's pre-tanh mean on every joint: it moves the TCP ~2.5 cm a step


def _cfg(*overrides):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


@pytest.fixture(scope="module")
def demo_path():
    """The smoke runs' planned demos (made once and cached, as the other smoke tests use them)."""
    from sacr2.demos import planned_demo_file

    cfg = _cfg("budget=smoke")
    return planned_demo_file(cfg.demo, cfg.task)[0]


def _tcp_path(cfg, steps: int) -> list[torch.Tensor]:
    """Where the TCP is after 0..steps steps of the constant action from the first episode's reset."""
    from sacr2.envs import make_env
    from sacr2.seeding import derive_seed

    env = make_env(cfg.task)
    base = env.unwrapped
    env.reset(seed=derive_seed(cfg.seed, "episode", 0))  # the collector's seed for episode 0
    action = torch.full((1, base.single_action_space.shape[0]), math.tanh(MU))
    path = [base.agent.tcp.pose.p[0].clone()]
    for _ in range(steps):
        env.step(action)
        path.append(base.agent.tcp.pose.p[0].clone())
    env.close()
    return path


def test_a_step_that_ends_a_three_step_success_stores_its_sacr2_transitions(demo_path, tmp_path):
    from sacr2.train import Trainer

    common = ["algo=sacr2", "demo=file", f"demo.path='{demo_path}'", "demo.count=1", "demo.initial=0",
              "demo.ratio=0.5", "algo.random_steps=0", "algo.pretrain_updates=0", "budget.updates=1",
              "algo.env_steps_per_update=3", "algo.updates_per_round=1", "algo.batch_size=2",
              "algo.nstep.enabled=true", f"algo.nstep.n={N}", f"algo.gamma={GAMMA}",
              f"algo.rewards.horizon={HORIZON}", f"algo.rewards.bonus={BONUS}", "algo.actor_hidden=[8]",
              "algo.critic_hidden=[8]", "algo.compile=false", "logger.rollout_every=0", "logger.progress=false"]
    path = _tcp_path(_cfg(*common), 3)
    # The ball where the TCP is after 3 steps, smaller than the TCP's distance to it at steps 0-2:
    # the episode succeeds at its third step and not before.
    goal = path[3]
    radius = 0.4 * min(float((p - goal).norm()) for p in path[:3])
    assert radius > 5e-3
    box = "[" + ",".join(f"{float(x):.6f}" for x in goal) + "]"
    cfg = _cfg(*common, f"task.target_low={box}", f"task.target_high={box}", f"task.target_radius={radius}",
               f"task.success_reward={R}")
    trainer = Trainer(cfg, tmp_path)
    act_dim = trainer.act_dim
    with torch.no_grad():  # the policy: tanh(MU + sigma eps) whatever the observation, sigma = e^-5
        trainer.agent.actor.head.weight.zero_()
        trainer.agent.actor.head.bias[:act_dim] = MU
        trainer.agent.actor.head.bias[act_dim:] = -20.0
    demo = trainer.demos[0]
    counters = trainer.run()
    assert counters.env_steps == 3 and counters.episodes == 1 and counters.online_updates == 1

    storage = trainer.replay.buffer.storage
    rows = storage.get(torch.arange(len(storage)))
    assert len(storage) == 3 + len(demo)   # the agent's 3 transitions, then the one demo topped up
    agent = {k: v[:3] for k, v in rows.items()}
    # the demo flag
    assert agent["is_demo"].tolist() == [False] * 3 and rows["is_demo"][3:].all()
    assert torch.allclose(agent["action"], torch.full((3, act_dim), math.tanh(MU)), atol=0.05)
    # consecutive observations of one episode
    assert torch.equal(agent["next_obs"][:2], agent["obs"][1:])
    # SACR2 (Algorithm 1): a success of 3 steps with N = 3: the 2 non-final steps get b, the last R
    b, g = BONUS, GAMMA
    assert agent["reward"].tolist() == pytest.approx([b, b, R])
    # 1-step and 2-step targets of a terminal episode, by hand
    assert agent["discount"].tolist() == pytest.approx([g, g, 0.0])
    assert agent["nstep_return"].tolist() == pytest.approx([b + g * b, b + g * R, R])
    assert agent["nstep_discount"].tolist() == pytest.approx([g ** 2, 0.0, 0.0])
    assert torch.equal(agent["nstep_obs"], agent["next_obs"][[1, 2, 2]])
    assert agent["mc_return"].tolist() == pytest.approx([b + g * b + g * g * R, b + g * R, R])
    # the demo: b on all its non-final transitions, its own (sparse) reward on the last
    t = len(demo)
    assert rows["reward"][3:].tolist() == pytest.approx([b] * (t - 1) + [float(demo.reward[-1])])
    assert float(demo.reward[-1]) == R and torch.equal(rows["obs"][3:], demo.obs)
    assert rows["nstep_return"][3].item() == pytest.approx(b + g * b)
    # the episode's row in metrics.csv: 2 rewards relabelled, and the demo transitions so far
    (row,) = list(csv.DictReader(open(tmp_path / "metrics.csv")))
    assert (int(row["success"]), int(row["length"]), int(row["relabelled"])) == (1, 3, 2)
    assert float(row["return"]) == R  # the environment's return: relabelling changes only what is stored
    assert int(row["demo_transitions"]) == t
