"""The paper's losses, one function each, named by their equation in the paper (sec. 3 and 6).

Every loss takes per-sample importance weights ``weight`` (ones without prioritised replay) so
that prioritised sampling stays unbiased (Schaul et al. 2016).
"""
from __future__ import annotations

import torch
from torch import Tensor


def soft_target(reward: Tensor, discount: Tensor, next_q_min: Tensor, next_log_prob: Tensor,
                alpha: Tensor | None) -> Tensor:
    """y = r + gamma (1 - d) [min_j Q'_j(s', a') - alpha log pi(a'|s')]   (eq. 3, soft Bellman).

    ``discount`` already holds gamma^m (1 - d); for the n-step target ``reward`` is the discounted
    m-step return, so the same function gives y_1 and y_n. ``alpha`` None: no entropy term in the
    backup, y = r + gamma (1 - d) min_j Q'_j(s', a') (RLPD's ``backup_entropy: False``).
    """
    if alpha is None:
        return reward + discount * next_q_min
    return reward + discount * (next_q_min - alpha * next_log_prob)


def value_floor(target: Tensor, mc_return: Tensor) -> Tensor:
    """y <- max(y, G_t): the target is at least the discounted return observed from (s_t, a_t)
    (MCAC, Wilcox et al. 2022; an extension, not in the paper). G_t = -inf where no return was
    observed (an episode cut by the time limit), so there the floor never binds."""
    return torch.maximum(target, mc_return)


def value_ceiling(target: Tensor, ceiling: float) -> Tensor:
    """y <- min(y, c): the target is at most c, the largest return the task can pay (an
    intervention, not in the paper: it stops a critic fit on a small fixed replay from carrying
    values no episode can earn into the online phase; docs/results.md, fig. 2)."""
    return target.clamp(max=ceiling)


def critic_loss(q: Tensor, target: Tensor, weight: Tensor) -> Tensor:
    """L_1(Q_phi) = E[(Q_phi(s, a) - y)^2]   (eq. 4), summed over the critic ensemble [E, B].

    With ``target`` = y_n this is L_n, the n-step loss of SACfD.
    """
    return (weight * (q - target).pow(2)).mean(-1).sum()


def actor_loss(q_pi: Tensor, log_prob: Tensor, alpha: Tensor, weight: Tensor) -> Tensor:
    """L(pi_theta) = -E[min_j Q_phi_j(s, a~) - alpha log pi(a~|s)]   (eq. 5); ``q_pi`` is the
    critics' min (the paper's) or their mean (RLPD's actor, rfcl/agents/sac/loss.py)."""
    return (weight * (alpha * log_prob - q_pi)).mean()


def q_filter(q_demo: Tensor, q_pi: Tensor) -> Tensor:
    """1[Q(s_i, a_i) > Q(s_i, pi(s_i))] of eq. 8: clone the demo action only where the critic prefers it."""
    return (q_demo > q_pi).to(q_demo.dtype)


def bc_loss(pi_action: Tensor, demo_action: Tensor, is_demo: Tensor, mask: Tensor | None = None) -> Tensor:
    """L_BC = sum_i ||pi_theta(s_i) - a_i||^2 1[Q-filter]   (eq. 8), over the demo samples of the batch.

    Nair et al. (2018) scale the sum by 1/N_D (N_D demo samples in the batch): a mean, so that
    lambda_BC does not depend on the batch size. Zero when the batch holds no demo.
    """
    select = is_demo.to(pi_action.dtype)
    if mask is not None:
        select = select * mask
    per_sample = (pi_action - demo_action).pow(2).sum(-1)
    return (select * per_sample).sum() / is_demo.sum().clamp(min=1)


def entropy_loss(log_alpha: Tensor, log_prob: Tensor, target_entropy: float) -> Tensor:
    """J(alpha) = E[-alpha (log pi(a|s) + H_target)]: automatic entropy tuning (Haarnoja et al. 2018b)."""
    return -(log_alpha * (log_prob.detach() + target_entropy)).mean()


def total_critic_loss(l1: Tensor, ln: Tensor | None, lambda_n: float) -> Tensor:
    """L_Critic = L_1 + lambda_n L_n   (eq. 7)."""
    return l1 if ln is None else l1 + lambda_n * ln


def total_actor_loss(l_pi: Tensor, l_bc: Tensor | None, lambda_bc: float) -> Tensor:
    """L_Actor = L(pi_theta) + lambda_BC L_BC   (eq. 9)."""
    return l_pi if l_bc is None else l_pi + lambda_bc * l_bc


def l2_decay_groups(module: torch.nn.Module, l2: float) -> list[dict]:
    """Parameter groups for the L2 regularisation of the weights (paper sec. 5, after SACfD / SACBC).

    The loss lambda/2 ||W||^2 has gradient lambda W, exactly Adam's (coupled) ``weight_decay``, so it
    is applied there, to weights only: biases are not regularised.
    """
    # A LayerNorm's gain and offset are not weights of a layer: like biases, they are not decayed.
    def decayed(name: str) -> bool:
        return not name.endswith("bias") and not name.startswith("norms.")

    weights = [p for n, p in module.named_parameters() if decayed(n)]
    biases = [p for n, p in module.named_parameters() if not decayed(n)]
    return [{"params": weights, "weight_decay": l2}, {"params": biases, "weight_decay": 0.0}]


__all__ = [
    "soft_target", "value_floor", "value_ceiling", "critic_loss", "actor_loss", "q_filter", "bc_loss", "entropy_loss",
    "total_critic_loss", "total_actor_loss", "l2_decay_groups",
]
