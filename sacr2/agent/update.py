"""The SAC update, written once: one training iteration of the paper as a pure function of tensors.

    critic step   L_Critic = L_1 + lambda_n L_n                    (eq. 3, 4, 7)
    actor step    L_Actor = L(pi) + lambda_BC L_BC, with J(alpha)  (eq. 5, 8, 9)
    target        phi' <- (1 - tau) phi' + tau phi                 (Polyak)

``make_update(spec)`` returns that function. ``SACAgent.update`` calls it as it is (eager) or
through ``torch.compile`` (``algo.compile``): the same code either way. The networks enter as
functions of their parameters (``networks.ensemble_critic_apply``, ``tanh_gaussian_apply``),
gradients come from ``torch.func.grad`` and Adam runs on the optimisers' own state tensors, in
place, so modules, ``state_dict``s and checkpoints are those of ordinary torch modules and
``torch.optim.Adam``. The noise (and the target's subset of critics) is drawn by the caller from
the run's torch stream, so eager and compiled updates draw the same numbers.

Under ``torch.compile`` inductor fuses the elementwise work and calls the matmuls from one
wrapper: the dispatch and autograd overhead that dominate a small update on a CPU go away.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch
from torch import Tensor

from sacr2.agent import losses as L
from sacr2.agent.networks import ensemble_critic_apply, tanh_gaussian_apply

# (Adam's hyperparameters as sorted items, indices of the parameters in that group)
AdamGroups = tuple[tuple[tuple, tuple[int, ...]], ...]


@dataclass(frozen=True)
class UpdateSpec:
    """Everything the update's code depends on besides tensors; a changed spec rebuilds it."""

    critic_groups: AdamGroups
    actor_groups: AdamGroups      # over the actor's parameters and log alpha, last
    tau: float
    nstep: bool
    nstep_weight: float
    nstep_demos_only: bool
    bc: bool
    bc_weight: float
    q_filter: bool
    actor_term: bool
    target_entropy: float
    value_floor: bool
    value_ceiling: float | None
    layer_norm: bool
    actor_q: str                  # "min" or "mean" over the critics, in the actor's objective
    entropy_backup: bool
    target_subset: bool           # the target's min over a subset of the critics, given as indices


def adam(params: list[Tensor], grads: list[Tensor], exp_avgs: list[Tensor], exp_avg_sqs: list[Tensor],
         steps: list[Tensor], lr: float, beta1: float, beta2: float, eps: float, weight_decay: float,
         amsgrad: bool = False, maximize: bool = False) -> None:
    """Adam (Kingma & Ba 2015) in place, as torch.optim.Adam computes it (coupled weight decay:
    the L2 term's gradient, ``losses.l2_decay_groups``); ``amsgrad`` and ``maximize`` are always
    False here (``optim_state.AdamState`` refuses them)."""
    for p, g, m, v, t in zip(params, grads, exp_avgs, exp_avg_sqs, steps):
        if weight_decay:
            g = g + weight_decay * p
        t.add_(1)
        # The bias corrections lr / (1 - beta1^t) and sqrt(1 - beta2^t), stacked so that inductor
        # computes them once into a buffer: inlined, its C++ kernel redid both powers for every 8
        # elements of the tensor (the same values, bit for bit, either way).
        bias = torch.stack([lr / (1 - beta1 ** t), (1 - beta2 ** t).sqrt()])
        m.lerp_(g, 1 - beta1)
        v.mul_(beta2).addcmul_(g, g, value=1 - beta2)
        denom = v.sqrt() / bias[1] + eps
        p.sub_(bias[0] * m / denom)


def _reduce(q: Tensor, how: str) -> Tensor:
    """One value per sample from the critics' [E, B]: their min (SAC's clipped double Q) or mean (RLPD's actor)."""
    return q.min(0).values if how == "min" else q.mean(0)


def make_update(spec: UpdateSpec) -> Callable:
    """The update for ``spec``: ``update(cp, tp, ap, log_alpha, critic_state, actor_state, batch, eps,
    subset) -> (metrics, td_error, actor_term)``.

    ``cp``/``tp``/``ap``: the critic's, target critic's and actor's parameters (updated in place);
    ``*_state``: per Adam group, (exp_avgs, exp_avg_sqs, steps); ``eps`` [k + B, A]: the actor's
    noise, the k rows of s' (and s_n) first; ``subset``: indices of the critics whose min is the
    target, or None for all.
    """
    # The spec's values as plain closure variables, as dynamo guards them most cheaply (an
    # attribute of a captured object costs a guard walk at every call).
    (critic_groups, actor_groups, tau, nstep, nstep_weight, nstep_demos_only, bc, bc_weight, use_q_filter, want_term,
     target_entropy, floor, ceiling, layer_norm, actor_q, entropy_backup) = (
        spec.critic_groups, spec.actor_groups, spec.tau, spec.nstep, spec.nstep_weight, spec.nstep_demos_only,
        spec.bc, spec.bc_weight, spec.q_filter, spec.actor_term, spec.target_entropy, spec.value_floor,
        spec.value_ceiling, spec.layer_norm, spec.actor_q, spec.entropy_backup)

    def critic(params, obs, action):
        return ensemble_critic_apply(params, obs, action, layer_norm)

    def adam_groups(groups, net, grads, state):
        for (hyper, index), (exp_avgs, exp_avg_sqs, steps) in zip(groups, state):
            adam([net[i] for i in index], [grads[i] for i in index], exp_avgs, exp_avg_sqs, steps, **dict(hyper))

    def update(cp, tp, ap, log_alpha, critic_state, actor_state, batch, eps, subset):
        obs, action, weight = batch["obs"], batch["action"], batch["weight"]
        n = obs.shape[0]
        alpha = log_alpha.exp()
        # One actor pass at s' (and s_n for L_n) gives the targets' a' ~ pi(.|s').
        ahead = torch.cat([batch["next_obs"], batch["nstep_obs"]]) if nstep else batch["next_obs"]
        k = ahead.shape[0]
        next_action, next_log_prob, _ = tanh_gaussian_apply(ap, ahead, eps[:k])
        # The target's critics: all, or a random subset of them (RLPD, rfcl/agents/sac/loss.py).
        target = tp if subset is None else [p[subset] for p in tp]
        next_q = critic(target, ahead, next_action).min(0).values
        backup_alpha = alpha if entropy_backup else None
        # y_1 and y_n (eq. 3): one function, the n-step target with the m-step return and gamma^m
        y1 = L.soft_target(batch["reward"], batch["discount"], next_q[:n], next_log_prob[:n], backup_alpha)
        yn = (L.soft_target(batch["nstep_return"], batch["nstep_discount"], next_q[n:], next_log_prob[n:], backup_alpha)
              if nstep else None)
        if floor:
            y1 = L.value_floor(y1, batch["mc_return"])
            yn = L.value_floor(yn, batch["mc_return"]) if nstep else None
        capped = None
        if ceiling is not None:
            capped = (y1 > ceiling).float().mean()  # how often the cap binds (docs/pick.md)
            y1 = L.value_ceiling(y1, ceiling)
            yn = L.value_ceiling(yn, ceiling) if nstep else None

        # L_n's per-sample weights: with nstep_demos_only, none on the agent's samples
        weight_n = weight * batch["is_demo"].to(weight.dtype) if nstep_demos_only else weight

        def critic_objective(params):
            q = critic(params, obs, action)
            l1 = L.critic_loss(q, y1, weight)                         # eq. 4
            ln = L.critic_loss(q, yn, weight_n) if nstep else None  # L_n
            aux = {"l1": l1, "q": q} | ({"ln": ln} if nstep else {})
            return L.total_critic_loss(l1, ln, nstep_weight), aux   # eq. 7

        critic_grads, aux = torch.func.grad(critic_objective, has_aux=True)(cp)
        l1, q = aux["l1"], aux["q"]
        adam_groups(critic_groups, cp, critic_grads, critic_state)
        for t, p in zip(tp, cp):  # Polyak: phi' <- (1 - tau) phi' + tau phi
            t.lerp_(p, tau)

        # The actor's step: the critic, just stepped, is a fixed function of the action here.
        def actor_objective(params, la):
            pi_action, log_prob, pi_det = tanh_gaussian_apply(params, obs, eps[k:])
            q_pi = _reduce(critic(cp, obs, pi_action), actor_q)
            l_pi = L.actor_loss(q_pi, log_prob, alpha, weight)       # eq. 5
            l_bc = None
            if bc:
                mask = None
                if use_q_filter:
                    mask = L.q_filter(_reduce(critic(cp, obs, action), actor_q),
                                      _reduce(critic(cp, obs, pi_det.detach()), actor_q)).detach()
                l_bc = L.bc_loss(pi_det, action, batch["is_demo"], mask)  # eq. 8
            alpha_loss = L.entropy_loss(la, log_prob, target_entropy)
            total = L.total_actor_loss(l_pi, l_bc, bc_weight) + alpha_loss  # eq. 9, and J(alpha)
            extra = {"l_bc": l_bc} if bc else {}
            return total, {"l_pi": l_pi, "alpha_loss": alpha_loss, "log_prob": log_prob, "pi_action": pi_action} | extra

        actor_grads, out = torch.func.grad(actor_objective, argnums=(0, 1), has_aux=True)(ap, log_alpha)
        l_pi, alpha_loss, log_prob, pi_action = out["l_pi"], out["alpha_loss"], out["log_prob"], out["pi_action"]
        actor_term = None
        if want_term:  # SACfD's priority term |grad_a of the per-sample actor loss|^2, through the critic only
            grad_a = torch.func.grad(lambda a_: -_reduce(critic(cp, obs, a_), actor_q).sum())(pi_action)
            actor_term = grad_a.pow(2).sum(-1)
        adam_groups(actor_groups, [*ap, log_alpha], [*actor_grads[0], actor_grads[1]], actor_state)
        metrics = {"loss/critic_1step": l1, "loss/actor": l_pi, "loss/alpha": alpha_loss, "alpha": alpha,
                   "q/mean": q.mean(), "q/target_mean": y1.mean(), "policy/entropy": -log_prob.mean()}
        if nstep:
            metrics["loss/critic_nstep"] = aux["ln"]
        if bc:
            metrics["loss/bc"] = out["l_bc"]
        if capped is not None:
            metrics["q/target_capped"] = capped
        return metrics, (q - y1).abs().mean(0), actor_term

    return update
