"""Checks a composed config before any work starts: a user mistake ends in one line naming the
key, the value and what is allowed.

The config files are the schema of keys. Hydra's struct mode refuses a plain unknown key
(``algo.batchsize=3``) and an unknown group option; ``+key=value`` and ``++key=value`` bypass
struct mode, so ``validate`` holds keys added that way to the same schema: they must be keys the
files define, or one of ``OPTIONAL_KEYS``.
"""
from __future__ import annotations

import difflib
import os
from collections.abc import Collection, Iterator
from typing import Any

from omegaconf import DictConfig, OmegaConf

from sacr2.keys import KEYS, Key
from sacr2.rules import NUMBER, UNIT
from sacr2.schedule import scaled, updates_for_config


class ConfigError(ValueError):
    """A value in the config that cannot be used; the message names the key."""


# Keys the run reads (with a default) although no config file sets them: besides the files' own
# keys, the only ones ``+key=value`` may add.
OPTIONAL_KEYS = tuple(key for key, k in KEYS.items() if k.optional)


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


def check_added_keys(added: Collection[str], schema: Collection[str],
                     optional: Collection[str] = OPTIONAL_KEYS) -> None:
    """Refuse a key added with ``+``/``++`` that is neither in ``schema`` (the keys of the config
    composed without the additions) nor ``optional``, naming the nearest valid key."""
    valid = set(schema) | set(optional)
    for key in added:
        if key not in valid:
            near = difflib.get_close_matches(key, sorted(valid), n=1)
            hint = f"; the nearest valid key is {near[0]}" if near else ""
            raise ConfigError(f"{key} is not a key of the config{hint}")


def check_plain_keys(keys: Collection[str], schema: Collection[str]) -> None:
    """Refuse a key overridden without ``+`` that is not in ``schema`` (the keys of the composed
    config: what Hydra's struct mode allows), naming the nearest valid key, or, for an optional
    key, the ``+`` that adds it."""
    for key in keys:
        if key in OPTIONAL_KEYS and key not in schema:
            raise ConfigError(f"{key} is set by no config file here: add it with +{key}=VALUE")
    check_added_keys(keys, schema, optional=())


def _check_box(low: Any, high: Any) -> None:
    low, high = list(low or []), list(high or [])
    if len(low) != 3 or len(high) != 3 or not all(NUMBER.check(a) and NUMBER.check(b) and a <= b for a, b in zip(low, high)):
        raise ConfigError(f"task.target_low={low} / task.target_high={high} are invalid: "
                          "expected two 3-vectors with low <= high")


# What one sub-env's worker process holds on the CPU simulation (its private memory, measured on a
# PickCube-v1 training run: ~200 MB each, ManiSkill and torch loaded), so that a count the machine
# cannot hold is refused before any is started.
WORKER_BYTES = 200 * 2**20


def _available_memory() -> int:
    return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")


