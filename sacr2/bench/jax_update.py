"""RLPD's update in JAX, jitted as rfcl runs it: the reference this project's RLPD update is timed against.

rfcl (ManiSkill's RLPD baseline) is not a package, so this is the same update written in
``jax.numpy``, in rfcl's execution structure: one ``jax.jit`` call per round, a ``lax.scan`` over the
round's updates (rfcl/agents/sac/sac.py, ``update_parameters``), the ensemble as batched products
(flax's ``nn.vmap`` over Dense, rfcl/models). Its arithmetic is this project's update for the RLPD
settings (``sacr2.agent.update``: LayerNorm critics, the target's min over a subset, the actor on
the critics' mean, no entropy in the backup, torch's Adam), so that both sides compute the same
thing: ``tests/test_bench.py`` checks that updates from the same parameters, batches and noise
land on the same parameters. ``python -m sacr2.bench.against`` times it beside the torch update.

As a worker (``python -m sacr2.bench.jax_update SETUP``) it speaks ``sacr2.bench.worker``'s
protocol: ``ready SECONDS``, then ``done`` after each line ``N`` (N updates), on one thread.
"""
from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Sequence
from math import gcd

if __name__ == "__main__":
    # One core, as every row of the bench has one thread: XLA's CPU runtime sizes its thread pools
    # itself (its XLA_FLAGS for that no longer bind), so the worker is pinned before jax starts any.
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

from sacr2.agent.networks import LAYER_NORM_EPS, LOG_STD_MAX, LOG_STD_MIN  # noqa: E402


ROUND = 16  # rfcl's sac.grad_updates_per_step: the updates of one jitted call


