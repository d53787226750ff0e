"""Every key of the composed config is declared once (sacr2.keys), with a rule; the agent's keys
name the SACConfig field they feed, and conf/algo/sac.yaml states those fields' defaults."""
from __future__ import annotations

import dataclasses
import re
from functools import cache
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf, open_dict

from sacr2.agent import SACConfig
from sacr2.config import validate
from sacr2.config_upgrade import ADDED, flatten
from sacr2.keys import AGENT_FIELDS, KEYS, NEW

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
TASKS = sorted(p.stem for p in (CONF / "task").glob("*.yaml"))
GROUPS = ("algo", "variant", "budget", "buffer", "demo")


def _options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def _compose(*overrides: str):
    with initialize_config_dir(str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=True)


def _combinations() -> list[tuple[str, ...]]:
    """Each option of each group on each task, and each experiment with each variant it sweeps
    (on the task the experiment chooses: that is what it runs): every file that adds keys is
    composed at least once on each task, and every run an experiment makes is composed."""
    out = [(f"task={t}", f"{g}={o}") for t in TASKS for g in GROUPS for o in _options(g)]
    for name in _options("experiment"):
        variants = str(compose("config", [f"+experiment={name}"], return_hydra_config=True)
                       .hydra.sweeper.params.variant).split(",")
        out += [(f"+experiment={name}", f"variant={v}") for v in variants]
    return out


@cache
def _composed() -> dict[tuple[str, ...], DictConfig]:
    """{overrides: the composed config}, for every combination (one Hydra initialisation for all)."""
    with initialize_config_dir(str(CONF), version_base="1.3"):
        return {combo: compose("config", overrides=list(combo)) for combo in _combinations()}


def _leaves(cfg: DictConfig) -> dict:
    """The config's leaf keys (unresolved: a key's existence does not hang on an interpolation)."""
    return flatten(OmegaConf.to_container(cfg, resolve=False))


def test_every_key_of_every_composed_config_has_a_rule():
    missing = {key: combo for combo, cfg in _composed().items() for key in _leaves(cfg) if key not in KEYS}
    assert not missing, f"keys without a rule in sacr2.keys (with a config that has them): {missing}"


def test_every_declared_key_is_in_a_config_or_optional():
    seen = {key for cfg in _composed().values() for key in _leaves(cfg)}
    stale = sorted(key for key, k in KEYS.items() if key not in seen and not k.optional)
    assert not stale, f"declared in sacr2.keys but in no composed config: {stale}"


def test_every_composed_config_keeps_its_rules():
    """The files' own values pass every rule and relation (a preset that broke one could not run)."""
    for cfg in _composed().values():
        validate(cfg)


def test_the_agents_keys_feed_every_field_of_its_config_once():
    fields = [f.name for f in dataclasses.fields(SACConfig)]
    assert sorted(AGENT_FIELDS.values()) == sorted(set(fields) - {"actor_term"})  # actor_term: buffer.per.sacfd
    assert all(key.startswith("algo.") for key in AGENT_FIELDS)


def test_algo_sac_states_the_agents_defaults_and_declares_each_of_its_keys():
    """conf/algo/sac.yaml, the base every preset composes on: each key that feeds the agent holds
    SACConfig's default (through the key's conversion, at no budget: compile=auto is off), and no
    key of it lacks a declaration."""
    flat = flatten(OmegaConf.to_container(_compose("algo=sac").algo, resolve=True), "algo.")
    assert not sorted(set(flat) - set(KEYS))
    defaults = {f.name: (f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default)
                for f in dataclasses.fields(SACConfig)}
    for key, field in AGENT_FIELDS.items():
        convert = KEYS[key].convert
        value = convert(flat[key], 0) if convert is not None else flat[key]
        assert value == defaults[field] and type(value) is type(defaults[field]), (key, flat[key], defaults[field])


def test_older_records_read_as_declared_and_each_value_keeps_its_rule():
    assert ADDED == {key: k.older for key, k in KEYS.items() if k.older is not NEW}
    for key, value in ADDED.items():
        assert KEYS[key].rule.check(value), (key, value)


@pytest.mark.parametrize("key, value", [
    ("demo.planner.ik_iters", 0), ("task.grasp.close_steps", 0), ("task.sim_backend", "vulkan"),
    ("demo.source", "youtube"), ("task.target_low", [0, 0]), ("demo.max_attempts", -1), ("algo.name", ""),
])
def test_a_key_once_unruled_now_refuses_a_bad_value(key, value):
    from sacr2.config import ConfigError

    cfg = _compose("task=pick" if key.startswith("task.grasp") else "task=reach")
    OmegaConf.update(cfg, key, value)
    with pytest.raises(ConfigError, match=rf"^{key}=.* is invalid: expected "):
        validate(cfg)


@pytest.mark.parametrize("overrides, key, scope", [
    (("demo=file",), "demo.initial", ""),                 # once read as 0: no demos in the buffer at all
    (("demo=planner",), "demo.ratio", ""),
    ((), "flush_denormal", ""),
    ((), "logger.progress_every_s", ""),
    (("demo=planner",), "demo.planner.ik_tol", " with demo.source=planner"),
    (("task=reach",), "task.target_low", " with task.id=ReachTarget-v1"),
    (("task=pick",), "task.grasp.lift", " with task.id=PickCube-v1"),
])
def test_a_required_key_left_out_is_refused_by_name(overrides, key, scope):
    from sacr2.config import ConfigError

    cfg = _compose(*overrides)
    parent, _, leaf = key.rpartition(".")
    node = OmegaConf.select(cfg, parent) if parent else cfg
    with open_dict(node):
        del node[leaf]
    with pytest.raises(ConfigError, match=rf"^{re.escape(key)} is missing: expected .* \(every shipped config"
                                          rf"{re.escape(scope)} sets it"):
        validate(cfg)


@pytest.mark.parametrize("overrides, absent", [
    (("demo=file",), "demo.planner"),       # the planner's settings belong to demo=planner alone
    (("demo=none",), "demo.keep_failures"),
    (("task=pick",), "task.target_low"),    # the reach's ball is not the pick's
    (("task=reach",), "task.grasp"),
])
def test_a_key_of_another_choice_may_be_absent(overrides, absent):
    cfg = _compose(*overrides)
    assert OmegaConf.select(cfg, absent) is None
    validate(cfg)


def test_every_recorded_config_read_as_declared_keeps_every_rule():
    """A record's config, upgraded, is what resume= checks: keys added after it was made are filled
    with their ``older`` value, so requiring every key refuses no run folder made before it."""
    from sacr2.config_upgrade import upgrade

    configs = sorted((ROOT / "docs" / "results" / "runs").glob("*/*/.hydra/config.yaml"))
    assert len(configs) > 100
    for path in configs:
        validate(OmegaConf.create(upgrade(OmegaConf.load(path))))
