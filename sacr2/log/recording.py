"""The run's Rerun recording (run.rrd): learning curves on the env_step and update timelines,
and now and then one evaluation rollout with camera frames and its 3-D content."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb


def default_blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/train/success_rate", name="success rate"),
                rrb.TimeSeriesView(origin="/train/return", name="return"),
                rrb.TimeSeriesView(origin="/loss", name="losses"),
                rrb.TimeSeriesView(origin="/q", name="Q values"),
            ),
            rrb.Vertical(
                rrb.Spatial2DView(origin="/rollout/camera", name="rollout camera"),
                rrb.Spatial3DView(origin="/rollout/world", name="rollout 3-D"),
                rrb.TimeSeriesView(origin="/rollout/joints", name="joint positions"),
                rrb.TimeSeriesView(origin="/throughput", name="throughput"),
            ),
        ),
        collapse_panels=True,
    )


class Recording:
    """Owns one RecordingStream writing to ``path`` (and to a live viewer when ``spawn``)."""

    def __init__(self, path: Path, run_name: str, spawn: bool = False, append: bool = False) -> None:
        """``append``: a resumed run writes a new segment and merges it into ``path`` on close (a
        file sink cannot append); both carry the same recording id, so the viewer joins them."""
        self.stream = rr.RecordingStream("sacr2", recording_id=run_name)
        self.path = Path(path)
        self._merge_into = self.path if append and self.path.exists() else None
        target = self.path.with_suffix(".resumed.rrd") if self._merge_into else self.path
        self._target = target
        blueprint = default_blueprint()
        if spawn:
            self.stream.spawn(connect=False)
            self.stream.set_sinks(rr.FileSink(str(target)), rr.GrpcSink(), default_blueprint=blueprint)
        else:
            self.stream.save(str(target), default_blueprint=blueprint)
        self.stream.log("run", rr.TextDocument(run_name), static=True)

    def _at(self, env_step: int, update: int) -> None:
        self.stream.set_time("env_step", sequence=env_step)
        self.stream.set_time("update", sequence=update)

    def scalars(self, values: dict[str, float], env_step: int, update: int) -> None:
        self._at(env_step, update)
        for name, value in values.items():
            self.stream.log(name, rr.Scalars(float(value)))

    def rollout(self, frames: list[np.ndarray], tcp: np.ndarray, points: dict[str, tuple[np.ndarray, float]],
                qpos: np.ndarray, success: bool, env_step: int, update: int) -> None:
        """One evaluation episode: per-frame images, joints, TCP and the task's objects on the
        ``rollout_step`` timeline, plus the paths of those that move, all stamped with the
        training time they were taken at. ``points``: {name: ([T + 1, 3] positions, radius)}
        (``task_registry.scene_points``: the reach's target, the pick's cube and goal)."""
        self._at(env_step, update)
        self.stream.log("rollout/world/tcp_path", rr.LineStrips3D([tcp], colors=[[40, 140, 240]]))
        moving = {}
        for name, (path, radius) in points.items():
            if np.ptp(path, axis=0).max() > 1e-3:       # the pick's cube: a path, and a point per step
                moving[name] = (path, radius)
                self.stream.log(f"rollout/world/{name}_path", rr.LineStrips3D([path], colors=[[230, 160, 60]]))
            else:                                       # the reach's ball: one point for the rollout
                self.stream.log(f"rollout/world/{name}", rr.Points3D(path[:1], radii=radius, colors=[[230, 60, 60]]))
        self.stream.log("rollout/success", rr.Scalars(float(success)))
        for t in range(len(qpos)):
            self.stream.set_time("rollout_step", sequence=t)
            if t < len(frames):
                self.stream.log("rollout/camera", rr.Image(frames[t]).compress(jpeg_quality=85))
            self.stream.log("rollout/world/tcp", rr.Points3D(tcp[t][None], radii=0.01))
            for name, (path, radius) in moving.items():
                self.stream.log(f"rollout/world/{name}", rr.Points3D(path[t][None], radii=radius, colors=[[230, 60, 60]]))
            self.stream.log("rollout/joints", rr.Scalars(qpos[t]))
        self.stream.reset_time()

    def flush(self) -> None:
        self.stream.flush()

    def close(self) -> None:
        self.stream.flush()
        self.stream.disconnect()
        if self._merge_into is not None:
            merged = self.path.with_suffix(".merged.rrd")
            done = subprocess.run([sys.executable, "-m", "rerun", "rrd", "merge", str(self._merge_into),
                                   str(self._target), "-o", str(merged)], capture_output=True)
            if done.returncode == 0:  # otherwise both segments stay, each readable on its own
                os.replace(merged, self.path)
                self._target.unlink()
