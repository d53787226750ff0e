"""Reward assignment: the rewards an episode's transitions are stored with.

    env    the environment's reward, unchanged (SAC, SAC+Demo, SACfD, SACBC)
    sacr2  SACR2 (paper sec. 4, Algorithm 1): a bonus b on demonstrations and on the end of
           successful agent episodes
    sqil   SQIL (Reddy et al. 2020): r = 1 on demonstrations, r = 0 on agent data

Each scheme is a function ``(episode, ...) -> Tensor[T]``; ``RewardAssigner`` picks one from the
config and is what the training loop calls on every episode, demo or agent, before n-step targets.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import torch
from torch import Tensor

from sacr2.episode import Episode, mean_length

SCHEMES = ("env", "sacr2", "sqil")


def env_rewards(episode: Episode) -> Tensor:
    return episode.reward.clone()


def sqil_rewards(episode: Episode) -> Tensor:
    """SQIL (Reddy et al. 2020, sec. 3): demonstrations r = 1, the agent's own experience r = 0."""
    return torch.full_like(episode.reward, 1.0 if episode.is_demo else 0.0)


def sacr2_rewards(episode: Episode, bonus: float, horizon: int, relabel: bool = True) -> Tensor:
    """SACR2's rewards (paper sec. 4, Algorithm 1), with N = ``horizon`` and b = ``bonus``.

    Positions, for an episode of T transitions 0..T-1 whose success came after transition
    S = ``episode.first_success`` (S = T-1 where an episode ends at its success, the paper's setting):
      demo:                       0..S-1 get b, S keeps the environment reward (S = T-1 but
                                  for a demo that holds its success to the time limit, demo.hold,
                                  whose transitions after S keep it too)
      successful agent episode:   max(0, S+1-N)..S-1 get b (the last N-1 transitions before the
                                  success; all of them when S+1 < N), the rest keep the
                                  environment reward (with task.end_on_success=false, the
                                  transitions after S keep it too: R at each solved step)
      failed agent episode, or relabel=False: unchanged
    """
    if horizon < 2:
        raise ValueError(f"SACR2's horizon N must be >= 2, got {horizon}")
    r = episode.reward.clone()
    t = len(episode)
    if episode.is_demo:
        # Algorithm 1, line 2: "set reward r = b for all non-final transitions" of the demos
        r[: t - 1 if episode.first_success is None else episode.first_success] = bonus
    elif relabel and episode.success:
        # Algorithm 1, "if episode is successful: set r = b for the last N-1 non-final transitions",
        # the final one being the success
        end = episode.first_success + 1
        r[max(0, end - horizon): end - 1] = bonus
    return r


def default_bonus(success_reward: float, horizon: int) -> float:
    """b = R / (N - 1) (paper sec. 4): a demonstration's return is then about twice a success's."""
    if horizon < 2:
        raise ValueError(f"SACR2's horizon N must be >= 2, got {horizon}")
    return success_reward / (horizon - 1)


def mean_demo_length(demos: Sequence[Episode]) -> int:
    """SACR2's N: the average length of the demonstrations (paper sec. 4), rounded."""
    return int(round(mean_length(list(demos))))


@dataclass(frozen=True)
class RewardAssigner:
    scheme: str = "env"
    bonus: float = 0.0  # SACR2's b
    relabel: bool = True  # SACR2: relabel successful agent episodes (False: paper fig. 2, bottom right)
    horizon: int = 2  # SACR2's N (>= 2)

    def __post_init__(self) -> None:
        if self.scheme not in SCHEMES:
            raise ValueError(f"reward scheme must be one of {', '.join(SCHEMES)}, got {self.scheme!r}")

    def __call__(self, episode: Episode) -> Tensor:
        if self.scheme == "sacr2":
            return sacr2_rewards(episode, self.bonus, self.horizon, self.relabel)
        if self.scheme == "sqil":
            return sqil_rewards(episode)
        return env_rewards(episode)

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any], demos: Sequence[Episode], success_reward: float) -> RewardAssigner:
        """From ``algo.rewards``: ``scheme``; ``bonus`` (a number, or 'auto' = R / (N - 1));
        ``relabel``; ``horizon`` (an int, or 'auto' = the mean demo length, or ``horizon_no_demo``
        when there are no demos)."""
        scheme = cfg.get("scheme", "env")
        if scheme != "sacr2":
            return cls(scheme=scheme)
        horizon = cfg.get("horizon", "auto")
        if horizon == "auto":
            horizon = mean_demo_length(demos) if demos else cfg.get("horizon_no_demo")
            if horizon is None:
                raise ValueError("rewards.horizon is 'auto' and there are no demos: set rewards.horizon_no_demo")
        horizon = int(horizon)
        bonus = cfg.get("bonus", "auto")
        if bonus == "auto":
            bonus = default_bonus(success_reward, horizon)
        return cls(scheme=scheme, bonus=float(bonus), relabel=bool(cfg.get("relabel", True)), horizon=horizon)
