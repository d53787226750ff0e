"""Environment factory: one place that turns a task config (conf/task/*.yaml) into a ManiSkill env.

``make_env(task, num_envs=N)`` returns one *batched* interface whatever the backend, the one of a
ManiSkill env made by ``gym.make`` (what ``EpisodeCollector`` drives):

* ``reset(seed=..., options={"env_idx": [...], ...})`` resets the listed sub-envs (all by default)
  and returns the observations of all of them, torch ``[N, O]``; ``step(actions[N, A])`` returns
  torch ``obs [N, O]``, ``reward [N]``, ``terminated [N]``, ``truncated [N]`` and an info dict with
  ``success [N]``. There is never an automatic reset: an ended sub-env waits for its own reset.
* ``unwrapped`` has ``num_envs``, ``device``, ``single_observation_space``,
  ``single_action_space``, ``elapsed_steps`` (the time limit's counter), ``get_obs()``,
  ``get_state_dict()`` / ``set_state_dict(state, env_idx)`` (``[N, ...]`` trees).

Which object that is:

* ``num_envs == 1``: the ManiSkill env itself, exactly as before.
* ``sim_backend: physx_cuda`` (any N): ManiSkill's batched GPU simulation; partial resets through
  ``options["env_idx"]``.
* ``sim_backend: physx_cpu`` and N > 1: ManiSkill simulates one env per process, so
  :class:`CPUVectorEnv` runs N single-env ManiSkill simulations in worker processes (a gymnasium
  ``AsyncVectorEnv`` of ``CPUGymWrapper``-wrapped envs, autoreset disabled) behind the interface
  above. Each worker's simulation is bit-for-bit the one ``make_env(task, num_envs=1)`` gives for
  the same resets and actions.
"""
from __future__ import annotations

import functools
import inspect
import logging
import os
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
import torch

from sacr2.task_registry import TASKS_PACKAGE, register_envs

# Task-config keys forwarded to the task's constructor when it takes them (all optional; the task
# keeps its defaults). A ManiSkill task that does not take them (PickCube-v1) gets the two general
# ones another way: success_reward by scaling its sparse reward (scale_success_reward), render_size
# as ManiSkill's human-camera override. The others describe one task: set for another, an error.
TASK_KWARGS = ("target_radius", "target_low", "target_high", "success_reward", "render_size")

CPU_SIM_BACKENDS = ("physx_cpu", "cpu")
GPU_SIM_BACKENDS = ("physx_cuda", "cuda", "gpu")


class UnknownTaskError(ValueError):
    """The task id is not a registered ManiSkill environment."""


def _plain(value: Any) -> Any:
    """OmegaConf containers -> plain Python, so env kwargs are JSON-able (ManiSkill stores them)."""
    try:
        from omegaconf import DictConfig, ListConfig, OmegaConf
    except ImportError:  # pragma: no cover - omegaconf is a dependency
        return value
    if isinstance(value, (DictConfig, ListConfig)):
        return OmegaConf.to_container(value, resolve=True)
    return value


@functools.cache
def _parameters(env_id: str) -> frozenset[str]:
    """The parameter names of the registered task's constructor."""
    from mani_skill.utils.registration import REGISTERED_ENVS

    return frozenset(inspect.signature(REGISTERED_ENVS[env_id].cls.__init__).parameters)


def _takes(env_id: str, name: str) -> bool:
    return name in _parameters(env_id)


def task_env_kwargs(task: Mapping) -> dict[str, Any]:
    """The constructor kwargs of a task config's task-specific keys (see :data:`TASK_KWARGS`);
    ``success_reward`` for a task whose constructor lacks it is applied by :func:`_gym_make`."""
    env_id = str(task["id"])
    out: dict[str, Any] = {}
    for key in TASK_KWARGS:
        if key not in task or task[key] is None:
            continue
        value = _plain(task[key])
        if _takes(env_id, key) or key == "success_reward":
            out[key] = value
        elif key == "render_size":
            out["human_render_camera_configs"] = {"width": int(value), "height": int(value)}
        else:
            from sacr2.config import ConfigError

            raise ConfigError(f"task.{key}: {env_id} has no such parameter")
    return out


