"""Load ManiSkill trajectory files as ``Episode``s in the agent's spaces (works for any ManiSkill
task whose file was recorded with the same env id, observation and action shapes).

Observations come from the file when it holds them (``obs`` [T+1, O]), else they are recomputed
from ``env_states`` (set_state_dict, then get_obs). Rewards follow the given env's current config
(e.g. success_reward), not the one the file was recorded with: for a sparse success reward
(ReachTarget) they are success * success_reward from the recorded success flags; for any other
task the env recomputes them state by state (get_reward on each recorded state and action).
"""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import h5py
import numpy as np
import torch

from sacr2.demos.io import REQUIRED_TRAJ_KEYS, DemoFileError, episode_seed, open_h5, read_group, read_json
from sacr2.episode import Episode


def _leaves(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in tree.items():
        if isinstance(v, Mapping):
            out.update(_leaves(v, f"{prefix}{k}/"))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _index(tree: Mapping[str, Any], t: int) -> dict[str, Any]:
    """State of step t as a batch of one, the form set_state_dict takes."""
    return {k: _index(v, t) if isinstance(v, Mapping) else torch.as_tensor(v[t : t + 1]) for k, v in tree.items()}


def _env_from_file(meta: Mapping[str, Any]) -> gym.Env:
    import mani_skill.envs  # noqa: F401  (registers ManiSkill's tasks)

    from sacr2.task_registry import register_envs

    register_envs()

    info = meta["env_info"]
    kwargs = dict(info.get("env_kwargs") or {})
    kwargs.update(obs_mode="state", num_envs=1, render_mode=None)
    return gym.make(info["env_id"], max_episode_steps=info.get("max_episode_steps"), **kwargs)


def load_demos(path: Path | str, env: gym.Env | None = None, task: Mapping | None = None, *,
               limit: int | None = None) -> list[Episode]:
    """Episodes of a trajectory file, checked against ``env`` (built from ``task``, or from the
    file's own env_info when neither is given; a given env is left in the last demo's state).

    Raises DemoFileError (one line, naming the file) for a missing or corrupt file, a file of
    another env id or control mode, or arrays whose shapes do not fit the env.
    """
    path = Path(path)
    meta = read_json(path)
    own_env = env is None
    if env is None:
        if task is not None:
            from sacr2.envs import make_env

            env = make_env(task, num_envs=1)
        else:
            env = _env_from_file(meta)
    try:
        return _load(path, meta, env, limit)
    finally:
        if own_env:
            env.close()


def _load(path: Path, meta: Mapping[str, Any], env: gym.Env, limit: int | None) -> list[Episode]:
    base = env.unwrapped
    env_id = getattr(base.spec, "id", None)
    file_id = meta["env_info"]["env_id"]
    if env_id is not None and file_id != env_id:
        raise DemoFileError(path, f"recorded for env {file_id!r}, the environment is {env_id!r}")
    if base.num_envs != 1:
        raise DemoFileError(path, f"loading needs a single-env environment, got num_envs={base.num_envs}")
    obs_dim = int(base.single_observation_space.shape[-1])
    act_dim = int(base.single_action_space.shape[-1])
    ref_state = {k: tuple(v.shape[1:]) for k, v in _leaves(base.get_state_dict()).items()}

    episodes: list[Episode] = []
    with open_h5(path) as h5:
        for ep in meta["episodes"][:limit]:
            name = f"traj_{ep['episode_id']}"
            if name not in h5:
                raise DemoFileError(path, f"json lists {name}, the h5 has no such group")
            g = h5[name]
            missing = [k for k in REQUIRED_TRAJ_KEYS if k not in g]
            if missing:
                raise DemoFileError(path, f"{name} lacks {', '.join(missing)}")
            if ep.get("control_mode", base.control_mode) != base.control_mode:
                raise DemoFileError(path, f"{name} was recorded with control mode {ep['control_mode']!r}, "
                                          f"the environment uses {base.control_mode!r}")
            episodes.append(_episode(path, name, g, ep, base, obs_dim, act_dim, ref_state))
    return episodes


def _episode(path: Path, name: str, g, ep: Mapping[str, Any], base, obs_dim: int, act_dim: int,
             ref_state: Mapping[str, tuple]) -> Episode:
    actions = np.asarray(g["actions"][()], dtype=np.float32)
    if actions.ndim != 2 or actions.shape[1] != act_dim or len(actions) == 0:
        raise DemoFileError(path, f"{name} actions have shape {actions.shape}, the environment takes [T, {act_dim}]")
    T = len(actions)
    states = read_group(g["env_states"])
    leaves = _leaves(states)
    shapes = {k: tuple(v.shape[1:]) for k, v in leaves.items()}
    if shapes != dict(ref_state):
        raise DemoFileError(path, f"{name} env_states {shapes} do not match the environment's {dict(ref_state)}")
    if any(len(v) != T + 1 for v in leaves.values()):
        raise DemoFileError(path, f"{name} env_states do not have T+1 = {T + 1} entries")
    file_obs = None
    if "obs" in g and isinstance(g["obs"], h5py.Dataset):  # dict obs (other obs modes) do not fit
        file_obs = np.asarray(g["obs"][()], dtype=np.float32)
        if file_obs.shape != (T + 1, obs_dim):
            raise DemoFileError(path, f"{name} obs have shape {file_obs.shape}, the environment gives [{T + 1}, {obs_dim}]")

    reward_scale = _sparse_success_reward(base)
    if file_obs is not None and "success" in g and reward_scale is not None:
        # Fast path (~100x): a sparse success reward is a function of the recorded success flags.
        flags = np.asarray(g["success"][()], dtype=bool)
        if flags.shape != (T,):
            raise DemoFileError(path, f"{name} success has shape {flags.shape}, expected [{T}]")
        obs, rewards = file_obs, flags.astype(np.float32) * reward_scale
        fail = bool(np.asarray(g["fail"][()])[-1]) if "fail" in g else False
    else:
        obs, rewards, flags, fail = _replay_states(base, states, actions, obs_dim)
        if file_obs is not None:
            obs = file_obs
    obs_t = torch.from_numpy(obs)
    truncated = bool(np.asarray(g["truncated"][()])[-1])
    first_success = int(np.argmax(flags)) if flags.any() else None
    # A demo that went on past its success (demo.hold) ends at its time limit, not at the success.
    ended = (bool(flags[-1]) or fail) and first_success in (None, T - 1)
    return Episode(
        obs=obs_t[:-1].clone(), action=torch.from_numpy(actions), reward=torch.from_numpy(rewards),
        next_obs=obs_t[1:].clone(), terminated=ended, truncated=truncated and not ended,
        success=first_success is not None, is_demo=True, first_success=first_success,
        success_at_end=bool(flags[-1]), seed=episode_seed(ep), env_states=_to_torch(states),
    )


def _sparse_success_reward(base) -> float | None:
    """The task's success reward when its reward is exactly success * success_reward (ReachTarget)."""
    if getattr(base, "reward_mode", None) == "sparse" and hasattr(base, "success_reward"):
        return float(base.success_reward)
    return None


def _replay_states(base, states: Mapping[str, Any], actions: np.ndarray, obs_dim: int):
    """(obs [T+1, O], rewards [T], success after each step [T], fail) by setting each recorded
    state in the env."""
    from mani_skill.utils import common

    T = len(actions)
    obs = np.empty((T + 1, obs_dim), dtype=np.float32)
    rewards = np.empty(T, dtype=np.float32)
    flags = np.zeros(T, dtype=bool)
    info: dict = {}
    for t in range(T + 1):
        base.set_state_dict(_index(states, t))
        info = base.get_info()
        raw = base.get_obs(info, unflattened=True)
        obs[t] = common.flatten_state_dict(raw, use_torch=True)[0].cpu().numpy()
        if t > 0:
            action = torch.as_tensor(actions[t - 1][None], device=base.device)
            rewards[t - 1] = float(base.get_reward(obs=raw, action=action, info=info)[0])
            flags[t - 1] = bool(info["success"][0]) if "success" in info else False
    fail = bool(info["fail"][0]) if "fail" in info else False
    return obs, rewards, flags, fail


def _to_torch(tree: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _to_torch(v) if isinstance(v, Mapping) else torch.as_tensor(v) for k, v in tree.items()}
