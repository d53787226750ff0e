"""How a buffer picks the transitions of a batch: the interface, and uniform sampling.

A sampler knows slot indices only; the storage holds the data. ``PrioritizedSampler``
(prioritized.py) implements the same interface.
"""
from __future__ import annotations

from typing import Any, Protocol

import torch
from torch import Tensor


class Sampler(Protocol):
    prioritized: bool  # whether update_priorities does anything
    needs_is_demo: bool  # whether update_priorities reads is_demo (else it is handed None)

    def on_add(self, indices: Tensor) -> None:
        """New transitions were written to these slots."""

    def sample(self, batch_size: int, size: int, generator: torch.Generator, step: int) -> tuple[Tensor, Tensor]:
        """``batch_size`` slot indices in ``[0, size)`` and their importance weights; ``step`` is the
        number of batches drawn before this one (PER anneals beta with it)."""

    def update_priorities(self, indices: Tensor, td_error: Tensor, actor_term: Tensor | None,
                          is_demo: Tensor | None, valid: Tensor | None = None) -> None:
        """New priorities for sampled slots; entries with ``valid`` False are ignored."""

    def stats(self, size: int, step: int) -> dict[str, float]:
        """Scalars for the logs (host sync: call at logging time only)."""

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...


def uniform_noise(batch_size: int, generator: torch.Generator, device: torch.device,
                  dtype: torch.dtype = torch.float32) -> Tensor:
    """U[0, 1) numbers drawn from ``generator`` on its own device, then moved to ``device``: the
    training loop may keep one CPU generator for everything while the replay lives on a GPU."""
    return torch.rand(batch_size, generator=generator, device=generator.device, dtype=dtype).to(device)


class UniformSampler:
    prioritized = False
    needs_is_demo = False

    def __init__(self, device: torch.device | str = "cpu") -> None:
        self.device = torch.device(device)

    def on_add(self, indices: Tensor) -> None:
        pass

    def sample(self, batch_size: int, size: int, generator: torch.Generator, step: int) -> tuple[Tensor, Tensor]:
        if size < 1:
            raise ValueError("cannot sample from an empty buffer")
        indices = torch.randint(0, size, (batch_size,), generator=generator, device=generator.device)
        return indices.to(self.device), torch.ones(batch_size, device=self.device)

    def update_priorities(self, indices: Tensor, td_error: Tensor, actor_term: Tensor | None,
                          is_demo: Tensor | None, valid: Tensor | None = None) -> None:
        pass

    def stats(self, size: int, step: int) -> dict[str, float]:
        return {}

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        pass
