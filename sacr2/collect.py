"""Steps the environment and stages each sub-environment's steps until its episode ends.

The paper's Algorithm 1 relabels an episode only once it has ended, so every transition waits in
this staging area and enters the replay as part of a whole ``Episode``. With ``num_envs`` > 1 the
sub-environments run in lockstep but their episodes end at different steps: each has its own
staging row, its own episode index and its own reset, so every episode is exactly the one a
single environment would produce for the same seed and actions.

Two settings (``task.end_on_success``): the paper's, where an episode ends at its first success
(the env's termination), and ManiSkill's (its ``CPUGymWrapper(ignore_terminations=True)``), where
termination is ignored and every episode runs to its time limit; there an episode's ``success`` is
success at any step (ManiSkill's success_once) and ``success_at_end`` the success after its last.
"""
from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable, Mapping
from typing import Any

import torch
from torch import Tensor

from sacr2.envs import can_step_one, obs_act_dims, set_elapsed_steps, step_one
from sacr2.episode import Episode

# start_hook(env, k, env_idx) -> observations of the reset ([N, O], as env.reset returns) or None
StartHook = Callable[[Any, int, int], Tensor | None]

STATE_VERSION = 1


class EpisodeCollector:
    """Per-environment episode bookkeeping for a batched env (``sacr2.envs.make_env``).

    Episode numbering: ``k`` counts episodes started, over all sub-envs, in a fixed order: the
    first N are sub-envs 0..N-1, later ones in sub-env index order within the step at which their
    predecessors ended. Episode ``k`` is reset with seed ``episode_seed(k)``, so targets depend on
    the run's seed alone; ``start_hook(env, k, env_idx)``, when given, may start it elsewhere
    (reset to a demo state: reset only sub-env ``env_idx``) and returns the observations of that
    reset, or None for the plain seeded reset. (A two-argument ``start_hook(env, k)``, the old
    form, is still accepted with ``num_envs == 1``.)
    """

    def __init__(self, env, episode_seed: Callable[[int], int], start_hook: StartHook | None = None,
                 end_on_success: bool = True) -> None:
        self.env = env
        self.end_on_success = end_on_success
        base = env.unwrapped
        self.num_envs = int(base.num_envs)
        self.device = torch.device(base.device)
        self.obs_dim, self.act_dim = obs_act_dims(env)
        self.episode_seed = episode_seed
        self.start_hook = start_hook
        self._hook_takes_idx = start_hook is not None and _positional_arity(start_hook) >= 3
        if start_hook is not None and not self._hook_takes_idx and self.num_envs > 1:
            raise TypeError("with num_envs > 1, start_hook must take (env, k, env_idx)")
        self.episodes_started = 0
        self.episode_index: list[int] = [-1] * self.num_envs  # k of each sub-env's current episode
        self.obs: Tensor | None = None  # [N, O], what the agent acts on next; None before the start
        # Staging, one row per sub-env: obs_buf[i, t] is the observation before its t-th staged
        # action (obs_buf[i, length[i]] is its current one), act_buf / rew_buf its t-th action / reward.
        n = self.num_envs
        self._length: list[int] = [0] * n  # plain ints: read on every step, no tensor ops
        self._first_success: list[int] = [-1] * n  # staged index of each sub-env's first success (-1: none yet)
        self._cap = 0
        self._obs_buf = torch.zeros(n, 1, self.obs_dim)
        self._act_buf = torch.zeros(n, 0, self.act_dim)
        self._rew_buf = torch.zeros(n, 0)
        self._reserve(_time_limit(env) or 128)

    # -- staging -----------------------------------------------------------------------------------
    def _reserve(self, steps: int) -> None:
        """Room for ``steps`` staged steps per sub-env (grows by doubling, keeping the contents)."""
        if steps <= self._cap:
            return
        cap = max(steps, 2 * self._cap)
        n = self.num_envs
        obs, act, rew = torch.zeros(n, cap + 1, self.obs_dim), torch.zeros(n, cap, self.act_dim), torch.zeros(n, cap)
        obs[:, : self._cap + 1] = self._obs_buf
        act[:, : self._cap] = self._act_buf
        rew[:, : self._cap] = self._rew_buf
        self._obs_buf, self._act_buf, self._rew_buf, self._cap = obs, act, rew, cap

    @property
    def at_boundary(self) -> bool:
        """No sub-env has a half-staged episode (each has just been reset, or none has started)."""
        return self.obs is None or not any(self._length)

    @property
    def steps_in_episode(self) -> int:
        """Staged (not yet finished) steps, summed over the sub-envs."""
        return sum(self._length)

    # -- starting episodes ---------------------------------------------------------------------------
    def _begin(self, i: int, k: int) -> Tensor:
        """Reset sub-env ``i`` for episode ``k``; its first observation [O] (CPU float32)."""
        obs = None
        if self.start_hook is not None:
            obs = self.start_hook(self.env, k, i) if self._hook_takes_idx else self.start_hook(self.env, k)
        if obs is None:
            if self.num_envs == 1:  # a plain reset, exactly as a single env is reset
                obs, _ = self.env.reset(seed=self.episode_seed(k))
            else:  # a partial reset; it returns every sub-env's observation
                env_idx = torch.tensor([i], device=self.device)
                obs, _ = self.env.reset(seed=self.episode_seed(k), options={"env_idx": env_idx})
        obs = torch.as_tensor(obs)
        return (obs[i] if obs.ndim == 2 else obs).float().cpu().clone()

    def _start(self, i: int) -> None:
        k = self.episodes_started
        self.episodes_started += 1
        self.episode_index[i] = k
        first = self._begin(i, k)
        self._length[i] = 0
        self._first_success[i] = -1
        self._obs_buf[i, 0] = first
        self.obs[i] = first

    def current_obs(self) -> Tensor:
        """[N, O] observations to act on, starting the first episodes if none has started."""
        if self.obs is None:
            self.obs = torch.zeros(self.num_envs, self.obs_dim)
            for i in range(self.num_envs):
                self._start(i)
        return self.obs

    # -- stepping ------------------------------------------------------------------------------------
    def step(self, actions: Tensor) -> list[Episode]:
        """Advance every sub-env one step; return the episodes that just ended, in sub-env order."""
        self.current_obs()
        n = self.num_envs
        actions = torch.as_tensor(actions)
        if tuple(actions.shape) != (n, self.act_dim):
            raise ValueError(f"actions must have shape {(n, self.act_dim)}, got {tuple(actions.shape)}")
        next_obs, reward, terminated, truncated, info = self.env.step(actions.to(self.device))
        next_obs = _host(next_obs, torch.float32).reshape(n, self.obs_dim)
        reward = _host(reward, torch.float32).reshape(n)
        term = _host(terminated, torch.bool).reshape(n)
        trunc = _host(truncated, torch.bool).reshape(n)
        if "success" not in info:  # both settings read it: at an episode's end, or at every step
            from sacr2.config import ConfigError

            setting = ("counts success at every step" if not self.end_on_success
                       else "ends an episode at its success")
            raise ConfigError(f"task.end_on_success={str(self.end_on_success).lower()} {setting}, and this "
                              "task reports none (its step info has no 'success'): use a task that reports it")
        success = None
        if not self.end_on_success:
            success = _host(info["success"], torch.bool).reshape(n)
            term = torch.zeros_like(term)  # ManiSkill's ignore_terminations: only the time limit ends an episode
        ended = term | trunc

        lengths = self._length
        self._reserve(max(lengths) + 1)
        actions = _host(actions.detach(), torch.float32)
        for i, t in enumerate(lengths):  # basic indexing: a few microseconds a row
            self._act_buf[i, t] = actions[i]
            self._rew_buf[i, t] = reward[i]
            self._obs_buf[i, t + 1] = next_obs[i]
            lengths[i] = t + 1
        if success is not None:
            for i in success.nonzero().flatten().tolist():
                if self._first_success[i] < 0:
                    self._first_success[i] = lengths[i] - 1
        self.obs = next_obs.clone()  # our own copy: sub-envs that restart overwrite their row

        if not ended.any():
            return []
        done = ended.nonzero().flatten().tolist()
        if success is None:
            success = _host(info["success"], torch.bool).reshape(n)
        episodes = [self._finish(i, bool(term[i]), bool(trunc[i]), bool(success[i])) for i in done]
        for i in done:  # episode numbers are handed out in sub-env order
            self._start(i)
        return episodes

    def _finish(self, i: int, term: bool, trunc: bool, success_now: bool) -> Episode:
        """``success_now``: solved after the last step (the end's own success)."""
        T = self._length[i]
        first = self._first_success[i]
        if self.end_on_success:  # the episode ended at its success, or never had one
            first = T - 1 if success_now else -1
        return Episode(
            obs=self._obs_buf[i, :T].clone(), action=self._act_buf[i, :T].clone(),
            reward=self._rew_buf[i, :T].clone(), next_obs=self._obs_buf[i, 1 : T + 1].clone(),
            terminated=term, truncated=trunc and not term, success=first >= 0,
            first_success=first if first >= 0 else None, success_at_end=success_now,
        )

    # -- checkpoints at any step ---------------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        """Everything in flight: counters, each sub-env's episode index, staged steps and current
        observation, and the simulator's state (ManiSkill state dicts and time-limit counters)."""
        state: dict[str, Any] = {
            "version": STATE_VERSION, "num_envs": self.num_envs, "episodes_started": self.episodes_started,
            "episode_index": list(self.episode_index), "started": self.obs is not None,
        }
        if self.obs is not None:
            base = self.env.unwrapped
            state["staged"] = [
                {"obs": self._obs_buf[i, : L + 1].clone(), "action": self._act_buf[i, :L].clone(),
                 "reward": self._rew_buf[i, :L].clone(), "first_success": self._first_success[i]}
                for i, L in enumerate(self._length)
            ]
            state["obs"] = self.obs.clone()
            state["sim_state"] = _tree_cpu(base.get_state_dict())
            state["elapsed_steps"] = torch.as_tensor(base.elapsed_steps).cpu().clone()
        return state

    def load_state_dict(self, state: Mapping[str, Any], replay: bool | None = None) -> list[int]:
        """Continue from ``state_dict()``; returns the sub-envs restored from the simulator state.

        Each sub-env first starts its current episode again, exactly as it was started (seeded
        reset or ``start_hook`` with the same ``k``). Then, with ``replay`` (the default where one
        sub-env can be stepped alone, i.e. the CPU simulation), its staged actions are stepped
        again and must reproduce the staged observations and rewards bit for bit: the
        continuation is then exactly the uninterrupted run. Otherwise (GPU simulation, or a replay
        that does not reproduce, e.g. another PhysX build) the saved ManiSkill state and
        time-limit counter are set: PhysX keeps internal state beyond that (setting an
        articulation's qpos to its own value perturbs later steps at float rounding, ~1e-6 after
        200 steps), so that continuation is close but not bit-exact.
        """
        if state.get("version") != STATE_VERSION:
            raise ValueError(f"collector state version {state.get('version')!r}, expected {STATE_VERSION}")
        if int(state["num_envs"]) != self.num_envs:
            raise ValueError(f"collector state has {state['num_envs']} sub-envs, this env has {self.num_envs}")
        self.episodes_started = int(state["episodes_started"])
        self.episode_index = [int(k) for k in state["episode_index"]]
        self._length = [0] * self.num_envs
        self._first_success = [-1] * self.num_envs
        if not state["started"]:
            self.obs = None
            return []
        staged = state["staged"]
        self._reserve(max(len(s["action"]) for s in staged) + 1)
        for i, s in enumerate(staged):
            L = len(s["action"])
            self._length[i] = L
            self._obs_buf[i, : L + 1] = s["obs"]
            self._act_buf[i, :L] = s["action"]
            self._rew_buf[i, :L] = s["reward"]
            # a checkpoint from before the key: in the paper's setting a staged step is never a success
            self._first_success[i] = int(s.get("first_success", -1))
        self.obs = torch.as_tensor(state["obs"]).float().clone()

        if replay is None:
            replay = can_step_one(self.env)
        if replay:
            not_replayed = [i for i in range(self.num_envs) if not self._replay(i)]
        else:
            for i in range(self.num_envs):
                self._begin(i, self.episode_index[i])  # controllers reset, as at a real start
            not_replayed = list(range(self.num_envs))
        if not_replayed:
            self._set_sim_state(not_replayed, state["sim_state"], state["elapsed_steps"])
            if replay:
                warnings.warn(f"sub-envs {not_replayed}: replaying the staged steps did not reproduce them; "
                              "their saved simulator state is set instead (a close, not bit-exact, continuation)",
                              RuntimeWarning, stacklevel=2)
        return not_replayed

    def _replay(self, i: int) -> bool:
        """Start sub-env ``i``'s episode again and step its staged actions; True if bit-exact."""
        if not torch.equal(self._begin(i, self.episode_index[i]), self._obs_buf[i, 0]):
            return False
        for t in range(self._length[i]):
            obs, reward, term, trunc, _ = step_one(self.env, i, self._act_buf[i, t])
            if ((term and self.end_on_success) or trunc or reward != float(self._rew_buf[i, t])
                    or not torch.equal(torch.as_tensor(obs).float().cpu(), self._obs_buf[i, t + 1])):
                return False
        return True

    def _set_sim_state(self, env_idx: list[int], sim_state: Mapping, elapsed: Tensor) -> None:
        base = self.env.unwrapped
        rows = torch.tensor(env_idx)
        part = _tree_map(sim_state, lambda x: x[rows].to(self.device))
        base.set_state_dict(part, env_idx=torch.tensor(env_idx, device=self.device))
        set_elapsed_steps(self.env, torch.as_tensor(elapsed)[rows], env_idx)


def _host(x, dtype: torch.dtype) -> Tensor:
    """``x`` as a CPU tensor of ``dtype``, without a copy when it already is one (the common case)."""
    x = torch.as_tensor(x)
    if x.dtype != dtype:
        x = x.to(dtype)
    return x if x.device.type == "cpu" else x.cpu()


def _positional_arity(fn: Callable) -> int:
    try:
        params = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return 3
    if any(p.kind is p.VAR_POSITIONAL for p in params):
        return 3
    return sum(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in params)


def _time_limit(env) -> int | None:
    """The env's time limit, to size the staging rows (they grow if it is exceeded)."""
    limit = getattr(env.unwrapped, "max_episode_steps", None)
    if limit is None:
        spec = getattr(env, "spec", None)
        limit = getattr(spec, "max_episode_steps", None)
    return int(limit) if limit else None


def _tree_map(tree: Mapping, fn: Callable[[Tensor], Tensor]) -> dict:
    return {k: _tree_map(v, fn) if isinstance(v, Mapping) else fn(torch.as_tensor(v)) for k, v in tree.items()}


def _tree_cpu(tree: Mapping) -> dict:
    return _tree_map(tree, lambda x: x.detach().cpu().clone())
