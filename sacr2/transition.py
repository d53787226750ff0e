"""The fields of a stored transition, declared once as data.

The n-step builder produces them, the storage lays them out, a replay from an older checkpoint
gets their defaults, and the update reads them from a batch. The module imports only torch, so
that the replay and the agent can both read it without depending on each other.

The discount factors already include gamma and the terminal mask, so the losses need no episode logic:
    y_1 = reward + discount * V(next_obs)                 (1-step target, eq. 3)
    y_n = nstep_return + nstep_discount * V(nstep_obs)    (n-step target of L_n)
and, with the value floor (an extension, sacr2/agent/sac.py), y <- max(y, mc_return).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal, get_args

import torch
from torch import Tensor

# Symbolic sizes, since the schema is fixed before the task says how large its spaces are.
Dim = Literal["obs", "act"]


@dataclass(frozen=True)
class Field:
    """One field: per transition, a tensor of ``shape`` (the leading number-of-transitions dimension
    left out) and ``dtype``. ``default`` is what transitions stored before the field existed hold
    when their replay is loaded; None where no value would leave training unchanged."""

    name: str
    shape: tuple[Dim, ...]
    dtype: torch.dtype
    doc: str
    default: float | None = None

    def __post_init__(self) -> None:
        # a Literal is not checked at run time, and a misspelt dim would otherwise surface only
        # when some storage is first built
        unknown = [d for d in self.shape if d not in get_args(Dim)]
        if unknown:
            raise ValueError(f"field {self.name!r}: unknown dims {unknown}, expected some of {get_args(Dim)}")

    def size(self, obs_dim: int, act_dim: int) -> tuple[int, ...]:
        """The per-transition shape once the dims are known."""
        dims = {"obs": obs_dim, "act": act_dim}
        return tuple(dims[d] for d in self.shape)


# In this order in every transition dict, hence in every batch and checkpoint.
TRANSITION_FIELDS: Mapping[str, Field] = MappingProxyType({f.name: f for f in (
    Field("obs", ("obs",), torch.float32, "observation"),
    Field("action", ("act",), torch.float32, "action"),
    Field("reward", (), torch.float32, "reward after reward assignment (SACR2 bonus / SQIL labels)"),
    Field("next_obs", ("obs",), torch.float32, "next observation"),
    Field("discount", (), torch.float32, "gamma * (1 - terminated)"),
    Field("nstep_return", (), torch.float32, "sum_{k<m} gamma^k r_{t+k}, m = min(n, steps to episode end)"),
    Field("nstep_obs", ("obs",), torch.float32, "observation m steps ahead"),
    Field("nstep_discount", (), torch.float32, "gamma^m * (1 - terminal within the m steps)"),
    Field("is_demo", (), torch.bool, "the transition comes from a demonstration"),
    # added after the first checkpoints: an unknown return is -inf, a floor that never binds
    Field("mc_return", (), torch.float32,
          "sum_k gamma^k r_{t+k} to the end of an episode that ended terminal; -inf otherwise",
          default=float("-inf")),
)})


def field_names() -> tuple[str, ...]:
    """The keys of a transition dict, in order (a sampled batch adds ``weight`` and ``index``)."""
    return tuple(TRANSITION_FIELDS)


def default_of(name: str) -> float | None:
    """What transitions stored before field ``name`` existed hold; None when it has no default or
    is no transition field."""
    field = TRANSITION_FIELDS.get(name)
    return None if field is None else field.default


def as_transitions(values: Mapping[str, Tensor]) -> dict[str, Tensor]:
    """``values`` as a transition dict: the schema's fields, in its order and dtypes (a tensor that
    already has its field's dtype is passed through, not copied)."""
    missing = [n for n in TRANSITION_FIELDS if n not in values]
    extra = [n for n in values if n not in TRANSITION_FIELDS]
    if missing or extra:
        raise KeyError(f"transition fields: missing {missing}, not in the schema {extra}")
    return {n: values[n].to(f.dtype) for n, f in TRANSITION_FIELDS.items()}
