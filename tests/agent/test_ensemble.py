"""RLPD's critic options (algo.critics, target_subset, layer_norm, actor_q, entropy_backup), each
against a computation written apart from the update: plain per-member matmuls, torch.nn.LayerNorm,
torch.distributions for the policy's log-probability."""
import copy

import pytest
import torch
from torch.distributions import Normal

from sac_reference import critic_ref, random_batch
from sacr2.agent import SACAgent, SACConfig
from sacr2.agent import losses as L
from sacr2.agent.networks import LAYER_NORM_EPS, EnsembleCritic

OBS, ACT, N = 3, 2, 8


def _policy_ref(actor, obs, eps):
    """a = tanh(mu + sigma eps) and log pi(a|s) through torch.distributions and the tanh Jacobian."""
    mu, log_std = actor(obs)
    u = mu + log_std.exp() * eps
    log_prob = Normal(mu, log_std.exp()).log_prob(u).sum(-1) - torch.log1p(-torch.tanh(u) ** 2 + 1e-12).sum(-1)
    return torch.tanh(u), log_prob


def _update_and_draws(cfg: SACConfig, seed: int = 0):
    """One update; the agent before it; the batch; the update's noise and subset, drawn again."""
    torch.manual_seed(seed)
    agent = SACAgent(OBS, ACT, cfg)
    batch = random_batch(N, OBS, ACT, seed)
    before = copy.deepcopy(agent)
    rng = torch.get_rng_state()
    result = agent.update(batch)
    torch.set_rng_state(rng)
    eps = torch.randn(2 * N, ACT)  # the update's one draw: N rows at s', then N at s
    subset = torch.randperm(cfg.critics)[:cfg.target_subset] if cfg.target_subset else None
    return agent, before, batch, result, eps, subset


@pytest.mark.parametrize("compile", [False, True])
def test_target_is_the_min_over_a_seeded_subset_of_the_ensemble(compile):
    cfg = SACConfig(actor_hidden=[16], critic_hidden=[16, 16], critics=5, target_subset=2, init_alpha=0.3,
                    compile=compile)
    agent, before, b, result, eps, subset = _update_and_draws(cfg)
    assert subset.shape == (2,) and len(set(subset.tolist())) == 2  # without replacement
    with torch.no_grad():
        a2, lp2 = _policy_ref(before.actor, b["next_obs"], eps[:N])
        next_q = critic_ref(before.critic_target, b["next_obs"], a2)  # [5, N]
        y = b["reward"] + b["discount"] * (next_q[subset].min(0).values - 0.3 * lp2)
        q = critic_ref(before.critic, b["obs"], b["action"])
        l1 = sum((b["weight"] * (q[e] - y) ** 2).mean() for e in range(5))
        y_all = b["reward"] + b["discount"] * (next_q.min(0).values - 0.3 * lp2)
    assert not torch.allclose(y, y_all)  # the subset's min is not the ensemble's: the test can tell them apart
    assert float(result.metrics["loss/critic_1step"]) == pytest.approx(float(l1), rel=1e-5)
    assert float(result.metrics["q/target_mean"]) == pytest.approx(float(y.mean()), rel=1e-5, abs=1e-6)
    assert torch.allclose(result.td_error, (q - y).abs().mean(0), atol=1e-5)


def test_nstep_target_is_the_min_over_the_same_subset():
    """With L_n the n-step target y_n = R_n + gamma^m (min over the update's M critics at s_n - alpha log pi),
    the same subset as y_1's, both against plain per-member matmuls."""
    cfg = SACConfig(actor_hidden=[16], critic_hidden=[16, 16], critics=5, target_subset=2, init_alpha=0.3,
                    nstep=True, nstep_weight=0.5)
    torch.manual_seed(1)
    agent = SACAgent(OBS, ACT, cfg)
    b = random_batch(N, OBS, ACT, 1)
    before = copy.deepcopy(agent)
    rng = torch.get_rng_state()
    result = agent.update(b)
    torch.set_rng_state(rng)
    eps = torch.randn(3 * N, ACT)  # N rows at s', N at s_n, then N at s
    subset = torch.randperm(5)[:2]
    with torch.no_grad():
        q = critic_ref(before.critic, b["obs"], b["action"])
        targets = {}
        for name, obs, rows, ret, disc in (("1", b["next_obs"], eps[:N], b["reward"], b["discount"]),
                                           ("n", b["nstep_obs"], eps[N:2 * N], b["nstep_return"], b["nstep_discount"])):
            a2, lp2 = _policy_ref(before.actor, obs, rows)
            next_q = critic_ref(before.critic_target, obs, a2)  # [5, N]
            targets[name] = ret + disc * (next_q[subset].min(0).values - 0.3 * lp2)
            targets[name + "_all"] = ret + disc * (next_q.min(0).values - 0.3 * lp2)
        ln = sum((b["weight"] * (q[e] - targets["n"]) ** 2).mean() for e in range(5))
        ln_all = sum((b["weight"] * (q[e] - targets["n_all"]) ** 2).mean() for e in range(5))
        l1 = sum((b["weight"] * (q[e] - targets["1"]) ** 2).mean() for e in range(5))
    assert abs(float(ln) - float(ln_all)) > 1e-3 * float(ln)  # the subset's y_n is not the ensemble's
    assert float(result.metrics["loss/critic_nstep"]) == pytest.approx(float(ln), rel=1e-5)
    assert float(result.metrics["loss/critic_1step"]) == pytest.approx(float(l1), rel=1e-5)


