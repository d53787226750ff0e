"""An episode's transitions with their 1-step and n-step targets (the fields of
``sacr2.transition.TRANSITION_FIELDS``), so that the losses need no episode logic.

For transition t of an episode of T, with m = min(n, T - t) steps to the window's end:
    discount[t]       = gamma * (1 - terminal[t])
    nstep_return[t]   = sum_{k<m} gamma^k r[t+k]
    nstep_obs[t]      = next_obs[t+m-1]                     (the observation m steps ahead)
    nstep_discount[t] = gamma^m * (1 - terminal within t..t+m-1)
    mc_return[t]      = sum_{k<T-t} gamma^k r[t+k] when the episode ended terminal or succeeded, else -inf
Only the last step can be terminal: past a terminal state there is nothing to bootstrap from; a
time-limit truncation is not terminal, so targets bootstrap through it (Pardo et al. 2018). An
episode shorter than n, or the tail of any episode, simply has m < n.

With ``task.end_on_success=false`` (ManiSkill's setting) nothing is terminal: the n-step window
runs across the success step, and a success is cut by the time limit, not ended. Its observed
return to go is then a lower bound of the return (the steps past the limit pay a sparse reward,
>= 0), which is all the value floor needs of ``mc_return``.
"""
from __future__ import annotations

import torch
from torch import Tensor

from sacr2.episode import Episode
from sacr2.transition import as_transitions


def episode_transitions(episode: Episode, rewards: Tensor, gamma: float, n: int) -> dict[str, Tensor]:
    """Vectorised over t (a Python loop over k < n only). ``rewards`` come from reward assignment."""
    t_len = len(episode)
    if rewards.shape != (t_len,):
        raise ValueError(f"rewards of shape {tuple(rewards.shape)} for an episode of {t_len} transitions")
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    device = episode.obs.device
    rewards = rewards.to(device, torch.float32)
    t = torch.arange(t_len, device=device)
    m = torch.clamp(t_len - t, max=n)  # steps in each window
    terminal = torch.zeros(t_len, device=device)
    if episode.terminated:
        terminal[-1] = 1.0
    padded = torch.cat([rewards, rewards.new_zeros(n)])  # zeros past the end: the sum stops at m
    nstep_return = torch.zeros(t_len, device=device)
    for k in range(n):
        nstep_return += gamma ** k * padded[k:k + t_len]
    # The discounted return to go G_t = gamma^-t sum_{k>=t} gamma^k r_k, in float64 so that gamma^t
    # keeps its precision however long the episode: the return itself when the episode ended in a
    # terminal state; a lower bound of it for a success the time limit cut (the steps never taken
    # pay >= 0); unknown for a failure the time limit cut.
    if episode.terminated or episode.success:
        scale = torch.pow(torch.tensor(gamma, dtype=torch.float64, device=device), t.to(torch.float64))
        to_go = (rewards.double() * scale).flip(0).cumsum(0).flip(0)
        mc_return = (to_go / scale).to(torch.float32)
    else:
        mc_return = torch.full((t_len,), float("-inf"), device=device)
    # the window t..t+m-1 holds the terminal step exactly when it reaches the episode's end
    terminal_in_window = terminal[-1] * (t + m == t_len)
    return as_transitions({
        "obs": episode.obs,
        "action": episode.action,
        "reward": rewards,
        "next_obs": episode.next_obs,
        "discount": gamma * (1.0 - terminal),
        "nstep_return": nstep_return,
        "nstep_obs": episode.next_obs[t + m - 1],
        "nstep_discount": torch.pow(gamma, m.to(torch.float32)) * (1.0 - terminal_in_window),
        "is_demo": torch.full((t_len,), episode.is_demo, device=device),
        "mc_return": mc_return,
    })
