"""One replay buffer: a ``TensorStorage`` of transitions and a sampler over its slots."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch
from torch import Tensor

from sacr2.replay.sampler import Sampler
from sacr2.replay.storage import TensorStorage


class ReplayBuffer:
    """``add`` syncs with the device once (to count demos); ``sample`` and ``update_priorities``
    never do."""

    def __init__(self, storage: TensorStorage, sampler: Sampler) -> None:
        self.storage = storage
        self.sampler = sampler
        self.demo_count = 0  # demo transitions held now (host int, exact across ring overwrites)
        self.samples = 0  # batches drawn through ``sample``: the step of PER's beta schedule

    @property
    def capacity(self) -> int:
        return self.storage.capacity

    @property
    def device(self) -> torch.device:
        return self.storage.device

    def __len__(self) -> int:
        return len(self.storage)

    @property
    def agent_count(self) -> int:
        return len(self) - self.demo_count

    def add(self, transitions: Mapping[str, Tensor]) -> Tensor:
        """Store a batch of transitions (the fields of ``sacr2.transition.TRANSITION_FIELDS``); new
        slots get the sampler's initial priority. Returns the slot indices."""
        st = self.storage
        n = transitions["is_demo"].shape[0]
        if n == 0:
            return torch.zeros(0, dtype=torch.long, device=self.device)
        if len(st) + n > st.capacity:  # the ring overwrites: count the demos it drops
            slots = (torch.arange(n, device=self.device) + st.ptr) % st.capacity
            dropped = (st.column("is_demo").index_select(0, slots) > 0.5) & (slots < len(st))
            self.demo_count -= int(dropped.sum())
        indices = st.add(transitions)
        self.demo_count += int(transitions["is_demo"].sum())
        self.sampler.on_add(indices)
        return indices

    def draw(self, batch_size: int, generator: torch.Generator, step: int) -> tuple[Tensor, Tensor, Tensor]:
        """A batch in storage layout: (packed rows, importance weights, slot indices)."""
        indices, weights = self.sampler.sample(batch_size, len(self), generator, step)
        return self.storage.gather(indices), weights, indices

    def sample(self, batch_size: int, generator: torch.Generator, step: int | None = None) -> dict[str, Tensor]:
        """All stored fields, plus ``weight`` (importance weights; ones when uniform) and ``index``.
        ``step``: the beta schedule's step, by default the number of batches this buffer drew."""
        rows, weights, indices = self.draw(batch_size, generator, self.samples if step is None else step)
        self.samples += 1
        batch = self.storage.unpack(rows)
        batch["weight"] = weights
        batch["index"] = indices
        return batch

    def update_priorities(self, indices: Tensor, td_error: Tensor, actor_term: Tensor | None = None,
                          valid: Tensor | None = None) -> None:
        """New priorities from the update's TD errors (and SACfD's actor term); entries with
        ``valid`` False are left alone. A no-op for uniform sampling."""
        if not self.sampler.prioritized:
            return
        is_demo = (self.storage.column("is_demo").index_select(0, indices)  # 0/1, as stored
                   if self.sampler.needs_is_demo else None)
        self.sampler.update_priorities(indices, td_error, actor_term, is_demo, valid)

    def stats(self, step: int | None = None) -> dict[str, float]:
        out = {"size": float(len(self)), "demo_transitions": float(self.demo_count),
               "agent_transitions": float(self.agent_count)}
        out.update(self.sampler.stats(len(self), self.samples if step is None else step))
        return out

    def state_dict(self) -> dict[str, Any]:
        return {"storage": self.storage.state_dict(), "sampler": self.sampler.state_dict(),
                "demo_count": self.demo_count, "samples": self.samples}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        self.storage.load_state_dict(state["storage"])
        self.sampler.load_state_dict(state["sampler"])
        self.demo_count = int(state["demo_count"])
        self.samples = int(state["samples"])
