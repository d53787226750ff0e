"""The SAC update, timed: this project's ``SACAgent.update``, each mechanism switched on (with the
project's replay, sampling and priority updates included), stable-baselines3's SAC at identical
settings, and the floor: the update's matrix products alone.

Each ``*_runner`` returns ``run(n)``, which performs n updates.
"""
from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

import torch
from torch import Tensor

from sacr2.agent import SACAgent, SACConfig
from sacr2.bench.timing import Runner, replicated


@dataclass(frozen=True)
class Shape:
    """The update's sizes: the reach task's state and action, the paper's batch and networks."""

    obs_dim: int = 24
    act_dim: int = 7
    hidden: tuple[int, ...] = (256, 256)
    batch_size: int = 64
    ensemble: int = 2
    target_ensemble: int | None = None   # the critics in the target (RLPD: a subset of M); None: all


def random_transitions(n: int, shape: Shape, generator: torch.Generator, demo_fraction: float = 0.1) -> dict[str, Tensor]:
    """``n`` transitions with the fields of ``sacr2.transition.TRANSITION_FIELDS`` (random values)."""
    o, a = shape.obs_dim, shape.act_dim

    def randn(*size: int) -> Tensor:
        return torch.randn(*size, generator=generator)

    def rand(*size: int) -> Tensor:
        return torch.rand(*size, generator=generator)

    return {
        "obs": randn(n, o), "action": rand(n, a) * 2 - 1, "reward": randn(n), "next_obs": randn(n, o),
        "discount": torch.full((n,), 0.99), "nstep_return": randn(n), "nstep_obs": randn(n, o),
        "nstep_discount": torch.full((n,), 0.99 ** 5), "is_demo": rand(n) < demo_fraction,
        "mc_return": torch.full((n,), float("-inf")),
    }


class TensorBatches:
    """The simplest replay: the fields packed side by side in one [N, width] tensor, a uniform batch
    gathered with one index op, the fields its column views (``is_demo`` cast back to bool)."""

    def __init__(self, transitions: Mapping[str, Tensor], batch_size: int, generator: torch.Generator) -> None:
        columns, self.slots, start = [], {}, 0
        for name, value in transitions.items():
            flat = value.reshape(value.shape[0], -1).to(torch.float32)
            self.slots[name] = (start, start + flat.shape[1], value.shape[1:], value.dtype)
            start += flat.shape[1]
            columns.append(flat)
        self.data = torch.cat(columns, 1)
        self.size = self.data.shape[0]
        self.batch_size = batch_size
        self.generator = generator
        self.weight = torch.ones(batch_size)

    def sample(self) -> dict[str, Tensor]:
        rows = self.data[torch.randint(self.size, (self.batch_size,), generator=self.generator)]
        batch = {}
        for name, (a, b, shape, dtype) in self.slots.items():
            col = rows[:, a:b] if shape else rows[:, a]
            batch[name] = col if dtype == torch.float32 else col.to(dtype)
        batch["weight"] = self.weight
        return batch


def sacr2_runner(shape: Shape, fill: int, seed: int = 0, compile: bool = False) -> Runner:
    """``SACAgent.update`` (plain SAC) on batches from a ``TensorBatches`` of ``fill`` transitions;
    ``compile``: with ``SACConfig.compile`` (the runner's ``compile_s`` holds the first update's time)."""
    torch.manual_seed(seed)
    g = torch.Generator().manual_seed(seed)
    batches = TensorBatches(random_transitions(fill, shape, g), shape.batch_size, g)
    cfg = SACConfig(actor_hidden=list(shape.hidden), critic_hidden=list(shape.hidden), compile=compile)
    agent = SACAgent(shape.obs_dim, shape.act_dim, cfg)
    start = time.perf_counter()
    agent.update(batches.sample())  # compiles, with compile=True
    first_update_s = time.perf_counter() - start

    def run(n: int) -> None:
        for _ in range(n):
            agent.update(batches.sample())

    run.compile_s = first_update_s  # type: ignore[attr-defined]
    return run


def replay_runner(agent: SACAgent, replay, batch_size: int, seed: int = 0) -> Runner:
    """The training loop's update step: sample, update, hand the TD errors back to the replay."""
    g = torch.Generator().manual_seed(seed)

    def run(n: int) -> None:
        for _ in range(n):
            batch = replay.sample(batch_size, g)
            result = agent.update(batch)
            replay.update_priorities(batch["index"], result.td_error, result.actor_term)

    return run