def scale_success_reward(base, success_reward: float) -> None:
    """Make a ManiSkill task's sparse reward ``success * success_reward`` (the paper's +100, sec. 5).

    ManiSkill's own sparse reward is +1 on success, -1 on failure, 0 otherwise
    (``BaseEnv.compute_sparse_reward``); the paper's has no penalty. Set on the instance, so that
    every consumer of the env's reward (the training loop, RecordEpisode, the demo loader) sees it,
    and ``success_reward`` is an attribute as on a task that takes it."""

    def compute_sparse_reward(obs: Any, action: Any, info: dict) -> torch.Tensor:
        return info["success"].to(torch.float32) * base.success_reward

    base.success_reward = float(success_reward)
    base.compute_sparse_reward = compute_sparse_reward


# -- ManiSkill's log ------------------------------------------------------------------------------
# RecordEpisode asks git for ManiSkill's commit (for the trajectory's metadata); a pip-installed
# ManiSkill has none and says so on every recording. That one message is noise; all others pass.
_NOISE = ("mani_skill is not installed with git.",)


class _DropNoise(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        return record.getMessage() not in _NOISE


def quiet_maniskill() -> None:
    """Drop ManiSkill's known noise messages from its logger (idempotent); real warnings pass."""
    from mani_skill.utils.logging_utils import logger  # the logger is named "mani_skill " (sic)

    if not any(isinstance(f, _DropNoise) for f in logger.filters):
        logger.addFilter(_DropNoise())


# -- backends -------------------------------------------------------------------------------------
def resolve_backends(task: Mapping, num_envs: int) -> tuple[str, str]:
    """(sim_backend, render_backend) for this machine.

    ManiSkill's default render backend is "sapien_cuda"; without CUDA it warns and falls back to
    the CPU renderer, so ask for the CPU renderer directly when torch sees no CUDA device
    (``task.render_backend``, when present, wins). GPU simulation without CUDA is an error here,
    not a crash inside PhysX.
    """
    cuda = torch.cuda.is_available()
    sim = str(task.get("sim_backend", "physx_cpu"))
    if sim == "auto":
        sim = "physx_cuda" if (cuda and num_envs > 1) else "physx_cpu"
    if sim in GPU_SIM_BACKENDS and not cuda:
        raise ValueError(f"task.sim_backend={sim} needs a CUDA device and torch sees none: use physx_cpu")
    if sim not in CPU_SIM_BACKENDS + GPU_SIM_BACKENDS:
        raise ValueError(f"task.sim_backend={sim} is invalid: expected physx_cpu or physx_cuda")
    render = task.get("render_backend")
    render = str(render) if render else ("gpu" if cuda else "cpu")
    return sim, render


def _gym_make(kwargs: dict[str, Any]) -> gym.Env:
    """``gym.make`` of a registered ManiSkill task (registering ours and ManiSkill's first)."""
    import mani_skill.envs  # noqa: F401  (registers ManiSkill's own tasks)

    register_envs()

    quiet_maniskill()
    kwargs = dict(kwargs)
    env_id = kwargs.pop("id")
    success_reward = None if _takes(env_id, "success_reward") else kwargs.pop("success_reward", None)
    env = gym.make(env_id, **kwargs)
    if success_reward is not None:
        scale_success_reward(env.unwrapped, success_reward)
    return env


def make_env(task: Mapping, *, render: bool = False, num_envs: int | None = None,
             seed: int | None = None):
    """Build the env a task config describes (keys of conf/task/reach.yaml); see the module doc.

    ``num_envs`` overrides ``task["num_envs"]``; ``seed``, when given, makes a first seeded reset
    so the env's RNG is defined before the caller's first ``reset()`` (sub-env i of a CPU vector
    env gets ``seed + i``).
    """
    import mani_skill.envs  # noqa: F401
    from mani_skill.utils.registration import REGISTERED_ENVS

    register_envs()

    env_id = str(task["id"])
    if env_id not in REGISTERED_ENVS:
        choices = ", ".join(sorted(REGISTERED_ENVS))
        raise UnknownTaskError(f"unknown task id {env_id!r}; registered ManiSkill envs: {choices}")
    n = int(num_envs if num_envs is not None else task.get("num_envs", 1))
    if n < 1:
        raise ValueError(f"num_envs={n} is invalid: expected a positive integer")
    sim_backend, render_backend = resolve_backends(task, n)
    kwargs = dict(
        id=env_id,
        obs_mode="state",
        control_mode=str(task["control_mode"]),
        robot_uids=str(task["robot"]),
        sim_backend=sim_backend,
        render_backend=render_backend,
        num_envs=n,
        render_mode="rgb_array" if render else None,
        max_episode_steps=int(task["max_episode_steps"]),
        **task_env_kwargs(task),
    )
    if task.get("reward_mode"):    # else the task's own default (ReachTarget's is sparse)
        kwargs["reward_mode"] = str(task["reward_mode"])
    if n > 1 and sim_backend in CPU_SIM_BACKENDS:
        if render:
            raise ValueError("render=True needs num_envs=1 on the CPU simulation (rollouts use their own env)")
        env = CPUVectorEnv({**kwargs, "num_envs": 1}, n)
    else:
        env = _gym_make(kwargs)
    if seed is not None:
        env.reset(seed=seed)
    return env


def obs_act_dims(env) -> tuple[int, int]:
    """(observation dim, action dim) of one sub-environment, ignoring the batch dimension."""
    obs_space = getattr(env.unwrapped, "single_observation_space", env.observation_space)
    act_space = getattr(env.unwrapped, "single_action_space", env.action_space)
    return int(obs_space.shape[-1]), int(act_space.shape[-1])


# -- per-sub-env operations the collector needs beyond reset/step ---------------------------------
def set_elapsed_steps(env, values: torch.Tensor, env_idx: Sequence[int] | None = None) -> None:
    """Set the time limit's step counters of sub-envs ``env_idx`` (all by default)."""
    base = env.unwrapped
    if isinstance(base, CPUVectorEnv):
        base.set_elapsed_steps(values, env_idx)
        return
    idx = slice(None) if env_idx is None else torch.as_tensor(list(env_idx), device=base.device)
    base._elapsed_steps[idx] = torch.as_tensor(values, device=base.device).to(base._elapsed_steps.dtype)


def can_step_one(env) -> bool:
    """Whether one sub-env can be stepped alone (CPU simulation): what an exact replay needs."""
    base = env.unwrapped
    return isinstance(base, CPUVectorEnv) or base.num_envs == 1


def step_one(env, i: int, action: torch.Tensor) -> tuple[torch.Tensor, float, bool, bool, bool]:
    """Step sub-env ``i`` alone: (obs [O], reward, terminated, truncated, success)."""
    base = env.unwrapped
    if isinstance(base, CPUVectorEnv):
        return base.step_one(i, action)
    if base.num_envs != 1:
        raise RuntimeError("a batched GPU simulation steps all its sub-envs together")
    obs, reward, term, trunc, info = env.step(torch.as_tensor(action).reshape(1, -1))
    return (obs[0], float(torch.as_tensor(reward).reshape(-1)[0]), bool(term.reshape(-1)[0]),
            bool(trunc.reshape(-1)[0]), bool(info["success"].reshape(-1)[0]))


# -- the CPU vector env ---------------------------------------------------------------------------
def _rows(tree: Any, j: int, b: int) -> Any:
    """Row ``j`` (kept as a batch of one) of every array leaf whose leading dimension is ``b``: the
    per-env part of batched reset options (``target_pos [b, 3]``, ``reset_to_env_states``)."""
    if isinstance(tree, Mapping):
        return {k: _rows(v, j, b) for k, v in tree.items()}
    if isinstance(tree, (torch.Tensor, np.ndarray)) and tree.ndim >= 1 and tree.shape[0] == b:
        return tree[j:j + 1]
    return tree


def _cat(trees: list[Any]) -> Any:
    if isinstance(trees[0], Mapping):
        return {k: _cat([t[k] for t in trees]) for k in trees[0]}
    return torch.cat([torch.as_tensor(t) for t in trees])


# Workers must not be forked from a process that may hold a Vulkan device (SAPIEN), so they start
# from a fresh interpreter. A forkserver that has imported these once makes each start cheap
# (~0.5 s instead of ~5 s of imports); the modules only register envs, they open no device.
_WORKER_PRELOAD = ["torch", "mani_skill.envs", "mani_skill.utils.wrappers.gymnasium", TASKS_PACKAGE, "sacr2.envs"]


def _worker_context() -> str:
    import multiprocessing as mp

    if "forkserver" not in mp.get_all_start_methods():
        return "spawn"
    # Takes effect when this process starts its forkserver (the first time one is used).
    mp.get_context("forkserver").set_forkserver_preload(_WORKER_PRELOAD)
    return "forkserver"


def _make_worker_env(kwargs: dict[str, Any], index: int, parent_pid: int) -> gym.Env:
    """Runs in a worker process: one ManiSkill CPU env with the plain gymnasium interface."""
    from mani_skill.utils.wrappers.gymnasium import CPUGymWrapper

    if os.getpid() != parent_pid:  # AsyncVectorEnv also makes one in the parent, for its spaces
        torch.set_num_threads(1)  # one core per simulation
    return _Worker(CPUGymWrapper(_gym_make(kwargs)), index)


class _Worker(gym.Wrapper):
    """A worker's env. ``scatter(op, per_env)`` runs ``op`` with this worker's entry of
    ``per_env`` (skipped where it is None): AsyncVectorEnv sends every worker the same call, this
    is how each gets its own arguments."""

    def __init__(self, env: gym.Env, index: int) -> None:
        super().__init__(env)
        self.index = index

    def scatter(self, op: str, per_env: Sequence[dict | None]) -> Any:
        kwargs = per_env[self.index]
        return None if kwargs is None else getattr(self, f"_op_{op}")(**kwargs)

    def _op_step(self, action) -> tuple:
        obs, reward, term, trunc, info = self.env.step(action)
        return obs, float(reward), bool(term), bool(trunc), bool(info["success"])

    def _op_get_obs(self) -> np.ndarray:
        return self.env.unwrapped.get_obs()[0].numpy()

    def _op_get_state_dict(self) -> dict:
        return self.env.unwrapped.get_state_dict()

    def _op_set_state_dict(self, state) -> None:
        self.env.unwrapped.set_state_dict(state)

    def _op_elapsed_steps(self) -> int:
        return int(self.env.unwrapped.elapsed_steps[0])

    def _op_set_elapsed_steps(self, value: int) -> None:
        self.env.unwrapped._elapsed_steps[:] = int(value)


class CPUVectorEnv:
    """N single-env ManiSkill CPU simulations in worker processes, behind the batched interface of
    a ManiSkill GPU env (see the module doc): torch tensors ``[N, ...]``, partial resets through
    ``options["env_idx"]``, no automatic reset.

    Reset seeds: ``seed`` is None, one int per reset sub-env (a list aligned with ``env_idx``), or
    one int (sub-env ``env_idx[j]`` gets ``seed + j``). Array options with a leading dimension equal
    to the number of sub-envs reset are split row by row; other options go to each of them as is.
    """

    def __init__(self, kwargs: dict[str, Any], num_envs: int) -> None:
        fns = [functools.partial(_make_worker_env, kwargs, i, os.getpid()) for i in range(num_envs)]
        self._venv = gym.vector.AsyncVectorEnv(fns, shared_memory=True, copy=False, context=_worker_context(),
                                               autoreset_mode=gym.vector.AutoresetMode.DISABLED)
        self.num_envs = num_envs
        self.device = torch.device("cpu")
        self.gpu_sim_enabled = False
        self.single_observation_space = self._venv.single_observation_space
        self.single_action_space = self._venv.single_action_space
        self.observation_space = self._venv.observation_space
        self.action_space = self._venv.action_space
        self.max_episode_steps = int(kwargs["max_episode_steps"])
        self._obs = torch.zeros((num_envs, *self.single_observation_space.shape), dtype=torch.float32)
        self.closed = False

    @property
    def unwrapped(self) -> CPUVectorEnv:
        return self

    def _scatter(self, op: str, per_env: dict[int, dict]) -> tuple:
        return self._venv.call("scatter", op, [per_env.get(i) for i in range(self.num_envs)])

    def _all(self, op: str, **kwargs) -> tuple:
        return self._scatter(op, {i: kwargs for i in range(self.num_envs)})

    def _index(self, env_idx) -> list[int]:
        if env_idx is None:
            return list(range(self.num_envs))
        idx = [int(i) for i in torch.as_tensor(env_idx).reshape(-1).tolist()]
        if len(set(idx)) != len(idx) or not all(0 <= i < self.num_envs for i in idx):
            raise ValueError(f"env_idx {idx} must be distinct indices in [0, {self.num_envs})")
        return idx

    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict | None = None):
        options = dict(options or {})
        idx = self._index(options.pop("env_idx", None))
        b = len(idx)
        if seed is None or isinstance(seed, (int, np.integer)):
            seeds = [None if seed is None else int(seed) + j for j in range(b)]
        else:
            seeds = [int(s) for s in seed]
            if len(seeds) != b:
                raise ValueError(f"{len(seeds)} seeds for {b} sub-envs reset")
        for j, i in enumerate(idx):  # one sub-env at a time: each has its own options
            mask = np.zeros(self.num_envs, dtype=np.bool_)
            mask[i] = True
            seed_i: list[int | None] = [None] * self.num_envs
            seed_i[i] = seeds[j]
            obs, _ = self._venv.reset(seed=seed_i, options={**_rows(options, j, b), "reset_mask": mask})
            self._obs[i] = torch.from_numpy(np.array(obs[i], dtype=np.float32))  # (other rows may be stale)
        return self._obs.clone(), {}

    def step(self, actions):
        a = np.asarray(torch.as_tensor(actions).detach().cpu(), dtype=np.float32)
        a = a.reshape(self.num_envs, -1)
        obs, reward, term, trunc, info = self._venv.step(a)
        self._obs = torch.from_numpy(np.array(obs, dtype=np.float32))
        info = {k: torch.as_tensor(np.asarray(v)) for k, v in info.items()
                if not k.startswith("_") and isinstance(v, np.ndarray) and len(v) == self.num_envs}
        return (self._obs.clone(), torch.as_tensor(np.asarray(reward), dtype=torch.float32),
                torch.as_tensor(np.asarray(term), dtype=torch.bool),
                torch.as_tensor(np.asarray(trunc), dtype=torch.bool), info)

    def step_one(self, i: int, action) -> tuple[torch.Tensor, float, bool, bool, bool]:
        """Step sub-env ``i`` alone (the others stay put): (obs [O], reward, term, trunc, success)."""
        a = np.asarray(torch.as_tensor(action).detach().cpu(), dtype=np.float32).reshape(-1)
        obs, reward, term, trunc, success = self._scatter("step", {int(i): {"action": a}})[int(i)]
        self._obs[i] = torch.from_numpy(np.asarray(obs))
        return self._obs[i].clone(), reward, term, trunc, success

    def get_obs(self) -> torch.Tensor:
        return torch.stack([torch.from_numpy(np.asarray(o)) for o in self._all("get_obs")])

    def get_state_dict(self) -> dict:
        return _cat(list(self._all("get_state_dict")))

    def set_state_dict(self, state: dict, env_idx=None) -> None:
        idx = self._index(env_idx)
        self._scatter("set_state_dict", {i: {"state": _rows(state, j, len(idx))} for j, i in enumerate(idx)})
        for i, obs in enumerate(self._scatter("get_obs", {i: {} for i in idx})):
            if obs is not None:
                self._obs[i] = torch.from_numpy(np.asarray(obs))

    @property
    def elapsed_steps(self) -> torch.Tensor:
        return torch.tensor(self._all("elapsed_steps"), dtype=torch.int32)

    def set_elapsed_steps(self, values, env_idx=None) -> None:
        idx = self._index(env_idx)
        vals = torch.as_tensor(values).reshape(-1).expand(len(idx)).tolist()
        self._scatter("set_elapsed_steps", {i: {"value": int(v)} for i, v in zip(idx, vals)})

    def render(self):
        raise NotImplementedError("CPUVectorEnv does not render: make a num_envs=1 env for rollouts")

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self._venv.close()

    def __del__(self) -> None:  # workers are daemons anyway; this just closes the pipes early
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass
