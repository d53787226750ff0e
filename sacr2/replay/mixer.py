"""Demonstrations in the replay (paper sec. 5, and sec. 6 "One vs two buffers"): the ``Replay``
facade the training loop talks to, its two layouts, the ``DemoFeeder`` that decides which demo
episodes enter it, and ``build_replay``, the factory from the config.

    one   a single buffer for demo and agent transitions (SACfD; the paper's SAC+Demo): the demo
          share of a batch varies, and is on average the buffer's share (a bit more with PER)
    two   a demo buffer and an agent buffer (SACBC, SQIL): every batch holds a fixed demo share

Both see the same demos: one ``DemoFeeder`` serves either ("we introduced an equivalent amount of
demonstrations to keep things fair", paper sec. 6).

Config keys read by ``build_replay`` (``cfg.buffer``, or the buffer node itself), with defaults:
    kind            one | two                                         one
    capacity        transitions per buffer                            1_000_000
    demo_capacity   demo buffer's capacity, kind=two only             = capacity
    demo_fraction   demo share of each batch, kind=two only           required for two (SACBC ~0.1, SQIL 0.5)
    per.enabled     prioritised replay (Schaul et al. 2016)           false (uniform)
    per.alpha       priority exponent                                 0.4  (see prioritized.py for the sources)
    per.beta0       initial importance-sampling exponent, -> 1        0.6
    per.eps         p = delta^2 + eps                                 1e-3
    per.sacfd       SACfD's priority (Vecerik et al. 2017)            false
    per.lambda3     weight of the actor term, sacfd only              1.0
    per.eps_demo    demo bonus eps_D, sacfd only                      1.0
"""
from __future__ import annotations

import logging
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from typing import Any

import torch
from torch import Tensor

from sacr2.episode import Episode
from sacr2.replay.buffer import ReplayBuffer
from sacr2.replay.prioritized import (DEFAULT_ALPHA, DEFAULT_BETA0, DEFAULT_EPS, DEFAULT_EPS_DEMO,
                                      DEFAULT_LAMBDA3, PriorityConfig, PrioritizedSampler)
from sacr2.replay.sampler import UniformSampler
from sacr2.replay.storage import TensorStorage, transition_specs

log = logging.getLogger(__name__)


class Replay(ABC):
    """What the training loop sees: ``add`` every episode's transitions (demo or agent, routed
    by ``is_demo``), ``sample`` a batch per update, ``update_priorities`` with the update's TD
    errors, ``stats`` at logging time, ``state_dict`` in checkpoints."""

    kind: str

    def __init__(self) -> None:
        self.samples = 0  # batches drawn: the step of PER's beta schedule
        self._last_is_demo: Tensor | None = None

    @abstractmethod
    def __len__(self) -> int: ...

    @property
    @abstractmethod
    def demo_count(self) -> int:
        """Demo transitions held now (host int)."""

    @property
    def agent_count(self) -> int:
        return len(self) - self.demo_count

    @abstractmethod
    def add(self, transitions: Mapping[str, Tensor]) -> None:
        """Store transitions (the fields of ``sacr2.transition.TRANSITION_FIELDS``), demo or agent."""

    def sample(self, batch_size: int, generator: torch.Generator) -> dict[str, Tensor]:
        """A batch with the fields of ``TRANSITION_FIELDS``, ``weight`` (importance weights, ones when
        uniform) and ``index`` (to hand back to ``update_priorities``). ``generator`` makes it
        deterministic; it may live on the CPU while the replay is on a GPU (its draws are then
        copied over; a generator on the replay's device avoids that)."""
        batch = self._sample(batch_size, generator, self.samples)
        self.samples += 1
        self._last_is_demo = batch["is_demo"]
        return batch

    @abstractmethod
    def _sample(self, batch_size: int, generator: torch.Generator, step: int) -> dict[str, Tensor]: ...

    @abstractmethod
    def update_priorities(self, index: Tensor, td_error: Tensor, actor_term: Tensor | None = None) -> None:
        """``index`` is the batch's ``index``; ``td_error`` the per-sample TD error; ``actor_term``
        SACfD's per-sample |grad_a L_actor|^2, when the priority uses it. A no-op when uniform."""

    def stats(self) -> dict[str, float]:
        """Scalars for the logs; this syncs with the device, so call it at logging time only."""
        out = self._stats()
        if self._last_is_demo is not None:
            out["demo_fraction_batch"] = float(self._last_is_demo.float().mean())
        return out

    @abstractmethod
    def _stats(self) -> dict[str, float]: ...

    @abstractmethod
    def state_dict(self) -> dict[str, Any]: ...

    @abstractmethod
    def load_state_dict(self, state: Mapping[str, Any]) -> None: ...


