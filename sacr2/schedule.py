"""The training schedule: how many updates a run has made by a given env step.

    warm-up   ``random_steps`` random env steps, then ``pretrain_updates`` updates on the demos
    online    rounds of ``k`` env steps and ``u`` updates (paper sec. 5: k = 2, u = 1; RLPD's
              sample-efficient config k = 1, u = 16; its wall-time config k = 32, u = 16)

``updates_due`` is what the training loop pays after each collector step; ``updates_at`` is the same
schedule read backwards by the figures, which draw success against updates (on a CPU the updates
are the cost); ``updates_for`` turns a budget in env steps into the updates that spend it
(``budget=env_steps``, as the resolver ``sacr2.updates_for``). None imports torch, so the figures can
use them without it.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from omegaconf import OmegaConf


def scaled(count: float, warmup_scale: float) -> int:
    """A warm-up count (``algo.random_steps``, ``algo.pretrain_updates``) times ``budget.warmup_scale``,
    rounded as the training loop runs it."""
    return int(round(count * warmup_scale))


def _random_done(random_steps: int, num_envs: int) -> int:
    # the random phase runs whole collector steps of num_envs env steps
    return -(-int(random_steps) // int(num_envs)) * int(num_envs)


def updates_due(steps_before: int, n: int, k: int, u: int) -> int:
    """Updates owed after ``n`` more env steps, ``steps_before`` done: ``u`` for each multiple of ``k``
    env steps crossed, the same whatever the number of sub-envs n."""
    return u * ((steps_before + n) // k - steps_before // k)


def updates_at(env_steps: np.ndarray | float, *, random_steps: int, pretrain_updates: int, k: int, u: int,
               num_envs: int = 1, budget: int | None = None) -> np.ndarray:
    """Updates made before the collector step whose episodes end at ``env_steps``.

    The random phase runs whole collector steps of ``num_envs`` env steps, so it ends at
    ``random_steps`` rounded up to a multiple of ``num_envs``; the pre-training updates follow it at
    once. An episode's ``env_step`` is counted after its own step, hence the ``- num_envs``. Exact for
    one env. With several, the figures' ``env_step`` is a count of finished episodes' steps, not of
    the clock, so the value is off by at most the steps of the episodes still in flight.
    ``budget``: the online updates (``budget.updates``), where the run stops updating."""
    t = np.asarray(env_steps, dtype=np.int64)
    random_done = _random_done(random_steps, num_envs)
    online = np.maximum(t - num_envs - random_done, 0)   # online env steps before that collector step
    paid = u * (online // k)
    if budget is not None:
        paid = np.minimum(paid, int(budget))
    return np.where(t > random_done, pretrain_updates + paid, 0)


def updates_for(env_steps: int, *, random_steps: int, k: int, u: int, num_envs: int = 1) -> int:
    """The online updates (``budget.updates``) after which a run has taken ``env_steps`` env steps:
    the random phase (``random_steps`` rounded up to whole collector steps, as ``updates_at``), then
    ``u`` updates per ``k`` env steps. The same budget in env steps gives each learner the updates
    of its own pace: 261000 is the paper's 130000 at k = 2 after 1000 random steps, and 256000 at
    k = 1 after RLPD's 5000. 0 or less when the random phase alone spends the budget."""
    random_done = _random_done(random_steps, num_envs)
    return int(u) * ((int(env_steps) - random_done) // int(k))


def updates_for_config(env_steps: int, random_steps: int, warmup_scale: float, k: int, u: int,
                       num_envs: int) -> int:
    """``updates_for`` from a config's values, in the order conf/budget/env_steps.yaml passes them,
    the warm-up scaled. sacr2.config refuses a budget the random phase spends before this is read."""
    return updates_for(env_steps, random_steps=scaled(random_steps, warmup_scale), k=k, u=u, num_envs=num_envs)


# conf/budget/env_steps.yaml: budget.updates: ${sacr2.updates_for:${budget.env_steps},...}
OmegaConf.register_new_resolver("sacr2.updates_for", updates_for_config, replace=True)


def schedule_of(flat: Mapping[str, Any]) -> dict[str, int]:
    """``updates_at``'s keyword arguments from a run's flattened config, with the warm-up scaled by
    ``budget.warmup_scale`` as the training loop scales it."""
    scale = float(flat.get("budget.warmup_scale", 1.0))
    return {"random_steps": scaled(int(flat["algo.random_steps"]), scale),
            "pretrain_updates": scaled(int(flat["algo.pretrain_updates"]), scale),
            "k": int(flat["algo.env_steps_per_update"]), "u": int(flat["algo.updates_per_round"]),
            "num_envs": int(flat.get("task.num_envs", 1)), "budget": int(flat["budget.updates"])}
