"""Checks a composed config before any work starts: a user mistake ends in one line naming the
key, the value and what is allowed.

The config files are the schema of keys. Hydra's struct mode refuses a plain unknown key
(``algo.batchsize=3``) and an unknown group option; ``+key=value`` and ``++key=value`` bypass
struct mode, so ``validate`` holds keys added that way to the same schema: they must be keys the
files define, or one of ``OPTIONAL_KEYS``.
"""
from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Collection, Iterator, Sequence
from typing import Any

from omegaconf import DictConfig, OmegaConf


class ConfigError(ValueError):
    """A value in the config that cannot be used; the message names the key."""


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


Check = tuple[str, Callable[[Any], bool], str]

POSITIVE_INT = (lambda v: _int(v) and v > 0, "a positive integer")
NON_NEGATIVE_INT = (lambda v: _int(v) and v >= 0, "an integer >= 0")
POSITIVE = (lambda v: _number(v) and v > 0, "a number > 0")
NON_NEGATIVE = (lambda v: _number(v) and v >= 0, "a number >= 0")
UNIT = (lambda v: _number(v) and 0 <= v <= 1, "a number in [0, 1]")
OPEN_UNIT = (lambda v: _number(v) and 0 < v <= 1, "a number in (0, 1]")
BOOL = (lambda v: isinstance(v, bool), "true or false")
HIDDEN = (lambda v: isinstance(v, Sequence) and not isinstance(v, str) and len(v) > 0 and all(_int(h) and h > 0 for h in v),
          "a non-empty list of positive layer widths")


def one_of(*choices: str) -> tuple[Callable[[Any], bool], str]:
    return (lambda v: v in choices, "one of " + ", ".join(choices))


def auto_or(check: tuple[Callable[[Any], bool], str]) -> tuple[Callable[[Any], bool], str]:
    return (lambda v: v == "auto" or check[0](v), f"'auto' or {check[1]}")


RULES: dict[str, tuple[Callable[[Any], bool], str]] = {
    "seed": NON_NEGATIVE_INT,
    "torch_threads": POSITIVE_INT,
    "flush_denormal": BOOL,
    "numerics": one_of("native", "portable"),
    "algo.gamma": OPEN_UNIT,
    "algo.tau": OPEN_UNIT,
    "algo.lr_actor": POSITIVE,
    "algo.lr_critic": POSITIVE,
    "algo.lr_alpha": POSITIVE,
    "algo.init_alpha": POSITIVE,
    "algo.batch_size": POSITIVE_INT,
    "algo.env_steps_per_update": POSITIVE_INT,
    "algo.updates_per_round": POSITIVE_INT,
    "algo.actor_hidden": HIDDEN,
    "algo.critic_hidden": HIDDEN,
    "algo.critics": POSITIVE_INT,
    "algo.layer_norm": BOOL,
    "algo.target_subset": (lambda v: v is None or (_int(v) and v > 0), "null or a positive integer"),
    "algo.actor_q": one_of("min", "mean"),
    "algo.entropy_backup": BOOL,
    "algo.target_entropy": (lambda v: v is None or _number(v), "null or a number"),
    "algo.target_entropy_per_dim": (_number, "a number"),
    "algo.random_steps": NON_NEGATIVE_INT,
    "algo.pretrain_updates": NON_NEGATIVE_INT,
    "algo.l2": NON_NEGATIVE,
    "algo.nstep.enabled": BOOL,
    "algo.nstep.n": POSITIVE_INT,
    "algo.nstep.weight": NON_NEGATIVE,
    "algo.bc.enabled": BOOL,
    "algo.bc.weight": NON_NEGATIVE,
    "algo.bc.q_filter": BOOL,
    "algo.rewards.scheme": one_of("env", "sacr2", "sqil"),
    "algo.rewards.bonus": auto_or((lambda v: _number(v) and v >= 0, "a number >= 0 (a negative bonus would be a penalty)")),
    "algo.rewards.relabel": BOOL,
    "algo.rewards.horizon": auto_or((lambda v: _int(v) and v >= 2, "an integer >= 2")),
    "algo.rewards.horizon_no_demo": (lambda v: _int(v) and v >= 2, "an integer >= 2"),
    "algo.reset_to_demo": UNIT,
    "algo.value_floor": BOOL,
    "algo.value_ceiling": (lambda v: v is None or (_number(v) and v > 0), "null or a number > 0 (the largest return a task pays)"),
    "algo.compile": (lambda v: v in (True, False, "auto"), "true, false or auto"),
    "buffer.kind": one_of("one", "two"),
    "buffer.capacity": POSITIVE_INT,
    "buffer.per.enabled": BOOL,
    "buffer.per.alpha": NON_NEGATIVE,
    "buffer.per.beta0": UNIT,
    "buffer.per.eps": POSITIVE,
    "buffer.per.sacfd": BOOL,
    "buffer.per.lambda3": NON_NEGATIVE,
    "buffer.per.eps_demo": NON_NEGATIVE,
    "demo.initial": NON_NEGATIVE_INT,
    "demo.count": NON_NEGATIVE_INT,
    "buffer.demo_fraction": (lambda v: v is None or UNIT[0](v), f"null or {UNIT[1]}"),
    "demo.ratio": (lambda v: _number(v) and 0 <= v < 1, "a number in [0, 1)"),
    "budget.updates": POSITIVE_INT,
    "budget.warmup_scale": NON_NEGATIVE,
    "task.max_episode_steps": POSITIVE_INT,
    "task.success_reward": (_number, "a number"),
    "task.reward_mode": one_of("sparse", "dense", "normalized_dense"),
    "task.target_radius": POSITIVE,
    "task.num_envs": POSITIVE_INT,
    "task.render_size": POSITIVE_INT,
    "train.checkpoint_every": POSITIVE_INT,
    "train.log_every": POSITIVE_INT,
    "train.success_window": POSITIVE_INT,
    "logger.spawn": BOOL,
    "logger.rollout_every": NON_NEGATIVE_INT,
    "logger.progress": (lambda v: v in ("auto", True, False), "auto, true or false"),
    "logger.progress_every_s": POSITIVE,
}