def critic_apply(params: Sequence, obs, action):
    """Q_1..E(s, a) [E, B]: (W, b, gain, offset) per hidden layer, Dense -> LayerNorm -> relu, then (W, b)."""
    h = jnp.broadcast_to(jnp.concatenate([obs, action], -1), (params[0].shape[0], *obs.shape[:-1],
                                                                obs.shape[-1] + action.shape[-1]))
    for i in range((len(params) - 2) // 4):
        w, b, gain, offset = params[4 * i:4 * i + 4]
        h = jnp.einsum("ebi,eio->ebo", h, w) + b
        mean = h.mean(-1, keepdims=True)
        var = ((h - mean) ** 2).mean(-1, keepdims=True)
        h = jax.nn.relu((h - mean) * jax.lax.rsqrt(var + LAYER_NORM_EPS) * gain + offset)
    return (jnp.einsum("ebi,eio->ebo", h, params[-2]) + params[-1])[..., 0]


def actor_apply(params: Sequence, obs, eps):
    """The tanh-Gaussian sample, its log-probability (paper eq. 5; ``networks.tanh_gaussian_apply``)."""
    h = obs
    for w, b in zip(params[0:-2:2], params[1:-2:2]):
        h = jax.nn.relu(h @ w.T + b)
    mu, log_std = jnp.split(h @ params[-2].T + params[-1], 2, -1)
    log_std = jnp.clip(log_std, LOG_STD_MIN, LOG_STD_MAX)
    u = mu + jnp.exp(log_std) * eps
    log_prob = (-0.5 * eps ** 2 - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)
    log_prob = log_prob - (2.0 * (math.log(2.0) - u - jax.nn.softplus(-2.0 * u))).sum(-1)
    return jnp.tanh(u), log_prob


def adam(params, grads, m, v, step, lr: float, b1: float = 0.9, b2: float = 0.999, eps: float = 1e-8):
    """torch.optim.Adam's step (no weight decay), over lists of arrays; ``step`` counts from 0."""
    step = step + 1
    c1, c2 = lr / (1 - b1 ** step), jnp.sqrt(1 - b2 ** step)
    m = [mi + (1 - b1) * (g - mi) for mi, g in zip(m, grads)]
    v = [b2 * vi + (1 - b2) * g * g for vi, g in zip(v, grads)]
    params = [p - c1 * mi / (jnp.sqrt(vi) / c2 + eps) for p, mi, vi in zip(params, m, v)]
    return params, m, v, step


def make_update(tau: float, lr: float, target_entropy: float):
    """``update(state, batch, eps, subset) -> state``: one RLPD update. ``state``: (critic, target,
    actor, log_alpha, critic Adam (m, v, step), actor Adam (m, v, step)); ``eps`` [2B, A], the rows
    of s' first; ``subset``: the target's critics (indices). The batch's ``discount`` holds gamma (1 - d)."""

    def update(state, batch, eps, subset):
        cp, tp, ap, la, (cm, cv, cs), (am, av, as_) = state
        n = batch["obs"].shape[0]
        alpha = jnp.exp(la)
        next_action, _ = actor_apply(ap, batch["next_obs"], eps[:n])
        next_q = critic_apply([p[subset] for p in tp], batch["next_obs"], next_action).min(0)
        y = batch["reward"] + batch["discount"] * next_q  # eq. 3 without the entropy term (RLPD)

        def critic_loss(params):  # eq. 4, summed over the members
            q = critic_apply(params, batch["obs"], batch["action"])
            return (batch["weight"] * (q - y) ** 2).mean(-1).sum()

        cp, cm, cv, cs = adam(cp, jax.grad(critic_loss)(cp), cm, cv, cs, lr)
        tp = [t + tau * (p - t) for t, p in zip(tp, cp)]  # Polyak

        def actor_loss(params, log_alpha):  # eq. 5 on the critics' mean, and J(alpha)
            action, log_prob = actor_apply(params, batch["obs"], eps[n:])
            q_pi = critic_apply(cp, batch["obs"], action).mean(0)
            l_pi = (batch["weight"] * (alpha * log_prob - q_pi)).mean()
            return l_pi - (log_alpha * (jax.lax.stop_gradient(log_prob) + target_entropy)).mean()

        g_actor, g_alpha = jax.grad(actor_loss, argnums=(0, 1))(ap, la)
        flat, am, av, as_ = adam([*ap, la], [*g_actor, g_alpha], am, av, as_, lr)
        return cp, tp, flat[:-1], flat[-1], (cm, cv, cs), (am, av, as_)

    return update


def make_round(update):
    """A jitted round: ``round(state, batches, eps, subsets)`` scans ``update`` over the leading axis."""

    def body(state, xs):
        return update(state, *xs), None

    return jax.jit(lambda state, batches, eps, subsets: jax.lax.scan(body, state, (batches, eps, subsets))[0])


def initial_state(agent):
    """The state ``make_update`` reads, copied from a ``SACAgent``'s parameters (``EnsembleCritic.params``,
    ``TanhGaussianActor.params`` order), the target equal to the critics, Adam at step 0."""
    cp = [jnp.array(p.detach().numpy()) for p in agent.critic.params()]
    ap = [jnp.array(p.detach().numpy()) for p in [*agent.actor.params(), agent.log_alpha]]
    zeros = lambda ps: [jnp.zeros_like(p) for p in ps]  # noqa: E731
    return (cp, list(cp), ap[:-1], ap[-1], (zeros(cp), zeros(cp), jnp.zeros((), jnp.float32)),
            (zeros(ap), zeros(ap), jnp.zeros((), jnp.float32)))


def main() -> None:
    from sacr2.bench.worker import build

    agent, pool = build(sys.argv[1], False)  # the torch rows' agent and batches: the same start
    cfg, (n, act) = agent.cfg, pool[0]["action"].shape
    state = initial_state(agent)
    update = make_update(cfg.tau, cfg.lr_critic, agent.target_entropy)
    rng = np.random.default_rng(0)
    rounds = {}

    def inputs(k: int):
        """k updates' batches (the pool in turn), noise and target subsets, stacked on a leading axis."""
        stacked = {key: jnp.asarray(np.stack([pool[i % len(pool)][key].numpy() for i in range(k)]))
                   for key in ("obs", "action", "reward", "next_obs", "discount", "weight")}
        eps = jnp.asarray(rng.standard_normal((k, 2 * n, act), dtype=np.float32))
        m = cfg.target_subset or cfg.critics
        subsets = jnp.asarray(np.stack([rng.permutation(cfg.critics)[:m] for _ in range(k)]))
        return stacked, eps, subsets

    def run(count: int) -> None:
        nonlocal state
        k = gcd(count, ROUND)  # rounds of 16 updates where the count allows
        if k not in rounds:
            rounds[k] = (make_round(update), inputs(k))
        fn, xs = rounds[k]
        for _ in range(count // k):
            state = fn(state, *xs)
        jax.block_until_ready(state)

    start = time.perf_counter()
    run(ROUND)  # compiles
    print(f"ready {time.perf_counter() - start:.2f}", flush=True)
    for line in sys.stdin:
        if line.strip() == "digest":
            import hashlib

            h = hashlib.sha256()
            for leaf in jax.tree_util.tree_leaves(state[:4]):
                h.update(np.asarray(leaf).tobytes())
            print(h.hexdigest()[:16], flush=True)
            continue
        run(int(line))
        print("done", flush=True)


if __name__ == "__main__":
    main()
