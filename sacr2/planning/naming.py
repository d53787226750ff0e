"""File-name tags for settings: demo sets planned with other settings never share a cache file."""
from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from typing import Any


def settings_suffix(tag: str, values: Mapping[str, Any], defaults: Mapping[str, Any]) -> str:
    """``tag`` and a hash of the settings in ``values`` that differ from ``defaults``; "" if none do.
    Keeps the default set's file name short and gives every other set its own."""
    changed = {k: v for k, v in values.items() if v != defaults.get(k)}
    if not changed:
        return ""
    return tag + hashlib.sha256(json.dumps(changed, sort_keys=True).encode()).hexdigest()[:8]
