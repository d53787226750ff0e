"""One finished episode, the unit that flows from the environment (or a demo file) into the replay.

Data flows one way: environment or demo file -> Episode -> reward assignment (SACR2) ->
transitions with n-step targets (their fields: sacr2.transition) -> replay buffers -> sampler -> losses.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from torch import Tensor


@dataclass
class Episode:
    """A whole episode of one environment, in the agent's observation and action spaces.

    ``obs[t]`` is the observation before ``action[t]``; ``next_obs[t]`` the one after it.
    Only the last step can be terminal (``terminated[-1]``) or a time-limit end (``truncated``).
    """

    obs: Tensor  # [T, O] float32
    action: Tensor  # [T, A] float32
    reward: Tensor  # [T] float32, the environment's reward
    next_obs: Tensor  # [T, O] float32
    terminated: bool  # the last step reached a terminal state (success): no bootstrap past it
    truncated: bool  # the last step hit the time limit: bootstrap through it
    success: bool  # success at any step (ManiSkill's success_once); in the paper's setting, at the last
    is_demo: bool = False
    # The index of the first transition after which the task was solved, None if never: the
    # success SACR2's relabelling and the success-length panel measure from. With
    # task.end_on_success (the paper's setting) it is the last transition of every success.
    first_success: int | None = None
    success_at_end: bool | None = None  # solved after the last transition (ManiSkill's success_at_end); None: = success
    # Where the episode came from, so it can be replayed or reset to (demos only).
    seed: int | None = None
    env_states: dict[str, Any] | None = field(default=None, repr=False)  # ManiSkill state dicts, [T+1, ...]

    def __post_init__(self) -> None:
        t = self.obs.shape[0]
        if not (self.action.shape[0] == self.reward.shape[0] == self.next_obs.shape[0] == t):
            raise ValueError(f"episode arrays disagree on length: obs {t}, action {self.action.shape[0]}, "
                             f"reward {self.reward.shape[0]}, next_obs {self.next_obs.shape[0]}")
        if self.success and self.first_success is None:  # an episode that ends at its first success
            self.first_success = t - 1
        if self.success_at_end is None:
            self.success_at_end = self.success

    def __len__(self) -> int:
        return self.obs.shape[0]

    @property
    def steps_to_success(self) -> int:
        """The transitions up to and including the first success; the length if there is none.
        A demo's length but for one that holds its success to the time limit (demo.hold)."""
        return len(self) if self.first_success is None else self.first_success + 1

    @property
    def obs_dim(self) -> int:
        return self.obs.shape[1]

    @property
    def act_dim(self) -> int:
        return self.action.shape[1]


def as_continuing(episode: Episode) -> Episode:
    """The episode as ManiSkill's setting stores it (``task.end_on_success=false``): no step is
    terminal, so its targets bootstrap through the end (a demo that ends at its success, too)."""
    if not episode.terminated:
        return episode
    return replace(episode, terminated=False, truncated=True)


def mean_length(episodes: list[Episode]) -> float:
    """The mean number of transitions per episode up to its first success (SACR2's N when the
    episodes are the demos): an episode's length where it ends at its success, or has none."""
    if not episodes:
        raise ValueError("no episodes: their mean length is undefined")
    return sum(e.steps_to_success for e in episodes) / len(episodes)
