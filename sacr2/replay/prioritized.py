"""Proportional prioritised experience replay (Schaul et al. 2016), with SACfD's priority
(Vecerik et al. 2017, DDPGfD, sec. 4) as a switch of the same priority function.

    P(i) = p_i^alpha / sum_k p_k^alpha                        sampling probability
    w_i  = (N P(i))^-beta / max_j w_j                         importance weight, max over the batch
    beta = beta0 + (1 - beta0) * min(1, t / T)                annealed to 1 over the run's T updates

    plain PER (the paper, sec. 6):  p_i = delta_i^2 + eps
    SACfD (DDPGfD, sec. 4):         p_i = delta_i^2 + lambda3 |grad_a L_actor(s_i)|^2 + eps + eps_D [i is a demo]

New transitions enter at the largest priority seen so far (Schaul et al. 2016, Algorithm 1).
The batch is stratified: one draw from each of ``batch_size`` equal slices of the total priority.

Default values. The DDPGfD paper gives the formula for p_i but, as far as the sources reachable
here show, no numbers for lambda3, eps, eps_D, alpha or beta0. The defaults below are therefore
those of DQfD (Hester et al. 2018, supplementary parameter list: eps_a = 0.001, eps_d = 1.0,
alpha = 0.4, beta0 = 0.6), the DeepMind method DDPGfD extends and shares its demo-bonus
prioritisation with (Vecerik is a co-author of both); lambda3 = 1.0 weights the actor term as
much as the TD term, for want of a published value. The project's conf/buffer files override them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from torch import Tensor

from sacr2.replay.sampler import uniform_noise
from sacr2.replay.sum_tree import SumTree

DEFAULT_ALPHA = 0.4     # DQfD (Hester et al. 2018), see the module docstring
DEFAULT_BETA0 = 0.6     # DQfD (Hester et al. 2018)
DEFAULT_EPS = 1e-3      # DQfD's eps_a (Hester et al. 2018)
DEFAULT_EPS_DEMO = 1.0  # DQfD's eps_d (Hester et al. 2018)
DEFAULT_LAMBDA3 = 1.0   # no published value (see the module docstring)


@dataclass(frozen=True)
class PriorityConfig:
    eps: float = DEFAULT_EPS
    sacfd: bool = False  # add SACfD's actor term and demo bonus
    lambda3: float = DEFAULT_LAMBDA3
    eps_demo: float = DEFAULT_EPS_DEMO


def priority(td_error: Tensor, cfg: PriorityConfig, actor_term: Tensor | None = None,
             is_demo: Tensor | None = None) -> Tensor:
    """p_i before the exponent alpha. ``td_error`` is delta_i; ``actor_term`` is already the squared
    norm |grad_a L_actor|^2 per sample, as the SAC update returns it. Without ``actor_term`` (an
    update that computed none) SACfD's lambda3 term is left out."""
    p = td_error.square().add_(cfg.eps)
    if cfg.sacfd:
        if actor_term is not None:
            p.add_(actor_term, alpha=cfg.lambda3)
        if is_demo is not None:
            p.add_(is_demo.to(p.dtype), alpha=cfg.eps_demo)
    return p


class PrioritizedSampler:
    prioritized = True

    def __init__(self, capacity: int, total_updates: int, alpha: float = DEFAULT_ALPHA,
                 beta0: float = DEFAULT_BETA0, priority_cfg: PriorityConfig = PriorityConfig(),
                 device: torch.device | str = "cpu") -> None:
        self.device = torch.device(device)
        self.tree = SumTree(capacity, self.device)
        self.alpha = float(alpha)
        self.beta0 = float(beta0)
        self.total_updates = max(1, int(total_updates))
        self.priority_cfg = priority_cfg
        # only SACfD's demo bonus reads is_demo: plain PER spares the batch a gather from storage
        self.needs_is_demo = priority_cfg.sacfd
        self._strata = torch.zeros(0, dtype=self.tree.leaves.dtype, device=self.device)  # i / batch_size

    def beta(self, step: int) -> float:
        """Linear from beta0 at step 0 to 1 at ``total_updates`` (Schaul et al. 2016, sec. 3.4)."""
        return self.beta0 + (1.0 - self.beta0) * min(1.0, step / self.total_updates)

    def on_add(self, indices: Tensor) -> None:
        self.tree.update(indices, self.tree.max_priority.expand(indices.numel()))

    def sample(self, batch_size: int, size: int, generator: torch.Generator, step: int) -> tuple[Tensor, Tensor]:
        if size < 1:
            raise ValueError("cannot sample from an empty buffer")
        if self._strata.numel() != batch_size:
            self._strata = torch.arange(batch_size, dtype=self.tree.leaves.dtype, device=self.device) / batch_size
        u = uniform_noise(batch_size, generator, self.device, self.tree.leaves.dtype)
        # stratified: the i-th draw falls in the i-th of batch_size equal slices of the total
        fractions = torch.add(self._strata, u, alpha=1.0 / batch_size)
        # the clamp only matters when rounding puts a draw at the very end of the total
        indices = self.tree.find_prefix_sum(fractions, fraction=True).clamp_(max=size - 1)
        p = self.tree[indices]
        # w_i / max_j w_j = (P(i) / min_j P(j))^-beta = (min_j p_j / p_i)^beta: N and the total cancel
        weights = torch.div(p.min(), p).pow_(self.beta(step)).float()
        return indices, weights

    def update_priorities(self, indices: Tensor, td_error: Tensor, actor_term: Tensor | None,
                          is_demo: Tensor | None, valid: Tensor | None = None) -> None:
        p = priority(td_error.detach().to(self.device), self.priority_cfg,
                     None if actor_term is None else actor_term.detach().to(self.device), is_demo)
        self.tree.update(indices, p.pow_(self.alpha), valid)

    def stats(self, size: int, step: int) -> dict[str, float]:
        """Mean of p^alpha over the stored transitions, and the current beta."""
        return {"mean_priority": float(self.tree.total) / max(1, size), "beta": self.beta(step)}

    def state_dict(self) -> dict[str, Any]:
        return {"tree": self.tree.state_dict()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.tree.load_state_dict(state["tree"])
