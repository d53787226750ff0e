"""What obtaining a run's demos needs, resolved once from its demo and task configs: the source,
the file, and for planned demos the task's demo script and the cache key the file is checked
against. Everything after this (load, or plan and record) reads the request, not the configs, so
the task registry is asked once and the key is computed once."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from sacr2.planning.naming import settings_suffix
from sacr2.task_registry import demo_script, task_spec

if TYPE_CHECKING:  # the planner pulls in pinocchio: imported where a request plans
    from sacr2.planning.planner import PlannerConfig

SOURCES = ("none", "planner", "file")
DEFAULT_DIR = Path("outputs") / "demos"


def plain(cfg: Any) -> Any:
    """OmegaConf containers -> plain Python (a request holds no live config)."""
    try:
        from omegaconf import DictConfig, ListConfig, OmegaConf
    except ImportError:  # pragma: no cover
        return cfg
    if isinstance(cfg, (DictConfig, ListConfig)):
        return OmegaConf.to_container(cfg, resolve=True)
    return cfg


@dataclass(frozen=True)
class DemoRequest:
    """A run's demos, resolved: ``source`` none / file / planner; for planner, ``params`` is the
    cache key (every parameter the file's content depends on) and ``script`` the task's demo
    script class, built with ``planner`` and ``robot_base_pos``."""

    source: str
    task: dict[str, Any]
    path: Path | None = None
    count: int | None = None
    explicit_path: bool = False  # demo.path was given (a file the user named is never overwritten)
    params: dict[str, Any] | None = None
    script: type | None = None
    planner: "PlannerConfig | None" = None
    robot_base_pos: tuple[float, float, float] | None = None
    max_attempts: int | None = None

    @property
    def env_id(self) -> str:
        return str(self.task["id"])


def planner_config(demo: Mapping) -> PlannerConfig:
    """PlannerConfig from demo.planner (unknown keys are a user error), seeded by demo.seed."""
    from sacr2.planning.planner import PlannerConfig

    opts = dict(plain(demo.get("planner")) or {})
    known = set(PlannerConfig.__dataclass_fields__) - {"seed"}
    unknown = sorted(set(opts) - known)
    if unknown:
        raise ValueError(f"unknown demo.planner keys {unknown}; known: {sorted(known)}")
    return PlannerConfig(**opts, seed=int(demo.get("seed", 0)))


def _generation_params(demo: Mapping, task: Mapping, module: ModuleType, planner: PlannerConfig) -> dict[str, Any]:
    return {
        "env_id": str(task["id"]),
        "robot": str(task["robot"]),
        "control_mode": str(task["control_mode"]),
        "max_episode_steps": int(task["max_episode_steps"]),
        **module.demo_params(task),
        "count": int(demo["count"]),
        "seed": int(demo.get("seed", 0)),
        "keep_failures": bool(demo.get("keep_failures", False)),
        # Only when set, so the files recorded before the key existed keep their key.
        **({"hold": True} if demo.get("hold", False) else {}),
        "planner": {k: v for k, v in vars(planner).items() if k != "seed"},
    }


def _default_path(params: Mapping[str, Any], module: ModuleType, task: Mapping) -> Path:
    from sacr2.planning.planner import PlannerConfig

    name = (f"{params['env_id']}_{params['robot']}{module.demo_name(task)}_T{params['max_episode_steps']}"
            f"_n{params['count']}_s{params['seed']}")
    name += "_hold" if params.get("hold") else ""
    name += settings_suffix("_p", params["planner"], vars(PlannerConfig()))
    return DEFAULT_DIR / f"{name}.h5"


def _absolute(path: Path) -> Path:
    """A relative path from the launch directory under Hydra (which may have changed the cwd)."""
    if path.is_absolute():
        return path
    try:
        from hydra.utils import to_absolute_path

        return Path(to_absolute_path(str(path)))
    except (ImportError, ValueError):
        return path.resolve()


def resolve(demo: Mapping, task: Mapping) -> DemoRequest:
    """The request a demo config and a task config make (ValueError for an invalid source, a
    demo=file without a path, or planner demos for a task without a demo script)."""
    source = str(demo.get("source", "none"))
    if source not in SOURCES:
        raise ValueError(f"demo.source={source!r} is invalid: choose one of {', '.join(SOURCES)}")
    task = plain(task)
    count = demo.get("count")
    count = None if count is None else int(count)
    raw = demo.get("path")
    if source == "none":
        return DemoRequest("none", task, count=0)
    if source == "file":
        if not raw:
            raise ValueError("demo.source=file needs demo.path=FILE.h5")
        return DemoRequest("file", task, path=_absolute(Path(raw)), count=count, explicit_path=True)
    module, script = demo_script(str(task["id"]))
    planner = planner_config(demo)
    params = _generation_params(demo, task, module, planner)
    path = Path(raw) if raw else _default_path(params, module, task)
    max_attempts = demo.get("max_attempts")
    return DemoRequest("planner", task, path=_absolute(path), count=params["count"], explicit_path=bool(raw),
                       params=params, script=script, planner=planner,
                       robot_base_pos=tuple(task_spec(str(task["id"])).robot_base_pos),
                       max_attempts=None if max_attempts is None else int(max_attempts))


def default_demo_path(demo: Mapping, task: Mapping) -> Path:
    """outputs/demos/<env>_<robot><task part>_T<steps>_n<count>_s<seed>[_p<hash>].h5 (relative to
    cwd); the reach's task part is ``_r<radius>_box<low,high>`` (tasks/<task>_demo.py: demo_name).
    Planner settings other than PlannerConfig's defaults add ``_p`` and a hash of them, so demo
    sets planned differently (demo=planner_fast) never share a file."""
    module, _ = demo_script(str(task["id"]))
    task = plain(task)
    return _default_path(_generation_params(demo, task, module, planner_config(demo)), module, task)


def generation_params(demo: Mapping, task: Mapping) -> dict[str, Any]:
    """Everything the content of a generated file depends on (the cache key)."""
    module, _ = demo_script(str(task["id"]))
    return _generation_params(demo, plain(task), module, planner_config(demo))