# Keys the run reads (with a default) although no config file sets them: besides the files' own
# keys, the only ones ``+key=value`` may add.
OPTIONAL_KEYS = ("task.render_backend", "task.reward_mode")


def _planned_tasks() -> tuple[str, ...]:
    """The tasks with a demo script (sacr2.task_registry), imported only when demo=planner asks."""
    from sacr2.task_registry import planned_tasks

    return planned_tasks()


def _get(cfg: DictConfig, dotted: str) -> tuple[bool, Any]:
    node: Any = cfg
    for part in dotted.split("."):
        if not isinstance(node, DictConfig) or part not in node:
            return False, None
        node = node[part]
    return True, node


def config_keys(cfg: DictConfig | dict, prefix: str = "") -> Iterator[str]:
    """Every dotted key of ``cfg``, inner nodes included (``algo``, ``algo.nstep``, ``algo.nstep.n``)."""
    # Unresolved: a key's existence must not depend on whether its interpolation resolves here.
    tree = OmegaConf.to_container(cfg, resolve=False) if isinstance(cfg, DictConfig) else cfg
    for name, value in tree.items():
        key = f"{prefix}{name}"
        yield key
        if isinstance(value, dict):
            yield from config_keys(value, key + ".")


def check_added_keys(added: Collection[str], schema: Collection[str]) -> None:
    """Refuse a key added with ``+``/``++`` that is neither in ``schema`` (the keys of the config
    composed without the additions) nor optional, naming the nearest valid key."""
    valid = set(schema) | set(OPTIONAL_KEYS)
    for key in added:
        if key not in valid:
            near = difflib.get_close_matches(key, sorted(valid), n=1)
            hint = f"; the nearest valid key is {near[0]}" if near else ""
            raise ConfigError(f"{key} is not a key of the config{hint}")


def _check_box(low: Any, high: Any) -> None:
    low, high = list(low or []), list(high or [])
    if len(low) != 3 or len(high) != 3 or not all(_number(a) and _number(b) and a <= b for a, b in zip(low, high)):
        raise ConfigError(f"task.target_low={low} / task.target_high={high} are invalid: "
                          "expected two 3-vectors with low <= high")


def validate(cfg: DictConfig, added: Collection[str] = (), schema: Collection[str] = ()) -> None:
    """Raise ConfigError on the first value that breaks a rule; absent optional keys are skipped.

    ``added``: the keys the command line added with ``+``/``++``, checked against ``schema``
    (see ``check_added_keys``) before any value.
    """
    check_added_keys(added, schema)
    for key, (ok, allowed) in RULES.items():
        present, value = _get(cfg, key)
        if present and not ok(value):
            raise ConfigError(f"{key}={value!r} is invalid: expected {allowed}")
    if cfg.algo.batch_size > cfg.buffer.capacity:
        raise ConfigError(f"algo.batch_size={cfg.algo.batch_size} is invalid: expected at most "
                          f"buffer.capacity={cfg.buffer.capacity}, the most transitions the replay holds")
    subset = cfg.algo.get("target_subset")
    if subset is not None and subset > cfg.algo.critics:
        raise ConfigError(f"algo.target_subset={subset} is invalid: expected at most algo.critics={cfg.algo.critics}")
    if cfg.buffer.kind == "two":
        frac = cfg.buffer.demo_fraction
        if not UNIT[0](frac):
            raise ConfigError(f"buffer.demo_fraction={frac!r} is invalid: expected {UNIT[1]} with buffer.kind=two")
    if cfg.demo.get("source") == "planner" and cfg.task.id not in _planned_tasks():
        raise ConfigError(f"demo.source=planner: the motion planner plans demos for "
                          f"{', '.join(_planned_tasks())}, not task.id={cfg.task.id}; use demo=none, "
                          "or demo=file demo.path=FILE.h5 with a ManiSkill trajectory file of the task")
    if "target_low" in cfg.task or "target_high" in cfg.task:      # the reach's ball box
        _check_box(cfg.task.get("target_low"), cfg.task.get("target_high"))
    dev = str(cfg.device)
    if not (dev == "cpu" or dev == "cuda" or dev.startswith("cuda:")):
        raise ConfigError(f"device={dev!r} is invalid: expected cpu, cuda or cuda:N")
    if dev.startswith("cuda"):
        import torch

        if not torch.cuda.is_available():
            raise ConfigError(f"device={dev}: this machine has no CUDA device that torch can use; use device=cpu")
