"""The critic's values along an agent's own episodes, by how many steps each state lies from the end.

The horizon study (docs/horizon.md) asks whether SACR2's bonus makes slow successes pay. The
rewards answer it on paper; this answers it for a trained critic: along a successful episode,
the value of a state k steps before the success should fall as k grows (each step costs a factor
gamma of the terminal reward) unless the bonus pays for the extra steps. ``python -m
sacr2.evaluate RUN_DIR values=true`` writes each episode's values and this profile.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch


@torch.no_grad()
def critic_values(agent, obs: np.ndarray, action: np.ndarray) -> np.ndarray:
    """min_i Q_i(s_t, a_t) for each step: the smaller of the twin critics, as SAC's targets use it."""
    device = next(agent.critic.parameters()).device
    q = agent.critic(torch.as_tensor(obs, device=device), torch.as_tensor(action, device=device))
    return q.min(0).values.cpu().numpy().astype(np.float64)


def profile_by_steps_to_go(values: Sequence[np.ndarray], min_episodes: int = 1) -> list[dict[str, Any]]:
    """Mean value at k = 1, 2, ... steps before the end of each episode (k = 1: the final step),
    over the episodes long enough to have such a step; rows with fewer than ``min_episodes`` are
    left out. Meant for successful episodes, whose end is the success."""
    longest = max((len(v) for v in values), default=0)
    rows = []
    for k in range(1, longest + 1):
        at_k = [float(v[-k]) for v in values if len(v) >= k]
        if len(at_k) >= min_episodes:
            rows.append({"steps_to_go": k, "mean": float(np.mean(at_k)), "episodes": len(at_k)})
    return rows


def slope(profile: Sequence[dict[str, Any]], first: int, last: int) -> float | None:
    """Least-squares change of the mean value per step farther from the end, over k in [first, last];
    None with fewer than two such rows."""
    rows = [r for r in profile if first <= r["steps_to_go"] <= last]
    if len(rows) < 2:
        return None
    k = np.array([r["steps_to_go"] for r in rows], dtype=float)
    return float(np.polyfit(k, np.array([r["mean"] for r in rows]), 1)[0])


# Near the success and farther back: the two slopes docs/pick.md compares between agents, so that
# `sacr2.evaluate values=true` prints the figures the docs quote.
SLOPE_RANGES = ((1, 10), (10, 30))


def slopes(profile: Sequence[dict[str, Any]]) -> dict[str, float | None]:
    """``slope`` over each of SLOPE_RANGES, keyed "first-last"."""
    return {f"{a}-{b}": slope(profile, a, b) for a, b in SLOPE_RANGES}