def mechanism_runner(cfg, shape: Shape, fill: int, total_updates: int, seed: int = 0,
                     compile: bool = False) -> Runner:
    """The update with the replay and agent a composed main config asks for (``cfg.buffer``,
    ``cfg.algo``), its replay filled with ``fill`` random transitions (10% demos); ``compile``
    switches ``SACConfig.compile`` on (and the first update, which compiles, is done here)."""
    import dataclasses

    from sacr2.replay import build_replay
    from sacr2.train import agent_config

    torch.manual_seed(seed)
    g = torch.Generator().manual_seed(seed)
    agent_cfg = agent_config(cfg.algo, bool(cfg.buffer.per.sacfd))
    if compile:
        agent_cfg = dataclasses.replace(agent_cfg, compile=True)
    agent = SACAgent(shape.obs_dim, shape.act_dim, agent_cfg)
    replay = build_replay(cfg.buffer, shape.obs_dim, shape.act_dim, torch.device("cpu"), total_updates)
    chunk = 100  # an episode's worth at a time, as the training loop adds them
    for start in range(0, fill, chunk):
        replay.add(random_transitions(min(chunk, fill - start), shape, g))
    run = replay_runner(agent, replay, shape.batch_size, seed)
    start = time.perf_counter()
    run(1)
    run.compile_s = time.perf_counter() - start  # type: ignore[attr-defined]
    return run


class _BoxEnv:
    """Built lazily: a gymnasium env with Box observations and actions and nothing else, for SB3."""

    @staticmethod
    def make(obs_dim: int, act_dim: int):
        import gymnasium as gym
        import numpy as np

        class BoxEnv(gym.Env):
            observation_space = gym.spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32)
            action_space = gym.spaces.Box(-1.0, 1.0, (act_dim,), np.float32)

            def reset(self, *, seed=None, options=None):
                super().reset(seed=seed)
                return np.zeros(obs_dim, np.float32), {}

            def step(self, action):
                return np.zeros(obs_dim, np.float32), 0.0, False, False, {}

        return BoxEnv()


def sb3_runner(shape: Shape, fill: int, seed: int = 0) -> Runner:
    """stable-baselines3's SAC (``model.train(gradient_steps=n)``) on a replay buffer prefilled with
    ``fill`` random transitions: net_arch = hidden for actor and both critics, ent_coef="auto",
    Adam, lr 3e-4, tau 0.005, gamma 0.99, batch ``shape.batch_size``: the settings of ``SACConfig``.
    Raises ImportError when stable-baselines3 is not installed (it is the ``bench`` extra)."""
    import numpy as np
    from stable_baselines3 import SAC
    from stable_baselines3.common.logger import Logger

    if shape.ensemble != 2:
        raise ValueError("stable-baselines3's SAC is compared with two critics")
    model = SAC("MlpPolicy", _BoxEnv.make(shape.obs_dim, shape.act_dim), learning_rate=3e-4, buffer_size=fill,
                learning_starts=0, batch_size=shape.batch_size, tau=0.005, gamma=0.99, ent_coef="auto",
                policy_kwargs={"net_arch": list(shape.hidden)}, device="cpu", seed=seed)
    model.set_logger(Logger(None, []))
    rb = model.replay_buffer
    rng = np.random.default_rng(seed)
    rb.observations[:] = rng.standard_normal(rb.observations.shape, dtype=np.float32)
    rb.next_observations[:] = rng.standard_normal(rb.next_observations.shape, dtype=np.float32)
    rb.actions[:] = rng.uniform(-1.0, 1.0, rb.actions.shape).astype(np.float32)
    rb.rewards[:] = rng.standard_normal(rb.rewards.shape, dtype=np.float32)
    rb.dones[:] = 0.0
    rb.full, rb.pos = True, 0

    def run(n: int) -> None:
        model.train(gradient_steps=n, batch_size=shape.batch_size)

    return run


def floor_runner(shape: Shape, seed: int = 0) -> Runner:
    """The update's matrix products alone, as one sequence of torch.mm / torch.bmm calls on
    preallocated tensors of the update's shapes (no elementwise op, no autograd, no optimiser):
    the time the hardware needs for the update's arithmetic, a ceiling on updates/s.

        actor forward at s' and s (one pass, 2B rows)       a', a~
        target critics forward at (s', a')                  y (``target_ensemble`` of them)
        critics forward at (s, a), backward to the weights   critic step
        critics forward at (s, a~), backward to a~           actor step, through the critics
        actor backward at s                                  actor step
    """
    g = torch.Generator().manual_seed(seed)
    b, e = shape.batch_size, shape.ensemble
    a_sizes = [shape.obs_dim, *shape.hidden, 2 * shape.act_dim]
    c_sizes = [shape.obs_dim + shape.act_dim, *shape.hidden, 1]

    def r(*size: int) -> Tensor:
        return torch.randn(*size, generator=g)

    aw = [r(o, i) for i, o in zip(a_sizes[:-1], a_sizes[1:])]  # nn.Linear layout [out, in]
    a_x2 = [r(2 * b, i) for i in a_sizes[:-1]]
    a_x = [r(b, i) for i in a_sizes[:-1]]
    a_g = [r(b, o) for o in a_sizes[1:]]
    cw = [r(e, i, o) for i, o in zip(c_sizes[:-1], c_sizes[1:])]
    c_x = [r(e, b, i) for i in c_sizes[:-1]]
    m = shape.target_ensemble or e
    tw, t_x = [w[:m] for w in cw], [x[:m] for x in c_x]
    c_g = [r(e, b, o) for o in c_sizes[1:]]
    w_action = cw[0][:, shape.obs_dim:].contiguous()
    layers = len(cw)

    def critic_forward(xs=c_x, ws=cw) -> None:
        for x, w in zip(xs, ws):
            torch.bmm(x, w)

    def critic_backward(weights: bool, to_action: bool) -> None:
        for i in reversed(range(layers)):
            if weights:
                torch.bmm(c_x[i].mT, c_g[i])
            if i > 0:
                torch.bmm(c_g[i], cw[i].mT)
            elif to_action:
                torch.bmm(c_g[0], w_action.mT)

    def update() -> None:
        for x, w in zip(a_x2, aw):
            torch.mm(x, w.t())
        critic_forward(t_x, tw)
        critic_forward()
        critic_backward(weights=True, to_action=False)
        critic_forward()
        critic_backward(weights=False, to_action=True)
        for i in reversed(range(len(aw))):
            torch.mm(a_g[i].t(), a_x[i])
            if i > 0:
                torch.mm(a_g[i], aw[i])

    def run(n: int) -> None:
        for _ in range(n):
            update()

    return run


# the rows build_runners fills itself; a mechanism of one of these names, or of one ending in
# COMPILED, would silently replace one of them
BUILTIN_ROWS = ("floor", "sacr2", "sacr2_compiled", "sb3")
COMPILED = "_compiled"


def check_mechanisms(names: Iterable[str]) -> None:
    """Raise ValueError if a mechanism's row would collide with a built-in row or a compiled one."""
    for name in names:
        if name in BUILTIN_ROWS or str(name).endswith(COMPILED):
            raise ValueError(f"mechanisms.{name} is invalid: {', '.join(BUILTIN_ROWS)} and names ending in "
                             f"{COMPILED} are the bench's own rows; name the mechanism otherwise")


def build_runners(shape: Shape, fill: int, mechanisms: Mapping[str, Sequence[str]],
                  compose: Callable[[list[str]], object], total_updates: int, sb3: bool,
                  notes: list[str], compiled: bool = True,
                  compiled_mechanisms: Sequence[str] = (), replicas: int = 1) -> tuple[dict[str, Runner], dict[str, None]]:
    """All update runners: ``floor``, ``sacr2``, ``sacr2_compiled`` (``SACConfig.compile``),
    ``sb3``, one per mechanism and ``<name>_compiled`` for each of ``compiled_mechanisms``. A
    runner that cannot be built (a missing optional package, a module not there yet, a compiler
    that fails) is reported as n/a: returned in the second dict, with the reason in ``notes``.
    Each eager runner is built ``replicas`` times (``timing.Replicas``); compiled ones once, as
    each replica would compile again."""
    runners: dict[str, Runner] = {"floor": replicated(lambda: floor_runner(shape), replicas),
                                  "sacr2": replicated(lambda: sacr2_runner(shape, fill), replicas)}
    missing: dict[str, None] = {}
    if compiled:
        try:
            runners["sacr2_compiled"] = sacr2_runner(shape, fill, compile=True)
        except Exception as err:  # noqa: BLE001 - e.g. no C++ compiler for inductor
            missing["sacr2_compiled"] = None
            notes.append(f"sacr2_compiled: n/a, {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}")
    else:
        missing["sacr2_compiled"] = None
        notes.append("sacr2_compiled: n/a, switched off (compile=false)")
    if sb3:
        try:
            runners["sb3"] = replicated(lambda: sb3_runner(shape, fill), replicas)
        except ImportError as err:
            missing["sb3"] = None
            notes.append(f"sb3: n/a, stable-baselines3 is not installed ({err}); install the bench extra")
    else:
        missing["sb3"] = None
        notes.append("sb3: n/a, switched off (sb3=false)")
    widths = f"[{','.join(str(h) for h in shape.hidden)}]"
    base = [f"algo.actor_hidden={widths}", f"algo.critic_hidden={widths}", f"algo.batch_size={shape.batch_size}",
            f"buffer.capacity={fill}"]
    todo = [(name, False) for name in mechanisms]
    todo += [(name, True) for name in compiled_mechanisms if compiled and name in mechanisms]
    for name, compile_ in todo:
        row = f"{name}{COMPILED}" if compile_ else name
        overrides = list(mechanisms[name])
        try:
            algo = [] if any(o.startswith("algo=") for o in overrides) else ["algo=sac"]
            cfg = compose([*algo, *base, *overrides])
            if "demo_capacity" in cfg.buffer:
                cfg.buffer.demo_capacity = fill
            runners[row] = replicated(lambda: mechanism_runner(cfg, shape, fill, total_updates, compile=compile_),
                                      1 if compile_ else replicas)
        except Exception as err:  # noqa: BLE001 - a mechanism that cannot run is reported, not fatal
            missing[row] = None
            notes.append(f"{row}: n/a, {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}")
    return runners, missing
