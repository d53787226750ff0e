"""This project's tasks: ManiSkill task definitions (importing the package registers them with
gym) and, per task, what sacr2 needs to know of it beside ManiSkill's code: ``<task>.py`` (env id,
robot base pose, the objects a rollout draws) and ``<task>_demo.py`` (the motion-planned demos,
built on sacr2.planning). sacr2 reaches them only through sacr2.task_registry.
"""
from __future__ import annotations

from tasks import reach  # noqa: F401  (registers ReachTarget-v1)

__all__ = ["reach"]