def test_each_update_draws_its_own_subset_from_the_run_stream():
    cfg = SACConfig(actor_hidden=[8], critic_hidden=[8], critics=10, target_subset=2)
    torch.manual_seed(3)
    agent = SACAgent(OBS, ACT, cfg)
    batch = random_batch(N, OBS, ACT, 0)
    subsets = []
    for _ in range(6):
        rng = torch.get_rng_state()
        agent.update(batch)
        after = torch.get_rng_state()
        torch.set_rng_state(rng)
        torch.randn(2 * N, ACT)
        subsets.append(tuple(torch.randperm(10)[:2].tolist()))
        assert torch.equal(torch.get_rng_state(), after)  # the update drew the noise and the subset, nothing else
    assert len(set(subsets)) > 1


def test_layer_norm_critics_equal_torch_layer_norm_per_member():
    torch.manual_seed(0)
    critic = EnsembleCritic(OBS, ACT, [6, 5], ensemble=3, layer_norm=True)
    with torch.no_grad():  # gains and offsets away from their init, so both are exercised
        for norm in critic.norms:
            norm.weight.uniform_(0.5, 1.5)
            norm.bias.uniform_(-0.5, 0.5)
    obs, act = torch.randn(7, OBS), torch.randn(7, ACT)
    out = critic(obs, act)
    for e in range(3):
        x = torch.cat([obs, act], -1)
        for i, layer in enumerate(critic.layers):
            x = x @ layer.weight[e] + layer.bias[e, 0]
            if i < len(critic.layers) - 1:
                ln = torch.nn.LayerNorm(x.shape[-1], eps=LAYER_NORM_EPS)
                with torch.no_grad():
                    ln.weight.copy_(critic.norms[i].weight[e, 0])
                    ln.bias.copy_(critic.norms[i].bias[e, 0])
                x = torch.relu(ln(x))
        assert torch.allclose(out[e], x.squeeze(-1), atol=1e-5)
    # L2 regularises the layers' weights only, not a LayerNorm's gain (nor any offset)
    decayed, plain = L.l2_decay_groups(critic, 1e-3)
    assert {id(p) for p in decayed["params"]} == {id(layer.weight) for layer in critic.layers}
    assert len(plain["params"]) == len(critic.layers) + 2 * len(critic.norms)


@pytest.mark.parametrize("compile", [False, True])
def test_layer_norm_update_trains_the_norms(compile):
    cfg = SACConfig(actor_hidden=[8], critic_hidden=[8, 8], critics=2, layer_norm=True, compile=compile)
    agent, before, *_ = _update_and_draws(cfg)
    for name, p in agent.critic.named_parameters():
        assert not torch.equal(p, dict(before.critic.named_parameters())[name]), name


@pytest.mark.parametrize("compile", [False, True])
def test_actor_objective_takes_the_mean_over_members(compile):
    cfg = SACConfig(actor_hidden=[16], critic_hidden=[16], critics=3, actor_q="mean", init_alpha=0.5, compile=compile)
    agent, before, b, result, eps, _ = _update_and_draws(cfg)
    with torch.no_grad():
        pi, lp = _policy_ref(before.actor, b["obs"], eps[N:])
        q_all = critic_ref(agent.critic, b["obs"], pi)  # the critic after its own step, as the actor sees it
        want = (b["weight"] * (0.5 * lp - q_all.mean(0))).mean()
        with_min = (b["weight"] * (0.5 * lp - q_all.min(0).values)).mean()
    assert abs(float(want) - float(with_min)) > 1e-3
    assert float(result.metrics["loss/actor"]) == pytest.approx(float(want), rel=1e-4, abs=1e-6)


@pytest.mark.parametrize("compile", [False, True])
def test_without_entropy_backup_the_target_is_reward_plus_discounted_min_q(compile):
    cfg = SACConfig(actor_hidden=[16], critic_hidden=[16], init_alpha=5.0, entropy_backup=False, compile=compile)
    agent, before, b, result, eps, _ = _update_and_draws(cfg)
    with torch.no_grad():
        a2, lp2 = _policy_ref(before.actor, b["next_obs"], eps[:N])
        next_q = critic_ref(before.critic_target, b["next_obs"], a2).min(0).values
        y = b["reward"] + b["discount"] * next_q
        soft = y - b["discount"] * 5.0 * lp2
        q = critic_ref(before.critic, b["obs"], b["action"])
        l1 = sum((b["weight"] * (q[e] - y) ** 2).mean() for e in range(2))
    assert not torch.allclose(y, soft)
    assert float(result.metrics["q/target_mean"]) == pytest.approx(float(y.mean()), rel=1e-5, abs=1e-6)
    assert float(result.metrics["loss/critic_1step"]) == pytest.approx(float(l1), rel=1e-5)


def test_subset_larger_than_the_ensemble_is_refused():
    with pytest.raises(ValueError, match="target_subset=3"):
        SACAgent(OBS, ACT, SACConfig(critics=2, target_subset=3))
