"""A demo script's settings: read from the task config, and tagged in file names so that demo sets
planned with other settings never share a cache file."""
from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from typing import Any, TypeVar

S = TypeVar("S")


def settings_suffix(tag: str, values: Mapping[str, Any], defaults: Mapping[str, Any]) -> str:
    """``tag`` and a hash of the settings in ``values`` that differ from ``defaults``; "" if none do.
    Keeps the default set's file name short and gives every other set its own."""
    changed = {k: v for k, v in values.items() if v != defaults.get(k)}
    if not changed:
        return ""
    return tag + hashlib.sha256(json.dumps(changed, sort_keys=True).encode()).hexdigest()[:8]


def script_settings(cls: type[S], task: Mapping[str, Any], key: str) -> S:
    """The dataclass ``cls`` from ``task[key]`` (a demo script's keys: task.grasp, task.insert), with
    its defaults for the keys not given. A key that ``cls`` lacks is a user error naming the known ones."""
    opts = dict(task.get(key) or {})
    known = sorted(f.name for f in dataclasses.fields(cls))
    unknown = sorted(set(opts) - set(known))
    if unknown:
        raise ValueError(f"unknown task.{key} keys {unknown}; known: {known}")
    return cls(**opts)