class OneBuffer(Replay):
    kind = "one"

    def __init__(self, buffer: ReplayBuffer) -> None:
        super().__init__()
        self.buffer = buffer

    def __len__(self) -> int:
        return len(self.buffer)

    @property
    def demo_count(self) -> int:
        return self.buffer.demo_count

    def add(self, transitions: Mapping[str, Tensor]) -> None:
        self.buffer.add(transitions)

    def _sample(self, batch_size: int, generator: torch.Generator, step: int) -> dict[str, Tensor]:
        return self.buffer.sample(batch_size, generator, step)

    def update_priorities(self, index: Tensor, td_error: Tensor, actor_term: Tensor | None = None) -> None:
        self.buffer.update_priorities(index, td_error, actor_term)

    def _stats(self) -> dict[str, float]:
        return self.buffer.stats(self.samples)

    def state_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "buffer": self.buffer.state_dict(), "samples": self.samples}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        _check_kind(state, self.kind)
        self.buffer.load_state_dict(state["buffer"])
        self.samples = int(state["samples"])


class TwoBuffers(Replay):
    """A batch is ``round(demo_fraction * batch_size)`` demo transitions then the agent ones;
    while one buffer is empty, the whole batch comes from the other. A batch's ``index`` is the
    agent slot, or ``agent.capacity`` + the demo slot, so priority updates reach the right buffer."""

    kind = "two"

    def __init__(self, agent: ReplayBuffer, demo: ReplayBuffer, demo_fraction: float) -> None:
        super().__init__()
        if not 0.0 <= demo_fraction <= 1.0:
            raise ValueError(f"demo_fraction must be in [0, 1], got {demo_fraction}")
        self.agent, self.demo = agent, demo
        self.demo_fraction = float(demo_fraction)
        self._last_index: Tensor | None = None  # the last batch's index, and its number of demo rows
        self._last_demo_rows = 0

    def __len__(self) -> int:
        return len(self.agent) + len(self.demo)

    @property
    def demo_count(self) -> int:
        return len(self.demo)

    def add(self, transitions: Mapping[str, Tensor]) -> None:
        is_demo = transitions["is_demo"]
        n_demo = int(is_demo.sum())
        if n_demo == is_demo.numel():
            self.demo.add(transitions)
        elif n_demo == 0:
            self.agent.add(transitions)
        else:
            self.demo.add({k: v[is_demo] for k, v in transitions.items()})
            self.agent.add({k: v[~is_demo] for k, v in transitions.items()})

    def demo_rows(self, batch_size: int) -> int:
        """How many of a batch come from the demo buffer."""
        if len(self.demo) == 0:
            return 0
        if len(self.agent) == 0:
            return batch_size
        return int(round(self.demo_fraction * batch_size))

    def _sample(self, batch_size: int, generator: torch.Generator, step: int) -> dict[str, Tensor]:
        k = self.demo_rows(batch_size)
        parts = []
        if k > 0:
            rows, weights, indices = self.demo.draw(k, generator, step)
            parts.append((rows, weights, indices + self.agent.capacity))
        if k < batch_size:
            parts.append(self.agent.draw(batch_size - k, generator, step))
        if len(parts) == 1:
            rows, weights, indices = parts[0]
        else:
            rows, weights, indices = (torch.cat(pair) for pair in zip(*parts))
        batch = self.agent.storage.unpack(rows)
        batch["weight"] = weights
        batch["index"] = indices
        self._last_index, self._last_demo_rows = indices, k
        return batch

    def update_priorities(self, index: Tensor, td_error: Tensor, actor_term: Tensor | None = None) -> None:
        if index is self._last_index:  # the last batch's own index: its first k rows are the demos
            k = self._last_demo_rows
            self.demo.update_priorities(index[:k] - self.agent.capacity, td_error[:k],
                                        None if actor_term is None else actor_term[:k])
            self.agent.update_priorities(index[k:], td_error[k:], None if actor_term is None else actor_term[k:])
            return
        # Any other index: both buffers get the whole batch, each with a mask of its own rows; no
        # data-dependent shapes, hence no host sync on a GPU.
        cap = self.agent.capacity
        in_agent = index < cap
        self.agent.update_priorities(index.clamp(max=cap - 1), td_error, actor_term, in_agent)
        self.demo.update_priorities((index - cap).clamp_(0, self.demo.capacity - 1), td_error, actor_term, ~in_agent)

    def _stats(self) -> dict[str, float]:
        out = {"size": float(len(self)), "demo_transitions": float(len(self.demo)),
               "agent_transitions": float(len(self.agent))}
        for name, buf in (("agent", self.agent), ("demo", self.demo)):
            out.update({f"{name}/{k}": v for k, v in buf.sampler.stats(len(buf), self.samples).items()})
        return out

    def state_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "agent": self.agent.state_dict(), "demo": self.demo.state_dict(),
                "samples": self.samples}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        _check_kind(state, self.kind)
        self.agent.load_state_dict(state["agent"])
        self.demo.load_state_dict(state["demo"])
        self.samples = int(state["samples"])


def _check_kind(state: Mapping[str, Any], kind: str) -> None:
    if state.get("kind") != kind:
        raise ValueError(f"a '{state.get('kind')}' replay state cannot load into a '{kind}' replay")


class DemoFeeder:
    """Which demo episodes enter the replay, and when (paper sec. 5): the first ``initial`` at
    the start, then, as agent transitions arrive, the next ones in order whenever demo transitions
    fall below ``ratio`` of all transitions in the replay ("kept thereafter at a ratio of 10%
    demonstration data"; ~800 more demos over 130k updates). Once the pool is spent it adds no
    more, and says so once in the log."""

    def __init__(self, demos: Sequence[Episode], initial: int, ratio: float) -> None:
        if initial < 0:
            raise ValueError(f"initial must be >= 0, got {initial}")
        if not 0.0 <= ratio < 1.0:
            raise ValueError(f"ratio must be in [0, 1), got {ratio}")
        self.demos = list(demos)
        self.num_initial = int(initial)
        self.ratio = float(ratio)
        self.used = 0  # demos handed out so far: demos[:used]
        self.exhausted = False  # a demo was due and none was left

    def _take(self) -> Episode | None:
        if self.used == len(self.demos):
            if not self.exhausted:
                self.exhausted = True
                if self.demos:      # demo=none: there never was a pool to run out of
                    log.warning("demo pool exhausted: all %d demonstrations are in the replay, no more can be added",
                                len(self.demos))
            return None
        self.used += 1
        return self.demos[self.used - 1]

    def initial(self) -> list[Episode]:
        """The demos to put in the replay before anything else (none once handed out)."""
        out = []
        while self.used < self.num_initial:
            ep = self._take()
            if ep is None:
                break
            out.append(ep)
        return out

    def due(self, agent_count: int, demo_count: int) -> list[Episode]:
        """The demos to add now, given the replay's counts: the fewest that bring the demo share
        back to ``ratio`` (it then exceeds ``ratio`` by less than one demo episode)."""
        out: list[Episode] = []
        demo = demo_count
        while demo < self.ratio * (demo + agent_count):
            ep = self._take()
            if ep is None:
                break
            out.append(ep)
            demo += len(ep)
        return out

    def state_dict(self) -> dict[str, Any]:
        return {"used": self.used, "exhausted": self.exhausted}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        self.used, self.exhausted = int(state["used"]), bool(state["exhausted"])


def _get(node: Any, path: str, default: Any) -> Any:
    for key in path.split("."):
        if node is None or key not in node:
            return default
        node = node[key]
    return default if node is None else node


def build_replay(cfg: Mapping[str, Any], obs_dim: int, act_dim: int, device: torch.device | str,
                 total_updates: int) -> Replay:
    """The replay the config asks for (keys in the module docstring). ``total_updates``: batches
    to be drawn over the run, over which PER's beta goes from beta0 to 1."""
    buf = cfg["buffer"] if "buffer" in cfg else cfg
    kind = _get(buf, "kind", "one")
    capacity = int(_get(buf, "capacity", 1_000_000))
    prioritized = bool(_get(buf, "per.enabled", False))
    priority_cfg = PriorityConfig(
        eps=float(_get(buf, "per.eps", DEFAULT_EPS)), sacfd=bool(_get(buf, "per.sacfd", False)),
        lambda3=float(_get(buf, "per.lambda3", DEFAULT_LAMBDA3)),
        eps_demo=float(_get(buf, "per.eps_demo", DEFAULT_EPS_DEMO)))
    alpha = float(_get(buf, "per.alpha", DEFAULT_ALPHA))
    beta0 = float(_get(buf, "per.beta0", DEFAULT_BETA0))
    specs = transition_specs(obs_dim, act_dim)

    def make(cap: int) -> ReplayBuffer:
        sampler = (PrioritizedSampler(cap, total_updates, alpha, beta0, priority_cfg, device) if prioritized
                   else UniformSampler(device))
        return ReplayBuffer(TensorStorage(cap, device, specs), sampler)

    if kind == "one":
        return OneBuffer(make(capacity))
    if kind == "two":
        fraction = _get(buf, "demo_fraction", None)
        if fraction is None:
            raise ValueError("buffer.kind is 'two': set buffer.demo_fraction")
        return TwoBuffers(make(capacity), make(int(_get(buf, "demo_capacity", capacity))), float(fraction))
    raise ValueError(f"buffer.kind must be 'one' or 'two', got {kind!r}")
