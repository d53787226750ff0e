"""Soft Actor-Critic (Haarnoja et al. 2018) with the paper's optional losses L_n and L_BC.

One ``update`` is one training iteration of the paper: a critic step (L_1 + lambda_n L_n), an
actor step (L(pi) + lambda_BC L_BC), an entropy-coefficient step and a Polyak target update.
It takes a batch of transitions (fields in ``sacr2.episode.TRANSITION_FIELDS`` plus ``weight``)
and returns tensors only, so the training loop never waits on the host in the hot path.

What makes it fast on a CPU (measured with ``python -m sacr2.bench``; tests/test_bench.py checks each
fast path against plain autograd):
- one actor pass serves both the targets' a' ~ pi(.|s') and the actor step's a~ ~ pi(.|s) (the
  actor does not change before its own step), and each network pass is one autograd node with a
  hand-written backward (``networks.py``);
- the actor step asks autograd for the actor's and log alpha's gradients only, so the critic's
  weight gradients are never computed (no ``requires_grad_`` toggling), and the actor and the
  entropy coefficient, whose losses share no parameter, take one Adam step together;
- Adam is ``torch._fused_adam_`` called directly on the optimisers' own state (``FusedAdamStep``).
``SACConfig.compile`` goes further: the whole update as one ``torch.compile`` graph
(``CompiledUpdate``), the same equations written as a pure function, at the price of compiling
at the first update.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field

import torch
from torch import Tensor

from sacr2.agent import losses as L
from sacr2.agent.networks import EnsembleCritic, TanhGaussianActor, ensemble_critic_apply, tanh_gaussian_apply


@dataclass
class SACConfig:
    gamma: float = 0.99
    tau: float = 0.005
    lr_actor: float = 3e-4
    lr_critic: float = 3e-4
    lr_alpha: float = 3e-4
    hidden: list[int] = field(default_factory=lambda: [256, 256])
    init_alpha: float = 1.0
    target_entropy: float | None = None  # None: -|A| (Haarnoja et al. 2018b)
    l2: float = 0.0
    nstep: bool = False
    nstep_weight: float = 1.0  # lambda_n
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
    # torch.compile the whole update into one graph (CompiledUpdate below): faster per update on a
    # CPU, but its first update compiles (tens of seconds, a few with the inductor cache warm)
    compile: bool = False


@dataclass
class UpdateResult:
    metrics: dict[str, Tensor]  # 0-d tensors, detached
    td_error: Tensor  # [B] 1-step TD error, mean over critics (for PER priorities)
    actor_term: Tensor | None  # [B] |grad_a L_actor|^2 (SACfD priority term) when requested


class FusedAdamStep:
    """One Adam step over the parameters of several ``torch.optim.Adam``, without ``Optimizer.step``.

    The optimisers keep owning their state (``exp_avg``, ``exp_avg_sq``, ``step``, laid out as
    ``Adam(fused=True)`` lays it out), so their ``state_dict``/``load_state_dict`` keep working.
    The hot path is one ``torch._fused_adam_`` call per distinct (lr, betas, eps, weight_decay)
    (the actor and the entropy coefficient step together), on gradients straight from
    ``torch.autograd.grad`` (no ``.grad`` attributes, no ``zero_grad``): half the time of
    ``Optimizer.step`` on the critic.
    """

    def __init__(self, *optimizers: torch.optim.Adam) -> None:
        self.optimizers = optimizers
        self.params: list[torch.nn.Parameter] = [p for o in optimizers for g in o.param_groups for p in g["params"]]
        for opt in optimizers:
            for group in opt.param_groups:
                if group["amsgrad"] or group["maximize"] or group.get("decoupled_weight_decay", False):
                    raise ValueError("FusedAdamStep implements plain Adam only")
        self._key: tuple | None = None
        self._plan: list[tuple[dict, list[int], list[Tensor], list[Tensor], list[Tensor], list[Tensor]]] = []
        self._build()

    def _current_key(self) -> tuple:
        # the plan is rebuilt when an optimiser's state is replaced (load_state_dict) or a
        # hyperparameter changes (a scheduler)
        return tuple((id(o.state), *((g["lr"], *g["betas"], g["eps"], g["weight_decay"]) for g in o.param_groups))
                     for o in self.optimizers)

    def _build(self) -> None:
        states = [o.state[p] for o in self.optimizers for g in o.param_groups for p in g["params"]]
        for p, state in zip(self.params, states):
            if "step" not in state:  # what Adam(fused=True) creates at its first step
                state["step"] = torch.zeros((), dtype=torch.float32, device=p.device)
                state["exp_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
                state["exp_avg_sq"] = torch.zeros_like(p, memory_format=torch.preserve_format)
        keyed: dict[tuple, list[int]] = {}
        i = 0
        for opt in self.optimizers:
            for group in opt.param_groups:
                key = (group["lr"], *group["betas"], group["eps"], group["weight_decay"])
                keyed.setdefault(key, []).extend(range(i, i + len(group["params"])))
                i += len(group["params"])
        self._plan = []
        for (lr, beta1, beta2, eps, weight_decay), index in keyed.items():
            hyper = dict(lr=lr, beta1=beta1, beta2=beta2, eps=eps, weight_decay=weight_decay, amsgrad=False, maximize=False)
            self._plan.append((hyper, index, [self.params[j] for j in index], [states[j]["exp_avg"] for j in index],
                               [states[j]["exp_avg_sq"] for j in index], [states[j]["step"] for j in index]))
        self._key = self._current_key()

    def plan(self) -> list[tuple[dict, list[int], list[Tensor], list[Tensor], list[Tensor], list[Tensor]]]:
        """Per (lr, betas, eps, weight_decay): (hyperparameters, indices into ``params``, params,
        exp_avgs, exp_avg_sqs, steps), the optimisers' own state tensors (rebuilt if replaced)."""
        if self._current_key() != self._key:
            self._build()
        return self._plan

    @torch.no_grad()
    def step(self, grads: tuple[Tensor, ...] | list[Tensor]) -> None:
        """Apply one Adam step; ``grads[i]`` is the gradient of ``self.params[i]``."""
        if len(grads) != len(self.params) or any(g.shape != p.shape for g, p in zip(grads, self.params)):
            # torch._fused_adam_ does not check shapes itself
            raise ValueError("FusedAdamStep.step: grads must match FusedAdamStep.params one to one")
        if self._current_key() != self._key:
            self._build()
        for hyper, index, params, exp_avgs, exp_avg_sqs, steps in self._plan:
            g = grads if len(index) == len(grads) else [grads[j] for j in index]
            torch._foreach_add_(steps, 1)
            torch._fused_adam_(params, g, exp_avgs, exp_avg_sqs, [], steps, **hyper)