def _check_num_envs(task: DictConfig) -> None:
    """The CPU simulation runs one process per sub-env: refuse more than the memory holds."""
    n, sim = int(task.num_envs), str(task.get("sim_backend", "physx_cpu"))
    if n <= 1 or sim not in ("physx_cpu", "cpu", "auto"):
        return
    if sim == "auto":
        import torch

        if torch.cuda.is_available():  # then auto is the GPU simulation, one process for all
            return
    limit = max(1, _available_memory() // WORKER_BYTES)
    if n > limit:
        raise ConfigError(f"task.num_envs={n} is invalid here: the CPU simulation runs one process per sub-env "
                          f"(~{WORKER_BYTES // 2**20} MB each), and this machine's available memory "
                          f"({_available_memory() / 2**30:.1f} GiB) holds at most {limit}")


def _check_env_steps(cfg: DictConfig) -> None:
    """A budget in env steps (conf/budget/env_steps.yaml) holds only with the updates it gives."""
    env_steps = cfg.budget.get("env_steps")
    if env_steps is None:
        return
    a = cfg.algo
    try:
        updates = updates_for_config(env_steps, a.random_steps, cfg.budget.warmup_scale, a.env_steps_per_update,
                                     a.updates_per_round, cfg.task.num_envs)
    except (TypeError, ValueError):
        return   # a value of the wrong kind: the key loop names it
    if updates <= 0:
        raise ConfigError(f"budget.env_steps={env_steps} is invalid: the {scaled(a.random_steps, cfg.budget.warmup_scale)} "
                          "random env steps before the first update (algo.random_steps x budget.warmup_scale) spend it; "
                          "expected more")
    if cfg.budget.updates != updates:
        raise ConfigError(f"budget.updates={cfg.budget.updates} disagrees with budget.env_steps={env_steps}, which is "
                          f"{updates} updates at this learner's pace: give one of them (budget=env_steps derives the "
                          "updates; resume= extends such a run with budget.env_steps=N)")


def _required(cfg: DictConfig, declared: Key) -> bool:
    if declared.optional:
        return False
    if declared.where is None:
        return True
    present, value = _get(cfg, declared.where[0])
    return present and value == declared.where[1]


def validate(cfg: DictConfig, added: Collection[str] = (), schema: Collection[str] = ()) -> None:
    """Raise ConfigError on the first value that breaks a rule, or the first required key that is
    absent (all but the optional ones, and those whose ``where`` the config does not meet).

    ``added``: the keys the command line added with ``+``/``++``, checked against ``schema``
    (see ``check_added_keys``) before any value.
    """
    check_added_keys(added, schema)
    _check_env_steps(cfg)   # before budget.updates is read: it follows from budget.env_steps
    for key, declared in KEYS.items():
        present, value = _get(cfg, key)
        if present and not declared.rule.check(value):
            raise ConfigError(f"{key}={value!r} is invalid: expected {declared.rule.text}")
        if not present and _required(cfg, declared):
            scope = f" with {declared.where[0]}={declared.where[1]}" if declared.where else ""
            raise ConfigError(f"{key} is missing: expected {declared.rule.text} (every shipped config{scope} "
                              f"sets it; add it to the file that left it out)")
    if cfg.algo.batch_size > cfg.buffer.capacity:
        raise ConfigError(f"algo.batch_size={cfg.algo.batch_size} is invalid: expected at most "
                          f"buffer.capacity={cfg.buffer.capacity}, the most transitions the replay holds")
    subset = cfg.algo.get("target_subset")
    if subset is not None and subset > cfg.algo.critics:
        raise ConfigError(f"algo.target_subset={subset} is invalid: expected at most algo.critics={cfg.algo.critics}")
    if cfg.buffer.kind == "two":
        frac = cfg.buffer.demo_fraction
        if not UNIT.check(frac):
            raise ConfigError(f"buffer.demo_fraction={frac!r} is invalid: expected {UNIT.text} with buffer.kind=two")
    if cfg.eval.every > 0 and cfg.eval.episodes == 0:
        raise ConfigError(f"eval.episodes=0 is invalid with eval.every={cfg.eval.every}: expected a positive "
                          "number of episodes (or eval.every=0 to switch evaluation off)")
    _check_num_envs(cfg.task)
    if cfg.demo.get("hold", False) and cfg.task.end_on_success:
        raise ConfigError("demo.hold=true is invalid with task.end_on_success=true: a demo that holds its pose "
                          "past its success needs episodes that go on after success (task.end_on_success=false)")
    if cfg.demo.get("source") == "planner" and cfg.task.id not in _planned_tasks():
        raise ConfigError(f"demo.source=planner: the motion planner plans demos for "
                          f"{', '.join(_planned_tasks())}, not task.id={cfg.task.id}; use demo=none, "
                          "or demo=file demo.path=FILE.h5 with a ManiSkill trajectory file of the task")
    if "target_low" in cfg.task or "target_high" in cfg.task:      # the reach's ball box
        _check_box(cfg.task.get("target_low"), cfg.task.get("target_high"))
    dev = str(cfg.device)   # its form is checked by its rule above; here, against the machine
    if dev.startswith("cuda"):
        import torch

        if not torch.cuda.is_available():
            raise ConfigError(f"device={dev}: this machine has no CUDA device that torch can use; use device=cpu")
