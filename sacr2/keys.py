"""Every key of the composed config (conf/config.yaml and its groups), declared once.

A declaration holds what the code needs to know of a key besides its value:

* ``rule``: what values are allowed (``sacr2.rules``); ``sacr2.config.validate`` checks it. A key
  that may hold anything says so with a named rule (``rules.text``, ``rules.any_value``).
* ``field``: the ``sacr2.agent.SACConfig`` field it feeds (``sacr2.train.agent_config``), with
  ``convert`` where the config's value is not the field's (``algo.compile=auto``). An agent key's
  default is that field's default; conf/algo/sac.yaml states it again with its source, and
  tests/test_keys.py holds the two equal.
* ``older``: for a key added after runs were recorded, the value that gives those runs'
  behaviour (``sacr2.config_upgrade``); ``was``: for a key split out of an older one, that key.
  ``older`` is history, not the default: a later change of default must not change old records.
* ``optional``: read with a default although no config file sets it, so ``+key=value`` may add it.
  Every other key is required: ``sacr2.config.validate`` refuses a config without it, so that a
  user's own group file that leaves one out stops at once instead of running on a silent default.
* ``where``: ``(key, value)`` for a key that belongs to one choice of a group (the planner's
  settings, the reach's ball): required where that key holds that value, and free elsewhere.

Nothing here imports the agent or torch: the figures read records through this table.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sacr2.rules import (BOOL, HIDDEN, NON_NEGATIVE, NON_NEGATIVE_INT, NUMBER, OPEN_UNIT, POSITIVE, POSITIVE_INT,
                         UNIT, VECTOR3, Rule, any_value, at_least, auto_or, one_of, or_null, text)


class _New:
    """``Key.older`` of a key every recorded config has: nothing to fill in."""

    def __repr__(self) -> str:
        return "NEW"


NEW = _New()


@dataclass(frozen=True)
class Key:
    rule: Rule
    field: str | None = None
    convert: Callable[[Any, int], Any] | None = None   # (config value, the run's updates) -> field value
    older: Any = NEW
    was: str | None = None
    optional: bool = False
    where: tuple[str, Any] | None = None


def _compile_choice(setting: Any, updates: int) -> bool:
    # imported here: sacr2.agent pulls in torch, which a reader of records does not need
    from sacr2.agent.compile_choice import choose_compile

    return choose_compile(setting, updates)[0]


def _float_or_none(value: Any, _updates: int) -> float | None:
    # a yaml "100" is an int; the update's target clamp takes the field as a float either way
    return None if value is None else float(value)


DEVICE = Rule(lambda v: isinstance(v, str) and (v in ("cpu", "cuda") or (v.startswith("cuda:") and v[5:].isdigit())),
              "cpu, cuda or cuda:N")
TRAJECTORY_FILE = or_null(text("a ManiSkill trajectory file (.h5), demo=file's input"))
PLANNED = ("demo.source", "planner")        # the motion planner's keys (conf/demo/planner.yaml)
REACH = ("task.id", "ReachTarget-v1")       # the reach's ball (conf/task/reach.yaml)
PICK = ("task.id", "PickCube-v1")           # the pick's demo script (conf/task/pick.yaml)
STACK = ("task.id", "StackCube-v1")         # the stack's demo script (conf/task/stack.yaml)
PEG = ("task.id", "PegInsertionSide-v1")    # the peg's demo script (conf/task/peg.yaml)

KEYS: dict[str, Key] = {
    # -- the run (conf/config.yaml)
    "seed": Key(NON_NEGATIVE_INT),
    "device": Key(DEVICE),
    "resume": Key(any_value("null or a run folder to continue (read before the config, sacr2.__main__)")),
    "torch_threads": Key(POSITIVE_INT),
    "numerics": Key(one_of("native", "portable"), older="native"),
    "flush_denormal": Key(BOOL),
    "train.checkpoint_every": Key(POSITIVE_INT),
    "train.log_every": Key(POSITIVE_INT),
    "train.success_window": Key(POSITIVE_INT),
    "logger.spawn": Key(BOOL),
    "logger.rollout_every": Key(NON_NEGATIVE_INT),
    "logger.progress": Key(Rule(lambda v: v == "auto" or isinstance(v, bool), "auto, true or false")),
    "logger.progress_every_s": Key(POSITIVE, older=60),
    "eval.every": Key(NON_NEGATIVE_INT, older=0),
    "eval.episodes": Key(NON_NEGATIVE_INT, older=50),
    # -- the algorithm (conf/algo/sac.yaml, the presets over it)
    "algo.name": Key(text("the preset's name, in run folders' names")),
    "algo.gamma": Key(OPEN_UNIT, "gamma"),
    "algo.tau": Key(OPEN_UNIT, "tau"),
    "algo.lr_actor": Key(POSITIVE, "lr_actor"),
    "algo.lr_critic": Key(POSITIVE, "lr_critic"),
    "algo.lr_alpha": Key(POSITIVE, "lr_alpha"),
    "algo.init_alpha": Key(POSITIVE, "init_alpha"),
    "algo.actor_hidden": Key(HIDDEN, "actor_hidden", was="algo.hidden"),
    "algo.critic_hidden": Key(HIDDEN, "critic_hidden", was="algo.hidden"),
    "algo.critics": Key(POSITIVE_INT, "critics", older=2),
    "algo.layer_norm": Key(BOOL, "layer_norm", older=False),
    "algo.target_subset": Key(or_null(POSITIVE_INT), "target_subset", older=None),
    "algo.actor_q": Key(one_of("min", "mean"), "actor_q", older="min"),
    "algo.entropy_backup": Key(BOOL, "entropy_backup", older=True),
    "algo.target_entropy": Key(or_null(NUMBER), "target_entropy"),
    "algo.target_entropy_per_dim": Key(NUMBER, "target_entropy_per_dim", older=-1.0),
    "algo.l2": Key(NON_NEGATIVE, "l2"),
    "algo.nstep.enabled": Key(BOOL, "nstep"),
    "algo.nstep.n": Key(POSITIVE_INT),
    "algo.nstep.weight": Key(NON_NEGATIVE, "nstep_weight"),
    "algo.nstep.demos_only": Key(BOOL, "nstep_demos_only", older=False),
    "algo.bc.enabled": Key(BOOL, "bc"),
    "algo.bc.weight": Key(NON_NEGATIVE, "bc_weight"),
    "algo.bc.q_filter": Key(BOOL, "q_filter"),
    "algo.value_floor": Key(BOOL, "value_floor", older=False),
    "algo.value_ceiling": Key(or_null(Rule(POSITIVE.check, "a number > 0 (the largest return a task pays)")),
                              "value_ceiling", _float_or_none, older=None),
    "algo.compile": Key(Rule(lambda v: v is True or v is False or v == "auto", "true, false or auto"),
                        "compile", _compile_choice),
    "algo.batch_size": Key(POSITIVE_INT),
    "algo.env_steps_per_update": Key(POSITIVE_INT),
    "algo.updates_per_round": Key(POSITIVE_INT, older=1),
    "algo.random_steps": Key(NON_NEGATIVE_INT),
    "algo.pretrain_updates": Key(NON_NEGATIVE_INT),
    "algo.reset_to_demo": Key(UNIT),
    "algo.rewards.scheme": Key(one_of("env", "sacr2", "sqil")),
    "algo.rewards.bonus": Key(auto_or(Rule(NON_NEGATIVE.check, "a number >= 0 (a negative bonus would be a penalty)"))),
    "algo.rewards.relabel": Key(BOOL),
    "algo.rewards.horizon": Key(auto_or(at_least(2))),
    "algo.rewards.horizon_no_demo": Key(at_least(2)),
    # -- the replay (conf/buffer/)
    "buffer.kind": Key(one_of("one", "two")),
    "buffer.capacity": Key(POSITIVE_INT),
    "buffer.demo_fraction": Key(or_null(UNIT)),
    "buffer.per.enabled": Key(BOOL),
    "buffer.per.alpha": Key(NON_NEGATIVE),
    "buffer.per.beta0": Key(UNIT),
    "buffer.per.eps": Key(POSITIVE),
    "buffer.per.sacfd": Key(BOOL),   # feeds SACConfig.actor_term: agent_config's argument, not an algo key
    "buffer.per.lambda3": Key(NON_NEGATIVE),
    "buffer.per.eps_demo": Key(NON_NEGATIVE),
    # -- the demonstrations (conf/demo/)
    "demo.source": Key(one_of("none", "planner", "file")),
    "demo.path": Key(TRAJECTORY_FILE),
    "demo.count": Key(NON_NEGATIVE_INT),
    "demo.initial": Key(NON_NEGATIVE_INT),
    "demo.ratio": Key(Rule(lambda v: NUMBER.check(v) and 0 <= v < 1, "a number in [0, 1)")),
    "demo.seed": Key(NON_NEGATIVE_INT),
    "demo.keep_failures": Key(BOOL, where=PLANNED),
    "demo.hold": Key(BOOL, optional=True),    # planned demos only; absent: false (records before it)
    "demo.max_attempts": Key(or_null(POSITIVE_INT), where=PLANNED),
    "demo.planner.ik_tol": Key(POSITIVE, where=PLANNED),
    "demo.planner.ik_iters": Key(POSITIVE_INT, where=PLANNED),
    "demo.planner.ik_damping": Key(NON_NEGATIVE, where=PLANNED),
    "demo.planner.ik_restarts": Key(NON_NEGATIVE_INT, where=PLANNED),
    "demo.planner.ik_null_gain": Key(NON_NEGATIVE, where=PLANNED),
    "demo.planner.check_resolution": Key(POSITIVE, where=PLANNED),
    "demo.planner.rrt_timeout": Key(POSITIVE, where=PLANNED),
    "demo.planner.v_max": Key(POSITIVE, where=PLANNED),
    "demo.planner.a_max": Key(POSITIVE, where=PLANNED),
    "demo.planner.dt": Key(POSITIVE, where=PLANNED),
    "demo.planner.goal_depth": Key(or_null(NON_NEGATIVE), older=None, where=PLANNED),
    "demo.planner.goal_samples": Key(POSITIVE_INT, older=1, where=PLANNED),
    # -- the budget (conf/budget/)
    "budget.env_steps": Key(POSITIVE_INT, optional=True),   # conf/budget/env_steps.yaml: updates follow from it
    "budget.updates": Key(POSITIVE_INT),
    "budget.warmup_scale": Key(NON_NEGATIVE),
    # -- the task (conf/task/); an unknown id, robot or controller stops where the env is made
    "task.id": Key(text("a task id (sacr2.task_registry, or a ManiSkill env id)")),
    "task.robot": Key(text("a ManiSkill robot uid")),
    "task.control_mode": Key(text("a ManiSkill control mode of the robot")),
    "task.reward_mode": Key(one_of("sparse", "dense", "normalized_dense", "none"), optional=True),
    "task.max_episode_steps": Key(POSITIVE_INT),
    "task.success_reward": Key(NUMBER),
    "task.num_envs": Key(POSITIVE_INT),
    "task.end_on_success": Key(BOOL, older=True),
    "task.sim_backend": Key(one_of("auto", "physx_cpu", "cpu", "physx_cuda", "cuda", "gpu")),
    "task.render_backend": Key(text("a SAPIEN render backend (cpu, gpu, ...)"), optional=True),
    "task.render_size": Key(POSITIVE_INT),
    "task.target_radius": Key(POSITIVE, where=REACH),       # the reach's ball
    "task.target_low": Key(VECTOR3, where=REACH),
    "task.target_high": Key(VECTOR3, where=REACH),
    "task.grasp.pregrasp": Key(POSITIVE, where=PICK),       # the pick's demo script
    "task.grasp.height": Key(NUMBER, where=PICK),
    "task.grasp.settle_steps": Key(NON_NEGATIVE_INT, where=PICK),
    "task.grasp.close_steps": Key(POSITIVE_INT, where=PICK),
    "task.grasp.lift": Key(POSITIVE, where=PICK),
    "task.grasp.clearance": Key(NON_NEGATIVE, where=PICK),
    "task.grasp.v_max": Key(POSITIVE, where=PICK),
    "task.grasp.a_max": Key(POSITIVE, where=PICK),
    "task.grasp.hover": Key(POSITIVE, where=STACK),     # the stack's demo script, beside the pick's keys
    "task.grasp.drop": Key(NON_NEGATIVE, where=STACK),
    "task.grasp.release_steps": Key(POSITIVE_INT, where=STACK),
    "task.grasp.travel_v_max": Key(POSITIVE, where=STACK),
    "task.insert.pregrasp": Key(POSITIVE, where=PEG),        # the peg's demo script
    "task.insert.height": Key(NUMBER, where=PEG),
    "task.insert.settle_steps": Key(NON_NEGATIVE_INT, where=PEG),
    "task.insert.close_steps": Key(POSITIVE_INT, where=PEG),
    "task.insert.lift": Key(POSITIVE, where=PEG),
    "task.insert.standoff": Key(NON_NEGATIVE, where=PEG),
    "task.insert.refine": Key(NON_NEGATIVE_INT, where=PEG),
    "task.insert.tolerance": Key(POSITIVE, where=PEG),
    "task.insert.push": Key(NON_NEGATIVE, where=PEG),
    "task.insert.v_max": Key(POSITIVE, where=PEG),
    "task.insert.a_max": Key(POSITIVE, where=PEG),
    "task.insert.insert_v_max": Key(POSITIVE, where=PEG),
}

# The keys that feed the agent, by the SACConfig field each sets.
AGENT_FIELDS: dict[str, str] = {key: k.field for key, k in KEYS.items() if k.field is not None}
