"""Evaluation during training, as ManiSkill reports it: every ``eval.every`` env steps,
``eval.episodes`` episodes of the deterministic policy (the tanh of the mean) on an env of its own.

ManiSkill's RLPD (``examples/baselines/rlpd/train_ms3.py`` on StoneT2000/rfcl) logs
``eval/success_once`` (solved at any step; the metric its guide calls the one that matters) and
``eval/success_at_end`` (solved after the last step). In the paper's setting
(``task.end_on_success=true``) an episode ends at its success, so the two are equal.

Training's numbers do not move: the evaluation has its own env, resets it with seeds of its own
(``sacr2.seeding.eval_reset_seed``: [2**31, 2**32), apart from every training episode's and demo's
31-bit seeds), and draws from no generator of training's (the policy's mean needs no noise).
Each evaluation is a row of ``eval.csv`` and a set of ``eval/*`` scalars in the recording.
"""
from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sacr2.rollout import Rollout, rollout
from sacr2.seeding import eval_reset_seed

COLUMNS = ["env_step", "update", "episodes", "success_once", "success_at_end", "return", "length"]


@dataclass
class EvalResult:
    episodes: int
    success_once: float
    success_at_end: float
    mean_return: float
    mean_length: float
    seconds: float  # the evaluation's own wall time (its cost, reported in train.log)

    def row(self, env_step: int, update: int) -> dict[str, Any]:
        return {"env_step": env_step, "update": update, "episodes": self.episodes,
                "success_once": self.success_once, "success_at_end": self.success_at_end,
                "return": self.mean_return, "length": self.mean_length}

    def scalars(self) -> dict[str, float]:
        return {"eval/success_once": self.success_once, "eval/success_at_end": self.success_at_end,
                "eval/return": self.mean_return, "eval/length": self.mean_length}


def summarise(rollouts: list[Rollout], seconds: float) -> EvalResult:
    n = len(rollouts)
    return EvalResult(n, sum(r.success for r in rollouts) / n, sum(r.success_at_end for r in rollouts) / n,
                      sum(r.ret for r in rollouts) / n, sum(r.length for r in rollouts) / n, seconds)


class Evaluator:
    """The deterministic episodes of one evaluation, on an env built on first use."""

    def __init__(self, task: Mapping, episodes: int, seed: int, device: str) -> None:
        self.task, self.episodes, self.seed, self.device = task, int(episodes), int(seed), device
        self._env = None

    def __call__(self, agent) -> EvalResult:
        from sacr2.envs import make_env

        if self._env is None:
            self._env = make_env(self.task, num_envs=1)
        start = time.perf_counter()
        # The same reset seeds at every evaluation: each row compares one policy with the last on
        # the same episodes, as ManiSkill's eval envs do from their fixed seed.
        rollouts = [rollout(self._env, agent, eval_reset_seed(self.seed, i), int(self.task["max_episode_steps"]),
                            self.device, render=False, end_on_success=bool(self.task["end_on_success"]))
                    for i in range(self.episodes)]
        return summarise(rollouts, time.perf_counter() - start)

    def close(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None
