"""One SAC update against an independent re-computation of its targets and losses."""
import copy
import math

import pytest
import torch

from sac_reference import critic_ref, random_batch
from sacr2.agent import SACAgent, SACConfig


def _batch(n=8, obs_dim=3, act_dim=2, seed=0):
    return random_batch(n, obs_dim, act_dim, seed)


@pytest.mark.parametrize("nstep", [False, True])
@pytest.mark.parametrize("floor,ceiling", [(False, None), (True, None), (False, 0.5)])
def test_critic_losses_match_reference(nstep, floor, ceiling):
    torch.manual_seed(0)
    agent = SACAgent(3, 2, SACConfig(actor_hidden=[16, 16], critic_hidden=[16, 16], nstep=nstep, init_alpha=0.3, value_floor=floor,
                                     value_ceiling=ceiling))
    batch = _batch()
    before = copy.deepcopy(agent)
    rng = torch.get_rng_state()
    result = agent.update(batch)

    # The update's first random draw is the next-action sample; replay it on the saved copy.
    torch.set_rng_state(rng)
    ahead = torch.cat([batch["next_obs"], batch["nstep_obs"]]) if nstep else batch["next_obs"]
    with torch.no_grad():
        a2, logp2 = before.actor.sample(ahead)
        v = critic_ref(before.critic_target, ahead, a2).min(0).values - 0.3 * logp2
        n = batch["obs"].shape[0]
        y1 = batch["reward"] + batch["discount"] * v[:n]
        yn = batch["nstep_return"] + batch["nstep_discount"] * v[n:] if nstep else None
        if floor:  # y <- max(y, G): where a return was observed and exceeds the bootstrapped target
            g = batch["mc_return"]
            assert ((g > y1) & torch.isfinite(g)).any() and ((g < y1) & torch.isfinite(g)).any()
            y1 = torch.where(g > y1, g, y1)
            yn = torch.where(g > yn, g, yn) if nstep else yn
        if ceiling is not None:  # y <- min(y, c): the batch has targets on both sides of c
            assert (y1 > ceiling).any() and (y1 < ceiling).any()
            capped = float((y1 > ceiling).sum()) / n
            y1 = torch.where(y1 > ceiling, torch.full_like(y1, ceiling), y1)
            yn = torch.where(yn > ceiling, torch.full_like(yn, ceiling), yn) if nstep else yn
        q = critic_ref(before.critic, batch["obs"], batch["action"])
        l1 = sum((batch["weight"] * (q[e] - y1) ** 2).mean() for e in range(2))
    assert float(result.metrics["loss/critic_1step"]) == pytest.approx(float(l1), rel=1e-5)
    assert torch.allclose(result.td_error, (q - y1).abs().mean(0), atol=1e-5)
    if ceiling is not None:  # the share of 1-step targets the cap lowered
        assert 0 < capped < 1 and float(result.metrics["q/target_capped"]) == pytest.approx(capped)
    else:
        assert "q/target_capped" not in result.metrics
    if nstep:
        ln = sum((batch["weight"] * (q[e] - yn) ** 2).mean() for e in range(2))
        assert float(result.metrics["loss/critic_nstep"]) == pytest.approx(float(ln), rel=1e-5)
    else:
        assert "loss/critic_nstep" not in result.metrics


def test_polyak_target_update_and_parameters_move():
    torch.manual_seed(0)
    agent = SACAgent(3, 2, SACConfig(actor_hidden=[8], critic_hidden=[8], tau=0.1))
    t0 = [p.detach().clone() for p in agent.critic_target.parameters()]
    agent.update(_batch())
    for t_old, t_new, p in zip(t0, agent.critic_target.parameters(), agent.critic.parameters()):
        # phi' <- 0.9 phi'_old + 0.1 phi_new
        assert torch.allclose(t_new, 0.9 * t_old + 0.1 * p.detach(), atol=1e-6)


def test_bc_loss_and_actor_term_reported():
    torch.manual_seed(0)
    agent = SACAgent(3, 2, SACConfig(actor_hidden=[8], critic_hidden=[8], bc=True, actor_term=True))
    batch = _batch()
    with torch.no_grad():
        pi = agent.actor.deterministic(batch["obs"])
    demo = batch["is_demo"]
    expected = ((pi[demo] - batch["action"][demo]) ** 2).sum(-1).mean()
    result = agent.update(batch)
    assert float(result.metrics["loss/bc"]) == pytest.approx(float(expected), rel=1e-5)
    assert result.actor_term.shape == (8,) and (result.actor_term >= 0).all() and result.actor_term.sum() > 0


def test_temperature_falls_by_its_learning_rate_per_update_while_entropy_is_above_target():
    """Why RLPD's wall-time config stalls on a reward of 1 (docs/learners.md, "Why RLPD starts late"):
    while the policy's entropy is above its target, dJ(alpha)/dlog alpha = -(H - H_target) keeps one
    sign, and Adam's step on a gradient of one sign is about its learning rate. So alpha falls as
    alpha_0 e^(-lr n): from 1.0 at RLPD's 3e-4, to 0.02 in ln(50) / 3e-4 = 13,000 updates. Started
    at 0.1, where a J(alpha) on alpha itself would move alpha by lr a step, to 0.04 in 200 steps."""
    torch.manual_seed(0)
    lr, alpha_0, n = 3e-4, 0.1, 200
    agent = SACAgent(3, 2, SACConfig(actor_hidden=[16, 16], critic_hidden=[16, 16], init_alpha=alpha_0, lr_alpha=lr,
                                     target_entropy_per_dim=-0.5, entropy_backup=False, actor_q="mean"))
    for i in range(n):
        result = agent.update(_batch(n=16, seed=i))
        assert float(result.metrics["policy/entropy"]) > agent.target_entropy   # the premise, every update
    # the gradient's size varies from update to update, so Adam's steps are lr within a few percent
    assert agent.log_alpha.item() - math.log(alpha_0) == pytest.approx(-lr * n, rel=0.02)


