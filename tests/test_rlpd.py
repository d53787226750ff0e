"""RLPD's presets: the composed values against ManiSkill's cited configs (typed in here from
examples/baselines/rlpd/configs/base_rlpd_ms3*.yml and rfcl), its update-to-data schedule, and
its symmetric batches."""
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from sacr2.agent import SACAgent
from sacr2.schedule import updates_due
from sacr2.train import agent_config

ROOT = Path(__file__).resolve().parents[1]

# base_rlpd_ms3_sample_efficient.yml (SE) and base_rlpd_ms3.yml (WT), as published
SHARED = {"discount": 0.9, "tau": 0.005, "batch_size": 256, "num_seed_steps": 5000, "grad_updates_per_step": 16,
          "backup_entropy": False, "initial_temperature": 1.0, "actor_lr": 3e-4, "critic_lr": 3e-4,
          "features": [256, 256, 256], "use_layer_norm": True, "num_demos": 1000, "max_episode_steps": 50,
          "control_mode": "pd_joint_delta_pos", "reward_mode": "sparse"}
SE = {**SHARED, "num_envs": 1, "steps_per_env": 1, "num_qs": 10, "num_min_qs": 2}
WT = {**SHARED, "num_envs": 8, "steps_per_env": 4, "num_qs": 2, "num_min_qs": 2}


def _compose(*overrides, hydra: bool = False):
    """``hydra``: with the hydra node (an experiment's sweep), which does not resolve outside a run."""
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=hydra)


@pytest.mark.parametrize("overrides,published", [(["algo=rlpd"], SE), (["variant=rlpd_walltime"], WT)])
def test_presets_carry_the_published_values(overrides, published):
    cfg = _compose("task=pick", *overrides)
    a, p = cfg.algo, published
    assert (a.gamma, a.tau, a.batch_size, a.random_steps) == (p["discount"], p["tau"], p["batch_size"], p["num_seed_steps"])
    assert (a.lr_actor, a.lr_critic, a.init_alpha) == (p["actor_lr"], p["critic_lr"], p["initial_temperature"])
    assert list(a.actor_hidden) == list(a.critic_hidden) == p["features"] and a.layer_norm == p["use_layer_norm"]
    assert (a.critics, a.target_subset) == (p["num_qs"], p["num_min_qs"])
    assert a.entropy_backup == p["backup_entropy"] and a.actor_q == "mean"
    # p["grad_updates_per_step"] updates after each steps_per_env x num_envs env steps
    assert cfg.task.num_envs == p["num_envs"]
    assert (a.env_steps_per_update, a.updates_per_round) == (p["steps_per_env"] * p["num_envs"], p["grad_updates_per_step"])
    assert (cfg.task.max_episode_steps, cfg.task.control_mode, cfg.task.reward_mode) == \
           (p["max_episode_steps"], p["control_mode"], p["reward_mode"])
    assert cfg.task.success_reward == 1.0  # ManiSkill's sparse reward, unscaled
    # symmetric sampling, every demo in the offline buffer from the start, nothing the paper adds
    assert cfg.buffer.kind == "two" and cfg.buffer.demo_fraction == 0.5 and not cfg.buffer.per.enabled
    assert cfg.demo.count == cfg.demo.initial == p["num_demos"] and cfg.demo.ratio == 0.0
    assert a.pretrain_updates == 0 and a.l2 == 0 and not a.nstep.enabled and not a.bc.enabled
    assert a.rewards.scheme == "env" and not a.value_floor
    agent = SACAgent(42, 8, agent_config(a, False))  # PickCube-v1's state and action sizes
    assert agent.target_entropy == -8 / 2  # rfcl sac.py: -action_dim / 2
    assert len(agent.critic.params()) == 4 * 3 + 2 and agent.critic.ensemble == p["num_qs"]


@pytest.mark.parametrize("variant,key,value", [("rlpd_walltime_floor", "value_floor", True),
                                               ("rlpd_walltime_low_alpha", "init_alpha", 0.01)])
