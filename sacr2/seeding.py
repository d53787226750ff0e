"""Every random stream of a run derives from the run's seed and a stream name, so a run (and a
resumed run) is a function of its config and seed alone."""
from __future__ import annotations

import random
import zlib

import numpy as np
import torch


def derive_seed(seed: int, stream: str, index: int = 0) -> int:
    """A 31-bit seed for ``index``-th draw of a named stream (e.g. one per training episode)."""
    key = zlib.crc32(stream.encode())
    return int(np.random.SeedSequence([seed, key, index]).generate_state(1)[0] >> 1)


# Evaluation episodes (python -m sacr2.evaluate, and eval.every during training) reset with seeds
# above every seed derive_seed gives (31 bits), so they are never a training episode's or a demo's.
EVAL_SEED_BASE = 2**31


def eval_reset_seed(seed: int, episode: int) -> int:
    """The reset seed of evaluation episode ``episode`` of a run seeded ``seed``: in [2**31, 2**32)."""
    return EVAL_SEED_BASE + derive_seed(seed, "eval", episode)


def seed_everything(seed: int) -> torch.Generator:
    """Seed the global generators (network init, policy noise) and return the replay's own generator."""
    random.seed(seed)
    np.random.seed(derive_seed(seed, "numpy"))
    torch.manual_seed(derive_seed(seed, "torch"))
    return torch.Generator().manual_seed(derive_seed(seed, "replay"))
