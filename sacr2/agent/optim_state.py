"""The state of ``torch.optim.Adam`` optimisers, laid out for the update's own Adam step.

The update (``sacr2.agent.update``) steps the parameters itself, inside one function that may be
compiled, so ``Optimizer.step`` never runs. The optimisers keep owning their state (``exp_avg``,
``exp_avg_sq``, ``step``, laid out as ``Adam(fused=True)`` lays it out), so their
``state_dict``/``load_state_dict`` and checkpoints keep working.
"""
from __future__ import annotations

import torch
from torch import Tensor

# Per (lr, betas, eps, weight_decay): (hyperparameters, indices into ``params``, params,
# exp_avgs, exp_avg_sqs, steps)
Plan = list[tuple[dict, list[int], list[Tensor], list[Tensor], list[Tensor], list[Tensor]]]


class AdamState:
    """The parameters of several ``torch.optim.Adam`` and their state tensors, grouped by hyperparameters."""

    def __init__(self, *optimizers: torch.optim.Adam) -> None:
        self.optimizers = optimizers
        self.params: list[torch.nn.Parameter] = [p for o in optimizers for g in o.param_groups for p in g["params"]]
        for opt in optimizers:
            for group in opt.param_groups:
                if group["amsgrad"] or group["maximize"] or group.get("decoupled_weight_decay", False):
                    raise ValueError("AdamState implements plain Adam only")
        self._key: tuple | None = None
        self._plan: Plan = []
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

    def plan(self) -> Plan:
        """The groups, over the optimisers' current state tensors (rebuilt if replaced)."""
        if self._current_key() != self._key:
            self._build()
        return self._plan

    def groups(self, net: list[Tensor]) -> tuple:
        """The plan's groups as (sorted hyperparameter items, indices into ``net``): the update's
        static description of which of ``net``'s tensors each Adam group steps."""
        where = {id(p): i for i, p in enumerate(net)}
        return tuple((tuple(sorted(hyper.items())), tuple(where[id(self.params[j])] for j in index))
                     for hyper, index, *_ in self.plan())

    def tensors(self) -> list[tuple[list[Tensor], list[Tensor], list[Tensor]]]:
        """Per group: (exp_avgs, exp_avg_sqs, steps), the tensors the update's Adam changes in place."""
        return [(ea, es, st) for _, _, _, ea, es, st in self.plan()]