class SACAgent(torch.nn.Module):
    def __init__(self, obs_dim: int, act_dim: int, cfg: SACConfig, device: str | torch.device = "cpu") -> None:
        super().__init__()
        self.cfg = cfg
        self.actor = TanhGaussianActor(obs_dim, act_dim, cfg.hidden)
        self.critic = EnsembleCritic(obs_dim, act_dim, cfg.hidden, ensemble=2)
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.log_alpha = torch.nn.Parameter(torch.tensor(float(cfg.init_alpha)).log())
        self.target_entropy = float(-act_dim if cfg.target_entropy is None else cfg.target_entropy)
        self.to(device)
        fused = {"fused": True}
        self.actor_opt = torch.optim.Adam(L.l2_decay_groups(self.actor, cfg.l2), lr=cfg.lr_actor, **fused)
        self.critic_opt = torch.optim.Adam(L.l2_decay_groups(self.critic, cfg.l2), lr=cfg.lr_critic, **fused)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.lr_alpha, **fused)
        self._critic_params = list(self.critic.parameters())
        self._target_params = list(self.critic_target.parameters())
        self._critic_step = FusedAdamStep(self.critic_opt)
        # The actor and the entropy coefficient step together: their losses share no parameter.
        self._actor_alpha_step = FusedAdamStep(self.actor_opt, self.alpha_opt)
        self._compiled: CompiledUpdate | None = None  # built at the first update when cfg.compile

    @property
    def alpha(self) -> Tensor:
        return self.log_alpha.detach().exp()

    @torch.no_grad()
    def act(self, obs: Tensor, deterministic: bool = False) -> Tensor:
        return self.actor.act(obs, deterministic)

    def update(self, batch: dict[str, Tensor]) -> UpdateResult:
        if self.cfg.compile:
            if self._compiled is None:
                self._compiled = CompiledUpdate(self)
            return self._compiled(batch)
        cfg = self.cfg
        alpha = self.alpha
        obs, action, weight = batch["obs"], batch["action"], batch["weight"]
        n = obs.shape[0]

        # One actor pass: a' ~ pi(.|s') (and at s_n for L_n) for the targets, without gradient,
        # and a~ ~ pi(.|s), log pi(a~|s), pi(s) for the actor step. The actor's parameters do not
        # change before its own step, so the two samples are those of two separate passes.
        ahead = torch.cat([batch["next_obs"], batch["nstep_obs"]]) if cfg.nstep else batch["next_obs"]
        next_action, next_log_prob, pi_action, log_prob, pi_det = self.actor.sample_pair(ahead, obs)

        # Targets y_1 (eq. 3) and y_n share one target-critic pass.
        with torch.no_grad():
            next_q = self.critic_target.fused(ahead, next_action).min(0).values
            y1 = L.soft_target(batch["reward"], batch["discount"], next_q[:n], next_log_prob[:n], alpha)
            yn = (L.soft_target(batch["nstep_return"], batch["nstep_discount"], next_q[n:], next_log_prob[n:], alpha)
                  if cfg.nstep else None)
            if cfg.value_floor:
                y1 = L.value_floor(y1, batch["mc_return"])
                yn = L.value_floor(yn, batch["mc_return"]) if yn is not None else None
            capped = None
            if cfg.value_ceiling is not None:
                capped = (y1 > cfg.value_ceiling).float().mean()  # how often the cap binds (docs/pick.md)
                y1 = L.value_ceiling(y1, cfg.value_ceiling)
                yn = L.value_ceiling(yn, cfg.value_ceiling) if yn is not None else None

        # Critic step.
        q = self.critic.fused(obs, action)
        l1 = L.critic_loss(q, y1, weight)
        ln = L.critic_loss(q, yn, weight) if yn is not None else None
        critic_loss = L.total_critic_loss(l1, ln, cfg.nstep_weight)
        self._critic_step.step(torch.autograd.grad(critic_loss, self._critic_step.params))

        # Actor step: the critic is a fixed function here, so its parameters take no gradient.
        q_pi = self.critic.fused(obs, pi_action, frozen=True).min(0).values
        per_sample = alpha * log_prob - q_pi
        l_pi = (weight * per_sample).mean()  # L.actor_loss, eq. 5, keeping the per-sample terms
        l_bc = None
        if cfg.bc:
            mask = None
            if cfg.q_filter:
                with torch.no_grad():
                    mask = L.q_filter(self.critic.fused(obs, action).min(0).values,
                                      self.critic.fused(obs, pi_det).min(0).values)
            l_bc = L.bc_loss(pi_det, action, batch["is_demo"], mask)
        actor_loss = L.total_actor_loss(l_pi, l_bc, cfg.bc_weight)
        actor_term = None
        if cfg.actor_term:
            # SACfD priority term: |grad_a of the per-sample actor loss|^2 at the policy's action,
            # SAC's counterpart of DDPGfD's |grad_a Q(s, pi(s))|^2.
            (grad_a,) = torch.autograd.grad(per_sample.sum(), pi_action, retain_graph=True)
            actor_term = grad_a.pow(2).sum(-1).detach()
        alpha_loss = L.entropy_loss(self.log_alpha, log_prob, self.target_entropy)
        # Only the actor's and log alpha's gradients are asked for: the critic's are never computed.
        self._actor_alpha_step.step(torch.autograd.grad(actor_loss + alpha_loss, self._actor_alpha_step.params))

        with torch.no_grad():
            # Polyak averaging of the target critics: phi' <- (1 - tau) phi' + tau phi.
            torch._foreach_lerp_(self._target_params, self._critic_params, cfg.tau)
            td_error = (q - y1).abs().mean(0)
            metrics = {
                "loss/critic_1step": l1.detach(),
                "loss/actor": l_pi.detach(),
                "loss/alpha": alpha_loss.detach(),
                "alpha": alpha,
                "q/mean": q.mean(),
                "q/target_mean": y1.mean(),
                "policy/entropy": log_prob.mean().neg_(),
            }
            if ln is not None:
                metrics["loss/critic_nstep"] = ln.detach()
            if capped is not None:
                metrics["q/target_capped"] = capped
            if l_bc is not None:
                metrics["loss/bc"] = l_bc.detach()
        return UpdateResult(metrics, td_error, actor_term)


