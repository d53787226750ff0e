"""Soft Actor-Critic (Haarnoja et al. 2018) with the paper's optional losses L_n and L_BC, and the
critic ensemble of RLPD (Ball et al. 2023).

``SACAgent`` holds the networks, their target and the optimisers' state, and runs one update per
call: ``sacr2.agent.update`` (the equations, written once), eagerly or compiled. A batch has the
fields of the transition schema (``sacr2.transition``) plus ``weight``; the update returns tensors
only, so the training loop never waits on the host in the hot path.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field

import torch
from torch import Tensor

from sacr2.agent import losses as L
from sacr2.agent.networks import EnsembleCritic, TanhGaussianActor
from sacr2.agent.optim_state import AdamState
from sacr2.agent.update import UpdateSpec, make_update


@dataclass
class SACConfig:
    gamma: float = 0.99
    tau: float = 0.005
    lr_actor: float = 3e-4
    lr_critic: float = 3e-4
    lr_alpha: float = 3e-4
    actor_hidden: list[int] = field(default_factory=lambda: [256, 256])
    critic_hidden: list[int] = field(default_factory=lambda: [256, 256])
    init_alpha: float = 1.0
    target_entropy: float | None = None  # None: target_entropy_per_dim * |A|
    target_entropy_per_dim: float = -1.0  # -1: Haarnoja et al. 2018b; RLPD: -1/2
    l2: float = 0.0
    nstep: bool = False
    nstep_weight: float = 1.0  # lambda_n
    nstep_demos_only: bool = False  # L_n on the batch's demo samples only (zero weight on the agent's)
    bc: bool = False
    bc_weight: float = 2.0  # lambda_BC
    q_filter: bool = False
    actor_term: bool = False  # compute SACfD's actor-loss term for the priorities
    # y <- max(y, G_t), G_t the discounted return earned from t by an episode that ended in a
    # terminal state (a success, on the reach): Monte Carlo augmented actor-critic (Wilcox et al.
    # 2022), an extension, not in the paper
    value_floor: bool = False
    # y <- min(y, c): the largest return the task pays (None: no ceiling); the intervention that
    # tests why pre-training slows SAC+Demo's start (docs/results.md, fig. 2), not in the paper
    value_ceiling: float | None = None
    critics: int = 2  # E, the critic ensemble (SAC's clipped double Q: 2)
    layer_norm: bool = False  # LayerNorm after each hidden layer of the critics (RLPD)
    target_subset: int | None = None  # M: the target is the min over M random critics (None: all E)
    actor_q: str = "min"  # the actor's objective over the critics: "min" (SAC) or "mean" (RLPD)
    entropy_backup: bool = True  # the -alpha log pi term in the target (RLPD: off)
    # torch.compile the whole update into one graph: faster per update on a CPU, but its first
    # update compiles (tens of seconds, a few with the inductor cache warm)
    compile: bool = False


@dataclass
class UpdateResult:
    metrics: dict[str, Tensor]  # 0-d tensors, detached
    td_error: Tensor  # [B] 1-step TD error, mean over critics (for PER priorities)
    actor_term: Tensor | None  # [B] |grad_a L_actor|^2 (SACfD priority term) when requested


class SACAgent(torch.nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, cfg: SACConfig, device: str | torch.device = "cpu") -> None:
        super().__init__()
        if cfg.target_subset is not None and not 1 <= cfg.target_subset <= cfg.critics:
            raise ValueError(f"target_subset={cfg.target_subset} must lie in [1, critics={cfg.critics}]")
        if cfg.actor_q not in ("min", "mean"):
            raise ValueError(f"actor_q={cfg.actor_q!r} must be 'min' or 'mean'")
        self.cfg = cfg
        self.actor = TanhGaussianActor(obs_dim, act_dim, cfg.actor_hidden)
        self.critic = EnsembleCritic(obs_dim, act_dim, cfg.critic_hidden, ensemble=cfg.critics, layer_norm=cfg.layer_norm)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.log_alpha = torch.nn.Parameter(torch.tensor(float(cfg.init_alpha)).log())
        self.target_entropy = float(cfg.target_entropy_per_dim * act_dim if cfg.target_entropy is None
                                    else cfg.target_entropy)
        self.to(device)
        fused = {"fused": True}  # the state layout the update's Adam reads (optim_state.py)
        self.actor_opt = torch.optim.Adam(L.l2_decay_groups(self.actor, cfg.l2), lr=cfg.lr_actor, **fused)
        self.critic_opt = torch.optim.Adam(L.l2_decay_groups(self.critic, cfg.l2), lr=cfg.lr_critic, **fused)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.lr_alpha, **fused)
        self._critic_state = AdamState(self.critic_opt)
        # The actor and the entropy coefficient step together: their losses share no parameter.
        self._actor_alpha_state = AdamState(self.actor_opt, self.alpha_opt)
        self._key: UpdateSpec | None = None
        self._fn = None
        self._prepared_for: tuple | None = None

    @property
    def alpha(self) -> Tensor:
        return self.log_alpha.detach().exp()

    @torch.no_grad()
    def act(self, obs: Tensor, deterministic: bool = False) -> Tensor:
        return self.actor.act(obs, deterministic)

    def _spec(self) -> UpdateSpec:
        cfg = self.cfg
        subset = cfg.target_subset is not None and cfg.target_subset < cfg.critics
        return UpdateSpec(
            critic_groups=self._critic_state.groups(list(self.critic.params())),
            actor_groups=self._actor_alpha_state.groups([*self.actor.params(), self.log_alpha]),
            tau=cfg.tau, nstep=cfg.nstep, nstep_weight=cfg.nstep_weight,
            nstep_demos_only=cfg.nstep and cfg.nstep_demos_only, bc=cfg.bc, bc_weight=cfg.bc_weight,
            q_filter=cfg.q_filter, actor_term=cfg.actor_term, target_entropy=self.target_entropy,
            value_floor=cfg.value_floor, value_ceiling=cfg.value_ceiling, layer_norm=cfg.layer_norm,
            actor_q=cfg.actor_q, entropy_backup=cfg.entropy_backup, target_subset=subset)

    def _cheap_key(self) -> tuple:
        """What the spec and the cached tensor lists depend on, read in microseconds: the settings
        and the optimisers' state objects and hyperparameters. Parameter tensors replaced by
        ``to()`` and the like reset it through ``_apply``."""
        return (tuple(vars(self.cfg).values()), self.target_entropy, self._critic_state._current_key(),
                self._actor_alpha_state._current_key())

    def _apply(self, fn, recurse=True):
        self._prepared_for = None  # new parameter tensors: the cached views are stale
        return super()._apply(fn, recurse)

    def load_state_dict(self, state_dict, strict: bool = True, assign: bool = False):
        self._prepared_for = None  # with assign=True the modules hold new tensors
        return super().load_state_dict(state_dict, strict=strict, assign=assign)

    def _prepare(self) -> None:
        """Build (and with ``compile``, compile) the update for the current spec, and the argument
        lists it takes: detached views of the parameters and the optimisers' state tensors, which
        the update changes in place. Done again only when ``_cheap_key`` changes: rebuilding the
        spec each update costs a few percent of a compiled update."""
        spec = self._spec()
        if spec != self._key:
            fn = make_update(spec)
            if self.cfg.compile:
                # Every spec (and every agent) is a graph of its own over one code object, make_update's
                # ``update``; dynamo counts them as recompiles of it and refuses past recompile_limit (8),
                # which a process building many compiled agents (the tests, the bench) would reach.
                torch._dynamo.config.recompile_limit = max(torch._dynamo.config.recompile_limit, 512)
                fn = torch.compile(fn, fullgraph=True, dynamic=False)
            self._fn, self._key = fn, spec
        cfg = self.cfg
        keys = ["obs", "action", "weight", "next_obs", "reward", "discount"]
        keys += ["nstep_obs", "nstep_return", "nstep_discount"] if cfg.nstep else []
        keys += ["is_demo"] if cfg.bc or spec.nstep_demos_only else []
        keys += ["mc_return"] if cfg.value_floor else []
        self._args = ([p.detach() for p in self.critic.params()], [p.detach() for p in self.critic_target.params()],
                      [p.detach() for p in self.actor.params()], self.log_alpha.detach(),
                      self._critic_state.tensors(), self._actor_alpha_state.tensors())
        self._batch_keys = keys
        self._prepared_for = self._cheap_key()

    def update(self, batch: dict[str, Tensor]) -> UpdateResult:
        """One update on ``batch``; a changed setting or a replaced optimiser state (``load_state_dict``)
        rebuilds (and, with ``compile``, recompiles) the update function."""
        if self._cheap_key() != self._prepared_for:
            self._prepare()
        cfg = self.cfg
        obs = batch["obs"]
        n = obs.shape[0]
        k = 2 * n if cfg.nstep else n
        # The noise of a' at s' (and s_n) and of a~ at s, in one draw, ahead rows first; then the
        # target's subset of critics, drawn without replacement for each update (RLPD).
        eps = torch.randn(k + n, batch["action"].shape[-1], dtype=obs.dtype, device=obs.device)
        subset = torch.randperm(cfg.critics, device=obs.device)[:cfg.target_subset] if self._key.target_subset else None
        with torch.no_grad():
            metrics, td_error, actor_term = self._fn(*self._args, {k_: batch[k_] for k_ in self._batch_keys}, eps, subset)
        return UpdateResult(metrics, td_error, actor_term)