@pytest.mark.parametrize("q_filter", [True, False])
def test_q_filter_clones_only_the_demo_actions_the_critic_prefers(q_filter):
    """Eq. 8's 1[Q(s, a) > Q(s, pi(s))], on critics made to read Q(s, a) = a_0 and a policy whose mean
    action is 0: a demo action with a_0 > 0 is cloned, one with a_0 < 0 is not."""
    torch.manual_seed(0)
    agent = SACAgent(3, 2, SACConfig(actor_hidden=[4], critic_hidden=[4, 4], bc=True, q_filter=q_filter,
                                     lr_critic=0.0))  # the critic the actor's step sees is this one
    with torch.no_grad():
        first, second, out = agent.critic.layers
        for layer in (first, second, out):
            layer.weight.zero_()
            layer.bias.zero_()
        first.weight[:, 3, 0] = 1.0      # h1_0 = a_0 + 2 (input: 3 obs, then the action): > 0, so ReLU passes it
        first.bias[:, 0, 0] = 2.0
        second.weight[:, 0, 0] = 1.0     # h2_0 = h1_0
        out.weight[:, 0, 0] = 1.0        # Q = h2_0 - 2 = a_0, in every critic
        out.bias[:, 0, 0] = -2.0
        agent.actor.head.weight.zero_()
        agent.actor.head.bias.zero_()    # pi(s) = tanh(0) = 0: Q(s, pi(s)) = 0
    batch = _batch(n=6)
    demo_actions = torch.tensor([[0.5, 0.1], [-0.5, 0.3], [0.8, -0.6], [-0.2, 0.9]])
    batch["action"] = torch.cat([demo_actions, torch.tensor([[0.9, 0.9], [-0.9, -0.9]])])
    batch["is_demo"] = torch.tensor([True, True, True, True, False, False])
    with torch.no_grad():
        assert torch.allclose(critic_ref(agent.critic, batch["obs"], batch["action"]), batch["action"][:, 0].expand(2, 6))
    result = agent.update(batch)
    # by hand: ||0 - a||^2 of the demo actions, over the 4 demo samples of the batch
    preferred = 0.5 ** 2 + 0.1 ** 2 + 0.8 ** 2 + 0.6 ** 2     # a_0 = 0.5 and 0.8: Q above the policy's
    others = 0.5 ** 2 + 0.3 ** 2 + 0.2 ** 2 + 0.9 ** 2        # a_0 = -0.5 and -0.2: Q below it
    expected = preferred / 4 if q_filter else (preferred + others) / 4
    assert float(result.metrics["loss/bc"]) == pytest.approx(expected, rel=1e-5)


@pytest.mark.parametrize("compile", [False, True])
def test_nstep_demos_only_ignores_the_agents_nstep_targets(compile):
    """algo.nstep.demos_only: L_n weighs the demo samples only. The agent's rows' n-step returns
    then cannot move the critic (an update with them set to 1000 leaves it bit for bit as with the
    originals), while the demo rows' still do; the reported L_n is eq. 4 over the demo rows, with
    zero for the rest, computed here from the saved critic and the replayed noise."""
    cfg = dict(actor_hidden=[8], critic_hidden=[8, 8], nstep=True, nstep_demos_only=True, init_alpha=0.3,
               compile=compile)
    torch.manual_seed(0)
    start = SACAgent(3, 2, SACConfig(**cfg))
    batch = _batch()
    demo = batch["is_demo"]

    def critic_after(b, **change):
        agent = copy.deepcopy(start)
        agent.cfg = SACConfig(**(cfg | change))
        torch.manual_seed(1)
        result = agent.update(b)
        return [p.detach().clone() for p in agent.critic.parameters()], result

    base, result = critic_after(batch)
    agent_rows = dict(batch, nstep_return=torch.where(demo, batch["nstep_return"], torch.tensor(1000.0)))
    demo_rows = dict(batch, nstep_return=torch.where(demo, torch.tensor(1000.0), batch["nstep_return"]))
    assert all(torch.equal(a, b) for a, b in zip(base, critic_after(agent_rows)[0]))
    assert not all(torch.equal(a, b) for a, b in zip(base, critic_after(demo_rows)[0]))
    # the paper's L_n (every sample) is moved by the agent's rows
    assert not all(torch.equal(a, b) for a, b in zip(critic_after(batch, nstep_demos_only=False)[0],
                                                      critic_after(agent_rows, nstep_demos_only=False)[0]))

    torch.manual_seed(1)
    with torch.no_grad():
        n = batch["obs"].shape[0]
        a2, logp2 = start.actor.sample(torch.cat([batch["next_obs"], batch["nstep_obs"]]))
        v = critic_ref(start.critic_target, batch["nstep_obs"], a2[n:]).min(0).values - 0.3 * logp2[n:]
        yn = batch["nstep_return"] + batch["nstep_discount"] * v
        q = critic_ref(start.critic, batch["obs"], batch["action"])
        w = batch["weight"] * demo.float()
        ln = sum((w * (q[e] - yn) ** 2).mean() for e in range(2))
    assert float(result.metrics["loss/critic_nstep"]) == pytest.approx(float(ln), rel=1e-5)
