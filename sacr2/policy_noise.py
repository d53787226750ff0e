"""The acting policy's noise, per action dimension, on a set of states.

The temperature's loss (J(alpha), Haarnoja et al. 2018b; ``losses.entropy_loss``) holds the *batch's mean* entropy at its target. With RLPD's
symmetric sampling half of each batch is demo states, so a policy can meet the target with a
tight policy on the demos and a nearly uniform one on its own states: the mean hides the split.
``python -m sacr2.evaluate RUN_DIR noise=true`` reports these figures on the evaluation's states
and on the checkpoint's demo transitions side by side (docs/learners.md, the screen's L_BC).
"""
from __future__ import annotations

from typing import Any

import torch
from torch import Tensor

from sacr2.agent.networks import TanhGaussianActor, tanh_gaussian_log_prob_terms


@torch.no_grad()
def action_noise(actor: TanhGaussianActor, obs: Tensor, samples: int = 64, seed: int = 0) -> dict[str, Any]:
    """Per action dimension, averaged over ``obs``: |tanh(mu)| (how near the mean action is to the
    bound), the spread of a = tanh(mu + sigma eps) around it (its standard deviation over
    ``samples`` draws), and the dimension's entropy share -E[log N(eps_i) - log sigma_i - log(1 - a_i^2)]
    (Monte Carlo over the same draws); ``entropy`` is their sum, the quantity J(alpha) holds at its target."""
    mu, log_std = actor(obs)
    gen = torch.Generator(device=obs.device).manual_seed(seed)
    eps = torch.randn((samples, *mu.shape), generator=gen, dtype=mu.dtype, device=mu.device)
    u = mu + log_std.exp() * eps
    gaussian, log_jacobian = tanh_gaussian_log_prob_terms(eps, log_std, u)
    share = -(gaussian - log_jacobian).mean(dim=(0, 1))
    return {
        "states": int(obs.shape[0]),
        "mean_abs": torch.tanh(mu).abs().mean(0).tolist(),
        "spread": torch.tanh(u).std(0).mean(0).tolist(),
        "entropy_share": share.tolist(),
        "entropy": float(share.sum()),
    }


def demo_observations(replay_state: dict[str, Any]) -> Tensor | None:
    """The observations of the demo transitions in a checkpoint's replay state (one buffer with an
    ``is_demo`` column, or the demo buffer of two), or None when it holds none."""
    from sacr2.replay.storage import TensorStorage

    found = []

    def visit(node: Any) -> None:
        if isinstance(node, dict) and {"capacity", "specs", "data"} <= node.keys():
            storage = TensorStorage(node["capacity"])
            storage.load_state_dict(node)
            if len(storage) and "is_demo" in storage.fields:
                rows = storage.column("is_demo")[:len(storage)] > 0.5
                found.append(storage.column("obs")[:len(storage)][rows])
        elif isinstance(node, dict):
            for child in node.values():
                visit(child)

    visit(replay_state)
    obs = torch.cat(found) if found else None
    return obs if obs is not None and len(obs) else None
