"""Plan and record a request's demo file (sacr2.demos.request), and check a file against its key."""
from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from sacr2.demos.io import read_meta, write_meta
from sacr2.demos.request import DEFAULT_DIR, DemoRequest, default_demo_path, generation_params, planner_config, resolve
from sacr2.planning.recorder import GenerationStats, open_recording, record_demos

__all__ = ["DEFAULT_DIR", "cached_matches", "default_demo_path", "generate_demos", "generation_params",
           "planner_config", "record", "resolve_path"]

SOURCE_DESC = "sacr2 planner: pinocchio IK + OMPL RRTConnect + toppra, pd_joint_delta_pos tracking"


def resolve_path(demo: Mapping, task: Mapping) -> Path:
    """demo.path (relative to the launch directory under Hydra) or the parameter-keyed default."""
    request = resolve(demo, task)
    if request.path is None:
        raise ValueError(f"demo.source={request.source} has no demo file")
    return request.path


def matches(path: Path, params: Mapping) -> bool:
    """True if path exists and was generated with exactly these parameters (the request's key)."""
    if not (path.is_file() and path.with_suffix(".json").is_file()):
        return False
    try:
        return read_meta(path).get("params") == params
    except ValueError:  # corrupt json: not a usable cache
        return False


def cached_matches(path: Path, demo: Mapping, task: Mapping) -> bool:
    """True if path exists and was generated with exactly these parameters."""
    return matches(path, generation_params(demo, task))


def record(request: DemoRequest, path: Path | str, *, progress: bool = False) -> GenerationStats:
    """Plan and record the request's demo.count successful demos into path (.h5 + .json), atomically.

    The files appear under their final name only once complete, so an interrupted run never
    leaves a cache that looks valid.
    """
    from sacr2.envs import make_env

    if request.source != "planner":
        raise ValueError(f"demo.source={request.source}: only the planner records demos")
    path = Path(path)
    params = request.params
    partial = path.with_name(path.stem + ".partial.h5")
    env = open_recording(make_env(request.task, num_envs=1), partial, source_desc=SOURCE_DESC)
    try:
        try:
            script = request.script(request.planner, request.task, request.robot_base_pos)
            stats = record_demos(env, script, params["count"], params["seed"], max_attempts=request.max_attempts,
                                 keep_failures=params["keep_failures"], hold=bool(params.get("hold", False)),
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


def generate_demos(demo: Mapping, task: Mapping, path: Path | str, *, progress: bool = False) -> GenerationStats:
    """Plan and record demo.count successful demos of the task into path (see :func:`record`)."""
    return record(resolve(demo, task), path, progress=progress)
