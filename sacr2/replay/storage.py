"""Preallocated ring storage of transitions, as one tensor on one device.

All fields are packed side by side into a single float32 ``[capacity, width]`` tensor, so that
fetching a batch is one gather, and the fields come back as views of it (a non-float field, such
as the ``is_demo`` flag, is stored as 0/1 and cast back): on a CPU each torch op costs
microseconds whatever its size, and ``get`` is on the training hot path. Shapes come from the
first batch added or from ``specs``.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import torch
from torch import Tensor

from sacr2.transition import TRANSITION_FIELDS, default_of

Spec = tuple[tuple[int, ...], torch.dtype]  # per-transition shape, dtype

_STORED = torch.float32
_EXACT = {torch.float32, torch.float16, torch.bfloat16, torch.bool, torch.uint8, torch.int8, torch.int16}


def transition_specs(obs_dim: int, act_dim: int) -> dict[str, Spec]:
    """The specs of ``sacr2.transition.TRANSITION_FIELDS``, in its order, for these dims."""
    return {name: (f.size(obs_dim, act_dim), f.dtype) for name, f in TRANSITION_FIELDS.items()}


@dataclass(frozen=True)
class _Slot:
    start: int  # columns start:stop of the packed tensor
    stop: int
    shape: tuple[int, ...]
    dtype: torch.dtype


class TensorStorage:
    """Ring storage: once full, each add overwrites the oldest transitions."""

    def __init__(self, capacity: int, device: torch.device | str = "cpu",
                 specs: Mapping[str, Spec] | None = None) -> None:
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.capacity = int(capacity)
        self.device = torch.device(device)
        self.ptr = 0  # next slot to write
        self.size = 0
        self._data = torch.zeros(0, 0, dtype=_STORED, device=self.device)
        self._slots: dict[str, _Slot] = {}
        self._vectors: list[str] = []  # fields with a shape, in column order
        self._scalars: list[str] = []  # then the scalar fields, side by side
        self._splits: list[int] = []  # column widths: one per vector field, one for all scalars
        if specs is not None:
            self._allocate(specs)

    @staticmethod
    def _layout(specs: Mapping[str, Spec]) -> dict[str, _Slot]:
        """Each field's columns: the fields with a shape first, then the scalars side by side, so
        that unpacking is one split (and one unbind for the scalars) rather than a view per field."""
        order = [n for n, (shape, _) in specs.items() if shape] + [n for n, (shape, _) in specs.items() if not shape]
        slots, start = {}, 0
        for n in order:
            shape, dtype = specs[n]
            width = math.prod(shape)
            slots[n] = _Slot(start, start + width, tuple(shape), dtype)
            start += width
        return slots

    def _allocate(self, specs: Mapping[str, Spec]) -> None:
        for name, (_, dtype) in specs.items():
            if dtype not in _EXACT:
                raise TypeError(f"field {name!r}: {dtype} does not round-trip through {_STORED}")
        self._slots = self._layout(specs)
        self._vectors = [n for n, s in self._slots.items() if s.shape]
        self._scalars = [n for n, s in self._slots.items() if not s.shape]
        width = max((s.stop for s in self._slots.values()), default=0)
        self._splits = [self._slots[n].stop - self._slots[n].start for n in self._vectors]
        if self._scalars:
            self._splits.append(len(self._scalars))
        # empty, not zeros: memory is only touched as the ring fills (slots >= size are never
        # read), so a generous capacity costs nothing up front
        self._data = torch.empty(self.capacity, width, dtype=_STORED, device=self.device)

    @property
    def fields(self) -> list[str]:
        return list(self._slots)

    def __len__(self) -> int:
        return self.size

    def column(self, name: str) -> Tensor:
        """The whole-capacity view of one field, as stored (float32); rows >= len(self) hold garbage."""
        s = self._slots[name]
        return self._data[:, s.start] if not s.shape else self._data[:, s.start:s.stop].unflatten(1, s.shape)

    def add(self, batch: Mapping[str, Tensor]) -> Tensor:
        """Write a batch of transitions (leading dim n <= capacity); returns their slot indices."""
        if not self._slots:
            self._allocate({k: (tuple(v.shape[1:]), v.dtype) for k, v in batch.items()})
        if set(batch) != set(self._slots):
            raise KeyError(f"batch fields {sorted(batch)} differ from the stored fields {sorted(self._slots)}")
        n = next(iter(batch.values())).shape[0]
        if n > self.capacity:
            raise ValueError(f"a batch of {n} transitions does not fit a capacity of {self.capacity}")
        columns = []
        for name in self._vectors + self._scalars:
            x, s = batch[name], self._slots[name]
            if x.shape != (n, *s.shape):
                raise ValueError(f"field {name!r}: expected shape {(n, *s.shape)}, got {tuple(x.shape)}")
            columns.append(x.to(self.device, _STORED).reshape(n, -1))
        indices = (torch.arange(n, device=self.device) + self.ptr) % self.capacity
        self._data.index_copy_(0, indices, torch.cat(columns, 1))
        self.ptr = (self.ptr + n) % self.capacity
        self.size = min(self.size + n, self.capacity)
        return indices

    def gather(self, indices: Tensor) -> Tensor:
        """The packed rows at ``indices`` (see ``unpack``)."""
        return self._data.index_select(0, indices)

    def unpack(self, rows: Tensor) -> dict[str, Tensor]:
        """Packed rows -> a dict of fields (views of ``rows``, or casts for non-float32 fields)."""
        pieces = rows.split(self._splits, 1)
        out: dict[str, Tensor] = {}
        for name, piece in zip(self._vectors, pieces):
            s = self._slots[name]
            piece = piece if len(s.shape) == 1 else piece.unflatten(1, s.shape)
            out[name] = piece if s.dtype == _STORED else piece.to(s.dtype)
        if self._scalars:
            for name, piece in zip(self._scalars, pieces[-1].unbind(1)):
                dtype = self._slots[name].dtype
                out[name] = piece if dtype == _STORED else piece.to(dtype)
        return out

    def get(self, indices: Tensor) -> dict[str, Tensor]:
        return self.unpack(self.gather(indices))

    def state_dict(self) -> dict:
        return {
            "capacity": self.capacity, "ptr": self.ptr, "size": self.size,
            "specs": {n: (s.shape, s.dtype) for n, s in self._slots.items()},
            "data": self._data[:self.size].clone(),
        }

    def load_state_dict(self, state: Mapping) -> None:
        """Restore a ``state_dict``. Into a storage built with ``specs``, a state saved before a field
        existed loads too: that field gets its schema default (``sacr2.transition``), so a replay from an
        older checkpoint keeps training."""
        if state["capacity"] != self.capacity:
            raise ValueError(f"a storage of capacity {state['capacity']} cannot load into one of {self.capacity}")
        saved = dict(state["specs"])
        missing = [n for n in self._slots if n not in saved]
        unknown = [n for n in missing if default_of(n) is None]
        if unknown:
            raise KeyError(f"the saved replay has no field {', '.join(unknown)}, and it has no default")
        data = state["data"]
        if not missing:
            self._allocate(saved)
            self._data[:data.shape[0]].copy_(data)
        else:  # today's layout: each saved field's columns moved to its slot, the new ones filled
            for name, old in self._layout(saved).items():
                new = self._slots[name]
                self._data[:data.shape[0], new.start:new.stop].copy_(data[:, old.start:old.stop])
            for name in missing:
                s = self._slots[name]
                self._data[:data.shape[0], s.start:s.stop].fill_(default_of(name))
        self.ptr, self.size = int(state["ptr"]), int(state["size"])
