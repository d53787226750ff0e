"""The SAC update (one function: pure networks, torch.func gradients, in-graph Adam; eager and
compiled) equals a plain autograd SAC."""
import copy
import math

import pytest
import torch
from torch.nn import functional as F

from sac_reference import critic_ref, random_batch
from sacr2.agent import SACAgent, SACConfig
from sacr2.agent import losses as L
from sacr2.agent.networks import TanhGaussianActor


# -- the fast update is the plain SAC update -------------------------------------------------------
def _sample_ref(actor: TanhGaussianActor, obs, eps):
    """a = tanh(u), u = mu + sigma eps; log pi = log N(u; mu, sigma) - sum log(1 - tanh(u)^2)."""
    mu, log_std = actor(obs)
    u = mu + log_std.exp() * eps
    log_prob = torch.distributions.Normal(mu, log_std.exp()).log_prob(u).sum(-1)
    log_prob = log_prob - (2 * (math.log(2) - u - F.softplus(-2 * u))).sum(-1)
    return torch.tanh(u), log_prob


class PlainSAC:
    """The SAC update of sacr2/agent/sac.py written plainly: module forwards, autograd, toggled
    requires_grad, three torch.optim.Adam (no fused kernel), the noise drawn as the agent does."""

    def __init__(self, agent: SACAgent, cfg: SACConfig) -> None:
        self.cfg = cfg
        self.actor = copy.deepcopy(agent.actor)
        self.critic = copy.deepcopy(agent.critic)
        self.target = copy.deepcopy(agent.critic_target)
        self.log_alpha = torch.nn.Parameter(agent.log_alpha.detach().clone())
        self.target_entropy = agent.target_entropy
        opt = {"foreach": False, "fused": False}
        self.actor_opt = torch.optim.Adam(L.l2_decay_groups(self.actor, cfg.l2), lr=cfg.lr_actor, **opt)
        self.critic_opt = torch.optim.Adam(L.l2_decay_groups(self.critic, cfg.l2), lr=cfg.lr_critic, **opt)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.lr_alpha, **opt)

    def update(self, b):
        cfg = self.cfg
        alpha = self.log_alpha.detach().exp()
        obs, action, w = b["obs"], b["action"], b["weight"]
        n = obs.shape[0]
        ahead = torch.cat([b["next_obs"], b["nstep_obs"]]) if cfg.nstep else b["next_obs"]
        eps = torch.randn(ahead.shape[0] + n, action.shape[1])  # one draw, ahead rows first
        with torch.no_grad():
            a2, lp2 = _sample_ref(self.actor, ahead, eps[: ahead.shape[0]])
            v = critic_ref(self.target, ahead, a2).min(0).values - alpha * lp2
            y1 = b["reward"] + b["discount"] * v[:n]
            yn = b["nstep_return"] + b["nstep_discount"] * v[n:] if cfg.nstep else None
        q = critic_ref(self.critic, obs, action)
        l1 = sum((w * (q[e] - y1) ** 2).mean() for e in range(2))
        loss = l1 + (cfg.nstep_weight * sum((w * (q[e] - yn) ** 2).mean() for e in range(2)) if cfg.nstep else 0)
        self.critic_opt.zero_grad()
        loss.backward()
        self.critic_opt.step()
        with torch.no_grad():
            for t, p in zip(self.target.parameters(), self.critic.parameters()):
                t.mul_(1 - cfg.tau).add_(cfg.tau * p)
        self.critic.requires_grad_(False)
        pi, lp = _sample_ref(self.actor, obs, eps[ahead.shape[0]:])
        per_sample = alpha * lp - critic_ref(self.critic, obs, pi).min(0).values
        actor_loss = (w * per_sample).mean()
        if cfg.bc:
            pi_det = torch.tanh(self.actor(obs)[0])
            demo = b["is_demo"]
            actor_loss = actor_loss + cfg.bc_weight * ((pi_det - action) ** 2).sum(-1)[demo].sum() / demo.sum()
        actor_term = None
        if cfg.actor_term:
            actor_term = torch.autograd.grad(per_sample.sum(), pi, retain_graph=True)[0].pow(2).sum(-1)
        self.actor_opt.zero_grad()
        actor_loss.backward()
        self.actor_opt.step()
        self.critic.requires_grad_(True)
        alpha_loss = -(self.log_alpha * (lp.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad()
        alpha_loss.backward()
        self.alpha_opt.step()
        return {"loss/critic_1step": l1.detach(), "loss/alpha": alpha_loss.detach()}, (q.detach() - y1).abs().mean(0), actor_term


def _batch(n=16, obs_dim=5, act_dim=3, seed=0):
    return random_batch(n, obs_dim, act_dim, seed, demo_pattern=(True, False, False, True))


@pytest.mark.parametrize("compile", [False, True])
@pytest.mark.parametrize("kw", [{}, {"nstep": True}, {"bc": True, "actor_term": True, "l2": 1e-3},
                                {"lr_actor": 1e-3, "lr_alpha": 3e-3, "init_alpha": 0.2}])
def test_update_equals_plain_autograd_sac(kw, compile):
    torch.manual_seed(0)
    cfg = SACConfig(actor_hidden=[32, 32], critic_hidden=[32, 32], compile=compile, **kw)
    agent = SACAgent(5, 3, cfg)
    ref = PlainSAC(agent, cfg)
    batches = [_batch(seed=s) for s in range(3)]
    for i in range(6):
        torch.manual_seed(100 + i)
        got = agent.update(batches[i % 3])
        torch.manual_seed(100 + i)
        want_metrics, want_td, want_term = ref.update(batches[i % 3])
        for key, value in want_metrics.items():
            assert float(got.metrics[key]) == pytest.approx(float(value), rel=1e-4, abs=1e-6), (i, key)
        assert torch.allclose(got.td_error, want_td, rtol=1e-4, atol=1e-5)
        if want_term is not None:
            assert torch.allclose(got.actor_term, want_term, rtol=1e-3, atol=1e-7)
    pairs = [(agent.actor, ref.actor), (agent.critic, ref.critic), (agent.critic_target, ref.target)]
    for fast, plain in pairs:
        for (name, p), q in zip(fast.named_parameters(), plain.parameters()):
            assert torch.allclose(p, q, rtol=1e-4, atol=1e-6), name
    assert agent.log_alpha.item() == pytest.approx(ref.log_alpha.item(), rel=1e-5)
    # the optimisers' own state stays Adam's, so checkpoints of it keep working
    state = agent.critic_opt.state_dict()["state"]
    assert all(float(s["step"]) == 6 for s in state.values())


def test_fast_act_is_the_sample_action():
    torch.manual_seed(0)
    actor = TanhGaussianActor(5, 3, [16, 8])
    obs = torch.randn(4, 5)
    torch.manual_seed(7)
    want = actor.sample(obs)[0]
    torch.manual_seed(7)
    assert torch.allclose(actor.act(obs), want, atol=1e-6)
    assert torch.allclose(actor.act(obs, deterministic=True), actor.deterministic(obs), atol=1e-6)
    assert not actor.act(obs).requires_grad


def test_update_follows_optimizer_state_dict_round_trip():
    """A resumed agent (modules and the three optimisers' state_dicts loaded) continues exactly."""
    torch.manual_seed(0)
    cfg = SACConfig(actor_hidden=[16, 16], critic_hidden=[16, 16], l2=1e-4)
    agent = SACAgent(5, 3, cfg)
    batches = [_batch(seed=s) for s in range(2)]
    for i in range(3):
        agent.update(batches[i % 2])
    saved = copy.deepcopy({"agent": agent.state_dict(), "actor": agent.actor_opt.state_dict(),
                           "critic": agent.critic_opt.state_dict(), "alpha": agent.alpha_opt.state_dict()})
    resumed = SACAgent(5, 3, cfg)
    resumed.load_state_dict(saved["agent"])
    resumed.actor_opt.load_state_dict(saved["actor"])
    resumed.critic_opt.load_state_dict(saved["critic"])
    resumed.alpha_opt.load_state_dict(saved["alpha"])
    for i in range(2):
        torch.manual_seed(i)
        agent.update(batches[i])
        torch.manual_seed(i)
        resumed.update(batches[i])
    for a, b in zip(agent.state_dict().values(), resumed.state_dict().values()):
        assert torch.equal(a, b)
    assert float(resumed.critic_opt.state_dict()["state"][0]["step"]) == 5


@pytest.mark.parametrize("value_floor,value_ceiling", [(False, None), (True, None), (False, 0.5)])
def test_compiled_update_equals_eager_update(value_floor, value_ceiling):
    """SACConfig(compile=True): the whole update as one torch.compile graph, same numbers as eager."""
    kw = {"actor_hidden": [16, 16], "critic_hidden": [16, 16], "nstep": True, "bc": True, "q_filter": True, "actor_term": True, "l2": 1e-3,
          "value_floor": value_floor, "value_ceiling": value_ceiling}
    torch.manual_seed(0)
    eager = SACAgent(5, 3, SACConfig(**kw))
    compiled = SACAgent(5, 3, SACConfig(compile=True, **kw))
    compiled.load_state_dict(eager.state_dict())
    for i in range(3):
        batch = _batch(seed=i)
        torch.manual_seed(i)
        want = eager.update(batch)
        torch.manual_seed(i)
        got = compiled.update(batch)
        assert sorted(got.metrics) == sorted(want.metrics)
        for key in want.metrics:
            assert float(got.metrics[key]) == pytest.approx(float(want.metrics[key]), rel=1e-4, abs=1e-6), key
        assert torch.allclose(got.td_error, want.td_error, atol=1e-5)
        assert torch.allclose(got.actor_term, want.actor_term, rtol=1e-3, atol=1e-8)
    for (name, a), b in zip(eager.state_dict().items(), compiled.state_dict().values()):
        assert torch.allclose(a, b, rtol=1e-5, atol=1e-6), name
    assert all(float(s["step"]) == 3 for s in compiled.critic_opt.state_dict()["state"].values())