def test_walltime_variants_change_the_walltime_config_in_one_value(variant, key, value):
    wt, changed = _compose("variant=rlpd_walltime"), _compose(f"variant={variant}")
    assert changed.algo[key] == value and wt.algo[key] != value
    changed.algo[key] = wt.algo[key]
    assert changed == wt


@pytest.mark.parametrize("experiment,task", [("pick_rlpd", "PickCube-v1"), ("rlpd", "ReachTarget-v1")])
def test_rlpd_experiments_run_the_papers_env_step_budget(experiment, task):
    cfg = _compose(f"+experiment={experiment}", "variant=rlpd_walltime")
    assert cfg.task.id == task
    a = cfg.algo
    env_steps = a.random_steps + cfg.budget.updates * a.env_steps_per_update // a.updates_per_round
    paper = _compose("algo=sacr2")  # the paper's budget: 1000 random steps + 130000 updates x 2
    assert env_steps == paper.algo.random_steps + paper.budget.updates * paper.algo.env_steps_per_update == 261_000
    assert _compose(f"+experiment={experiment}", "variant=rlpd_walltime", "budget=smoke").budget.updates == 300


@pytest.mark.parametrize("k,u,n", [(2, 1, 1), (2, 1, 8), (1, 16, 1), (32, 16, 8), (32, 16, 1), (3, 2, 2)])
def test_updates_due_pays_u_updates_per_k_env_steps(k, u, n):
    steps, due = 0, []
    for _ in range(96):
        due.append(updates_due(steps, n, k, u))
        steps += n
    # by hand, one env step at a time: each k-th env step since the start owes u updates, paid
    # after the collector step it belongs to
    by_hand, env_steps = [], 0
    for _ in range(96):
        owed = 0
        for _ in range(n):
            env_steps += 1
            if env_steps % k == 0:
                owed += u
        by_hand.append(owed)
    assert due == by_hand
    assert sum(due) == u * (96 * n // k)
    if (k, u, n) == (1, 16, 1):
        assert set(due) == {16}  # RLPD sample-efficient: 16 updates after every env step
    if (k, u, n) == (2, 1, 1):
        assert due[:4] == [0, 1, 0, 1]  # the paper: one update per two env steps
    if (k, u, n) == (32, 16, 8):
        assert due[:8] == [0, 0, 0, 16, 0, 0, 0, 16]  # wall-time: 4 steps of 8 envs, then 16 updates


@pytest.mark.parametrize("experiment,where", [("rlpd", "reach"), ("pick_rlpd", "pick")])
def test_rlpd_experiments_run_the_rlpd_learners_that_the_figure_draws(experiment, where):
    """Each variant the experiment sweeps is drawn by exactly one of ``--figure rlpd``'s RLPD members
    on its task, and every RLPD member has a variant: so ``dvc repro`` (params.yaml's experiments)
    draws the committed figure's learners, the temperature's cure among them."""
    from omegaconf import OmegaConf

    from sacr2.config_upgrade import flatten, upgrade_flat
    from sacr2.figures.paper import FIGURES
    from sacr2.figures.runs import matches

    panel = next(p for p in FIGURES["rlpd"].panels if p.title == f"Success, {where}")
    rlpd_members = [m for m in panel.members if m.name.startswith("RLPD")]
    drawn = {}
    for variant in _compose(f"+experiment={experiment}", hydra=True).hydra.sweeper.params.variant.split(","):
        cfg = _compose(f"+experiment={experiment}", f"variant={variant}")
        flat = upgrade_flat(flatten(OmegaConf.to_container(cfg, resolve=True)))
        hits = [m.name for m in rlpd_members if matches(flat, m.match)]
        assert len(hits) == 1, (variant, hits)
        drawn[hits[0]] = variant
    assert set(drawn) == {m.name for m in rlpd_members} and len(rlpd_members) == 3
    assert drawn[f"RLPD (wall-time), alpha from 0.01, {where}"] == "rlpd_walltime_low_alpha"