# -- the compiled update ------------------------------------------------------------------------------
def _adam(params: list[Tensor], grads: list[Tensor], exp_avgs: list[Tensor], exp_avg_sqs: list[Tensor],
          steps: list[Tensor], lr: float, beta1: float, beta2: float, eps: float, weight_decay: float,
          amsgrad: bool = False, maximize: bool = False) -> None:
    """Adam (Kingma & Ba 2015) in place, as torch.optim.Adam computes it (coupled weight decay);
    ``amsgrad`` and ``maximize`` are always False here (FusedAdamStep refuses them)."""
    for p, g, m, v, t in zip(params, grads, exp_avgs, exp_avg_sqs, steps):
        if weight_decay:
            g = g + weight_decay * p
        t.add_(1)
        m.lerp_(g, 1 - beta1)
        v.mul_(beta2).addcmul_(g, g, value=1 - beta2)
        denom = v.sqrt() / (1 - beta2 ** t).sqrt() + eps
        p.sub_(lr / (1 - beta1 ** t) * m / denom)


class CompiledUpdate:
    """``SACAgent.update`` as one ``torch.compile``d graph (``SACConfig.compile``).

    The same equations as the eager update, written as a pure function of the tensors: the
    networks as functions of their parameters (``networks.ensemble_critic_apply``,
    ``tanh_gaussian_apply``), gradients with ``torch.func.grad``, Adam in the graph on the
    optimisers' own state, the noise drawn outside as the eager update draws it (so both give the
    same numbers, to rounding). Inductor then fuses the elementwise work and calls the matmuls
    from one wrapper: the dispatch and autograd overhead that dominate the eager update on a CPU
    go away. Parameters and optimiser state are updated in place, so the modules, the optimisers'
    ``state_dict`` and checkpoints stay as in the eager update. A changed hyperparameter or a
    replaced optimiser state (``load_state_dict``) rebuilds the graph.
    """

    def __init__(self, agent: SACAgent) -> None:
        self.agent = agent
        self._key: tuple | None = None
        self._fn = None

    def _spec(self) -> tuple[tuple, list[tuple[list[int], ...]]]:
        a = self.agent
        critic_net = list(a.critic.params())
        actor_net = [*a.actor.params(), a.log_alpha]

        def groups(step: FusedAdamStep, net: list[Tensor]) -> tuple:
            where = {id(p): i for i, p in enumerate(net)}
            return tuple((tuple(sorted(hyper.items())), tuple(where[id(step.params[j])] for j in index))
                         for hyper, index, *_ in step.plan())

        cfg = a.cfg
        return (groups(a._critic_step, critic_net), groups(a._actor_alpha_step, actor_net), cfg.tau,
                cfg.nstep, cfg.nstep_weight, cfg.bc, cfg.bc_weight, cfg.q_filter, cfg.actor_term, a.target_entropy,
                cfg.value_floor, cfg.value_ceiling)

    def _build(self, spec: tuple):
        (critic_groups, actor_groups, tau, nstep, nstep_weight, bc, bc_weight, use_q_filter, want_term, entropy,
         floor, ceiling) = spec

        def adam_groups(groups, net, grads, state):
            for (hyper, index), (exp_avgs, exp_avg_sqs, steps) in zip(groups, state):
                _adam([net[i] for i in index], [grads[i] for i in index], exp_avgs, exp_avg_sqs, steps, **dict(hyper))

        def update(cp, tp, ap, log_alpha, critic_state, actor_state, batch, eps):
            obs, action, weight = batch["obs"], batch["action"], batch["weight"]
            n = obs.shape[0]
            alpha = log_alpha.exp()
            ahead = torch.cat([batch["next_obs"], batch["nstep_obs"]]) if nstep else batch["next_obs"]
            k = ahead.shape[0]
            # targets y_1 (eq. 3) and y_n
            next_action, next_log_prob, _ = tanh_gaussian_apply(ap, ahead, eps[:k])
            next_q = ensemble_critic_apply(tp, ahead, next_action).min(0).values
            y1 = L.soft_target(batch["reward"], batch["discount"], next_q[:n], next_log_prob[:n], alpha)
            yn = (L.soft_target(batch["nstep_return"], batch["nstep_discount"], next_q[n:], next_log_prob[n:], alpha)
                  if nstep else None)
            if floor:
                y1 = L.value_floor(y1, batch["mc_return"])
                yn = L.value_floor(yn, batch["mc_return"]) if nstep else None
            capped = None
            if ceiling is not None:
                capped = (y1 > ceiling).float().mean()
                y1 = L.value_ceiling(y1, ceiling)
                yn = L.value_ceiling(yn, ceiling) if nstep else None

            def critic_objective(params):
                q = ensemble_critic_apply(params, obs, action)
                l1 = L.critic_loss(q, y1, weight)
                ln = L.critic_loss(q, yn, weight) if nstep else None
                aux = {"l1": l1, "q": q} | ({"ln": ln} if nstep else {})
                return L.total_critic_loss(l1, ln, nstep_weight), aux

            critic_grads, aux = torch.func.grad(critic_objective, has_aux=True)(cp)
            l1, q = aux["l1"], aux["q"]
            adam_groups(critic_groups, cp, critic_grads, critic_state)
            for t, p in zip(tp, cp):  # Polyak: phi' <- (1 - tau) phi' + tau phi
                t.lerp_(p, tau)

            def actor_objective(params, la):
                pi_action, log_prob, pi_det = tanh_gaussian_apply(params, obs, eps[k:])
                q_pi = ensemble_critic_apply(cp, obs, pi_action).min(0).values
                per_sample = alpha * log_prob - q_pi
                l_pi = (weight * per_sample).mean()
                l_bc = None
                if bc:
                    mask = None
                    if use_q_filter:
                        mask = L.q_filter(ensemble_critic_apply(cp, obs, action).min(0).values,
                                          ensemble_critic_apply(cp, obs, pi_det.detach()).min(0).values).detach()
                    l_bc = L.bc_loss(pi_det, action, batch["is_demo"], mask)
                alpha_loss = L.entropy_loss(la, log_prob, entropy)
                total = L.total_actor_loss(l_pi, l_bc, bc_weight) + alpha_loss
                extra = {"l_bc": l_bc} if bc else {}
                return total, {"l_pi": l_pi, "alpha_loss": alpha_loss, "log_prob": log_prob, "pi_action": pi_action} | extra

            actor_grads, out = torch.func.grad(actor_objective, argnums=(0, 1), has_aux=True)(ap, log_alpha)
            l_pi, alpha_loss, log_prob, pi_action = out["l_pi"], out["alpha_loss"], out["log_prob"], out["pi_action"]
            actor_term = None
            if want_term:  # |grad_a of the per-sample actor loss|^2 (SACfD), through the critic only
                grad_a = torch.func.grad(lambda a_: -ensemble_critic_apply(cp, obs, a_).min(0).values.sum())(pi_action)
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

        return torch.compile(update, fullgraph=True, dynamic=False)

    def __call__(self, batch: dict[str, Tensor]) -> UpdateResult:
        a = self.agent
        spec = self._spec()
        if spec != self._key:
            self._fn, self._key = self._build(spec), spec
        cfg = a.cfg
        n = batch["obs"].shape[0]
        k = 2 * n if cfg.nstep else n
        act_dim = batch["action"].shape[-1]
        eps = torch.randn(k + n, act_dim, dtype=batch["obs"].dtype, device=batch["obs"].device)  # as sample_pair
        keys = ["obs", "action", "weight", "next_obs", "reward", "discount"]
        keys += ["nstep_obs", "nstep_return", "nstep_discount"] if cfg.nstep else []
        keys += ["is_demo"] if cfg.bc else []
        keys += ["mc_return"] if cfg.value_floor else []
        state = [[(ea, es, st) for _, _, _, ea, es, st in step.plan()] for step in (a._critic_step, a._actor_alpha_step)]
        with torch.no_grad():
            metrics, td_error, actor_term = self._fn(
                [p.detach() for p in a.critic.params()], [p.detach() for p in a.critic_target.params()],
                [p.detach() for p in a.actor.params()], a.log_alpha.detach(), state[0], state[1],
                {k_: batch[k_] for k_ in keys}, eps)
        return UpdateResult(metrics, td_error, actor_term)
