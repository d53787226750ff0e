"""Generate a demo file from a task config and a demo config (conf/demo/planner.yaml)."""
from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from sacr2.demos.io import read_meta, write_meta
from sacr2.planning.naming import settings_suffix
from sacr2.planning.planner import PlannerConfig
from sacr2.planning.recorder import GenerationStats, open_recording, record_demos
from sacr2.task_registry import demo_script, task_spec

DEFAULT_DIR = Path("outputs") / "demos"


def _plain(cfg: Any) -> Any:
    try:
        from omegaconf import DictConfig, ListConfig, OmegaConf
    except ImportError:  # pragma: no cover
        return cfg
    if isinstance(cfg, (DictConfig, ListConfig)):
        return OmegaConf.to_container(cfg, resolve=True)
    return cfg


def planner_config(demo: Mapping) -> PlannerConfig:
    """PlannerConfig from demo.planner (unknown keys are a user error), seeded by demo.seed."""
    opts = dict(_plain(demo.get("planner")) or {})
    known = set(PlannerConfig.__dataclass_fields__) - {"seed"}
    unknown = sorted(set(opts) - known)
    if unknown:
        raise ValueError(f"unknown demo.planner keys {unknown}; known: {sorted(known)}")
    return PlannerConfig(**opts, seed=int(demo.get("seed", 0)))


def generation_params(demo: Mapping, task: Mapping) -> dict[str, Any]:
    """Everything the content of a generated file depends on (the cache key)."""
    module, _ = demo_script(str(task["id"]))
    return {
        "env_id": str(task["id"]),
        "robot": str(task["robot"]),
        "control_mode": str(task["control_mode"]),
        "max_episode_steps": int(task["max_episode_steps"]),
        **module.demo_params(task),
        "count": int(demo["count"]),
        "seed": int(demo.get("seed", 0)),
        "keep_failures": bool(demo.get("keep_failures", False)),
        "planner": {k: v for k, v in vars(planner_config(demo)).items() if k != "seed"},
    }


def default_demo_path(demo: Mapping, task: Mapping) -> Path:
    """outputs/demos/<env>_<robot><task part>_T<steps>_n<count>_s<seed>[_p<hash>].h5 (relative to
    cwd); the reach's task part is ``_r<radius>_box<low,high>`` (tasks/<task>_demo.py: demo_name).
    Planner settings other than PlannerConfig's defaults add ``_p`` and a hash of them, so demo
    sets planned differently (demo=planner_fast) never share a file."""
    p = generation_params(demo, task)
    module, _ = demo_script(p["env_id"])
    name = (f"{p['env_id']}_{p['robot']}{module.demo_name(task)}_T{p['max_episode_steps']}"
            f"_n{p['count']}_s{p['seed']}")
    name += settings_suffix("_p", p["planner"], vars(PlannerConfig()))
    return DEFAULT_DIR / f"{name}.h5"


def resolve_path(demo: Mapping, task: Mapping) -> Path:
    """demo.path (relative to the launch directory under Hydra) or the parameter-keyed default."""
    raw = demo.get("path")
    path = Path(raw) if raw else default_demo_path(demo, task)
    if not path.is_absolute():
        try:
            from hydra.utils import to_absolute_path

            path = Path(to_absolute_path(str(path)))
        except (ImportError, ValueError):
            path = path.resolve()
    return path


def cached_matches(path: Path, demo: Mapping, task: Mapping) -> bool:
    """True if path exists and was generated with exactly these parameters."""
    if not (path.is_file() and path.with_suffix(".json").is_file()):
        return False
    try:
        return read_meta(path).get("params") == generation_params(demo, task)
    except ValueError:  # corrupt json: not a usable cache
        return False


def generate_demos(demo: Mapping, task: Mapping, path: Path | str, *, progress: bool = False) -> GenerationStats:
    """Plan and record demo.count successful demos into path (.h5 + .json), atomically.

    The files appear under their final name only once complete, so an interrupted run never
    leaves a cache that looks valid.
    """
    from sacr2.envs import make_env

    path = Path(path)
    params = generation_params(demo, task)
    partial = path.with_name(path.stem + ".partial.h5")
    env = open_recording(make_env(task, num_envs=1), partial,
                         source_desc="sacr2 planner: pinocchio IK + OMPL RRTConnect + toppra, pd_joint_delta_pos tracking")
    try:
        try:
            _, script_cls = demo_script(params["env_id"])
            script = script_cls(planner_config(demo), _plain(task), task_spec(params["env_id"]).robot_base_pos)
            stats = record_demos(env, script, params["count"], params["seed"],
                                 max_attempts=demo.get("max_attempts"), keep_failures=params["keep_failures"],
                                 progress=progress)
        finally:
            env.close()  # writes the json (RecordEpisode)
    except BaseException:
        partial.unlink(missing_ok=True)
        partial.with_suffix(".json").unlink(missing_ok=True)
        raise
    write_meta(partial, {"params": params, "stats": stats.summary(), "mean_length": stats.mean_length})
    os.replace(partial.with_suffix(".json"), path.with_suffix(".json"))
    os.replace(partial, path)
    return stats
