"""A config written before some keys existed, read as the config of the same run today.

One function, ``upgrade``, serves every reader of a saved config: resuming a run folder
(``sacr2.__main__``), evaluating a checkpoint (``sacr2.evaluate``), comparing a relaunched run's
config with its folder's (``sacr2.log.run_folder``) and matching result records to figures
(``sacr2.figures.runs``). A record keeps its config as written; only its reading changes.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sacr2.keys import KEYS, NEW

# Keys added after runs were made, with the value that gives those runs' behaviour (each key's
# ``older``, sacr2.keys): a config without one reads as if it had that value. Only where its parent
# node exists (a config of demo=none has no demo.planner, and gets none), or where the parent is a
# top-level section added since (every config has every section: eval).
ADDED: dict[str, Any] = {key: k.older for key, k in KEYS.items() if k.older is not NEW}
# Keys split into several: each successor (a key whose ``was`` names the old one) takes the old
# key's value (one hidden-layer list, then one for the actor and one for the critics).
SPLIT: dict[str, tuple[str, ...]] = {
    old: tuple(key for key, k in KEYS.items() if k.was == old)
    for old in dict.fromkeys(k.was for k in KEYS.values() if k.was is not None)}


def upgrade_flat(flat: Mapping[str, Any]) -> dict[str, Any]:
    """A flattened config ({dotted key: leaf}) with ``SPLIT`` keys replaced and ``ADDED`` keys filled in."""
    out = dict(flat)
    for old, new in SPLIT.items():
        if old in out:
            value = out.pop(old)
            for key in new:
                out.setdefault(key, value)
    for key, value in ADDED.items():
        parent = key.rsplit(".", 1)[0] + "." if "." in key else ""   # "": the root, always there
        if key not in out and (key.count(".") == 1 or any(k.startswith(parent) for k in out)):
            out[key] = value
    return out


def upgrade(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """``upgrade_flat`` on a nested config (a plain dict or an OmegaConf container, resolved as it
    stands); returns a plain nested dict."""
    from omegaconf import DictConfig, OmegaConf

    tree = OmegaConf.to_container(cfg, resolve=False) if isinstance(cfg, DictConfig) else dict(cfg)
    flat = upgrade_flat(flatten(tree))
    out: dict[str, Any] = {}
    for key, value in flat.items():
        node = out
        *parents, leaf = key.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return out


def flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested config as {dotted key: leaf}; an empty mapping is a leaf, so that ``x: {}`` differs
    from a config without ``x``."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, Mapping) and v:
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out
