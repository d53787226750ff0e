"""Run folders: finding them, reading them, and grouping seeds into variants.

A run folder is any folder holding ``metrics.csv`` and ``.hydra/config.yaml`` (a single run under
``outputs/train/...`` or one job of a multirun sweep under ``multirun/<date>/<n>_<algo>_s<seed>/``),
or ``metrics.csv.xz`` in place of ``metrics.csv`` (a result record, see :mod:`.archive`).
A *variant* is the set of runs whose resolved configs are equal once the seed and the keys that
cannot change what is learnt (logging, device, threads, checkpoint cadence) are left out.
"""
from __future__ import annotations

import functools
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np
import pandas as pd
import yaml

from sacr2.config_upgrade import flatten, upgrade_flat
from sacr2.log.run_folder import VARIANT_IGNORED_KEYS, is_ignored

from .wall_time import run_seconds

METRICS = "metrics.csv"
METRICS_FILES = (METRICS, METRICS + ".xz")    # a live run's, then a result record's
CONFIG = Path(".hydra") / "config.yaml"
OVERRIDES = Path(".hydra") / "overrides.yaml"
REQUIRED_COLUMNS = ("episode", "env_step", "success")
EVALUATIONS = "eval.csv"    # the run's evaluations (eval.every; sacr2.evaluation), a record's too

# Config keys (dotted, or a prefix ending in ".") that do not define an experiment: one list for the
# figures and the run folders (sacr2.log.run_folder, where the comments say why).
IGNORED_KEYS = VARIANT_IGNORED_KEYS


class FiguresError(Exception):
    """Bad input for the figures: the CLI prints it as one line and exits 2."""


def one_line_errors(main: Callable[[Sequence[str] | None], int]) -> Callable[[Sequence[str] | None], int]:
    """A command's ``main``, with a FiguresError printed as one line and exit status 2."""
    @functools.wraps(main)
    def wrapped(argv: Sequence[str] | None = None) -> int:
        try:
            return main(argv)
        except FiguresError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
    return wrapped


@dataclass
class Run:
    path: Path
    config: dict                      # the resolved config, nested
    overrides: list[str]              # .hydra/overrides.yaml (empty if absent)
    metrics: pd.DataFrame             # metrics.csv, one row per finished episode
    flat: dict = field(init=False)    # the config flattened to dotted keys

    def __post_init__(self) -> None:
        self.flat = upgrade_flat(flatten(self.config))  # records older than a key read as its old default

    @property
    def seed(self):
        return self.config.get("seed")

    @property
    def algo(self) -> str:
        return str(self.flat.get("algo.name", "?"))

    @property
    def success(self) -> np.ndarray:
        return self.metrics["success"].to_numpy(dtype=float)

    @functools.cached_property
    def evaluations(self) -> pd.DataFrame | None:
        """eval.csv (env_step, update, episodes, success_once, success_at_end, return, length), or
        None for a run made without evaluation."""
        path = self.path / EVALUATIONS
        if not path.is_file():
            return None
        try:
            return pd.read_csv(path)
        except Exception as e:  # noqa: BLE001 - pandas raises several types
            raise FiguresError(f"{path}: malformed {EVALUATIONS} ({type(e).__name__})")

    @property
    def env_step(self) -> np.ndarray:
        return self.metrics["env_step"].to_numpy(dtype=float)

    @property
    def last_step(self) -> float:
        return float(self.env_step[-1]) if len(self.metrics) else 0.0

    @functools.cached_property
    def wall_s(self) -> float | None:
        """Training time in seconds, from the run's log or its record (:mod:`.wall_time`); None if neither."""
        return run_seconds(self.path, float(self.flat.get("logger.progress_every_s") or 60.0))

    def __repr__(self) -> str:
        return f"Run({self.path}, algo={self.algo}, seed={self.seed}, episodes={len(self.metrics)})"


@dataclass
class Variant:
    """Seeds of one configuration. ``label`` is filled by :func:`label_variants`."""

    key: tuple
    runs: list[Run]
    label: str = ""

    @property
    def algo(self) -> str:
        return self.runs[0].algo

    @property
    def flat(self) -> dict:
        return self.runs[0].flat

    @property
    def seeds(self) -> list:
        return [r.seed for r in self.runs]

    def __len__(self) -> int:
        return len(self.runs)

    def __repr__(self) -> str:
        return f"Variant({self.label!r}, seeds={self.seeds})"


# --- reading -------------------------------------------------------------------------------

def metrics_file(path: Path) -> Path | None:
    return next((path / m for m in METRICS_FILES if (path / m).is_file()), None)


def is_run_dir(path: Path) -> bool:
    return metrics_file(path) is not None and (path / CONFIG).is_file()


def find_run_dirs(paths: Iterable[str | Path]) -> list[Path]:
    """Every run folder at or below each path, sorted; a path with none is an error."""
    found: list[Path] = []
    for p in map(Path, paths):
        if not p.exists():
            raise FiguresError(f"{p}: no such file or directory")
        if p.is_file():
            p = p.parent
        dirs = [p] if is_run_dir(p) else sorted({m.parent for name in METRICS_FILES for m in p.rglob(name)
                                                 if is_run_dir(m.parent)})
        if not dirs:
            raise FiguresError(f"{p}: no run folder here (a folder with {METRICS} and {CONFIG})")
        found += [d for d in dirs if d not in found]
    return found


def read_metrics(path: Path) -> pd.DataFrame:
    """metrics.csv (or .csv.xz), checked: the required columns, numbers, success in {0, 1}, env_step
    not decreasing."""
    try:
        df = pd.read_csv(path)
    except Exception as e:  # pandas raises several types (EmptyDataError, ParserError, ...)
        raise FiguresError(f"{path}: malformed {path.name} ({str(e).splitlines()[0] if str(e) else type(e).__name__})")
    missing = [c for c in REQUIRED_COLUMNS if c not in df.columns]
    if missing:
        raise FiguresError(f"{path}: malformed {path.name} (missing column {', '.join(missing)})")
    for c in REQUIRED_COLUMNS:
        values = pd.to_numeric(df[c], errors="coerce")
        if values.isna().any():
            row = int(values.isna().to_numpy().argmax()) + 2  # +1 header, +1 one-based
            raise FiguresError(f"{path}: malformed {path.name} (line {row}: {c}={df[c].iloc[row - 2]!r} is not a number)")
        df[c] = values
    if not df["success"].isin([0, 1]).all():
        raise FiguresError(f"{path}: malformed {path.name} (success must be 0 or 1)")
    if (np.diff(df["env_step"].to_numpy()) < 0).any():
        raise FiguresError(f"{path}: malformed {path.name} (env_step decreases)")
    return df


def load_run(path: str | Path) -> Run:
    path = Path(path)
    try:
        config = yaml.safe_load((path / CONFIG).read_text())
    except yaml.YAMLError as e:
        raise FiguresError(f"{path / CONFIG}: malformed YAML ({str(e).splitlines()[0]})")
    if not isinstance(config, dict):
        raise FiguresError(f"{path / CONFIG}: malformed config (not a mapping)")
    overrides: list[str] = []
    if (path / OVERRIDES).is_file():
        loaded = yaml.safe_load((path / OVERRIDES).read_text()) or []
        if not isinstance(loaded, list):
            raise FiguresError(f"{path / OVERRIDES}: malformed overrides (not a list)")
        overrides = [str(o) for o in loaded]
    return Run(path=path, config=config, overrides=overrides, metrics=read_metrics(metrics_file(path)))


def load_runs(paths: Iterable[str | Path], *, warn=print) -> list[Run]:
    """All runs under ``paths``. Runs with no finished episode yet are left out, with a note.

    One run found twice (same config and seed: a run folder and its result record) counts once,
    as the copy with more episodes."""
    paths = list(paths)
    runs: dict[tuple, Run] = {}
    for d in find_run_dirs(paths):
        run = load_run(d)
        if len(run.metrics) == 0:
            warn(f"note: {metrics_file(d)} has no episode yet; left out")
            continue
        key = run_identity(run)
        if key in runs:
            kept, dropped = sorted((runs[key], run), key=lambda r: -len(r.metrics))
            warn(f"note: {kept.path} and {dropped.path} are the same run (config and seed); "
                 f"counted once, as {kept.path} ({len(kept.metrics)} episodes)")
            run = kept
        runs[key] = run
    runs = list(runs.values())
    if not runs:
        raise FiguresError(f"{', '.join(map(str, paths))}: no run with a finished episode")
    return runs


# --- grouping ------------------------------------------------------------------------------

def config_key(run: Run, group_by: Sequence[str] | None = None) -> tuple:
    if group_by:
        return tuple((k, _hashable(run.flat.get(k))) for k in group_by)
    return tuple(sorted((k, _hashable(v)) for k, v in run.flat.items() if not is_ignored(k, IGNORED_KEYS)))


def run_identity(run: Run) -> tuple:
    """What makes two run folders the same run: the config that defines it, and the seed."""
    return config_key(run), _hashable(run.seed)


def group_runs(runs: Sequence[Run], group_by: Sequence[str] | None = None) -> list[Variant]:
    """Variants in order of first appearance, their runs sorted by seed, labelled."""
    unknown = [k for k in group_by or () if not any(k in r.flat for r in runs)]
    if unknown:
        raise FiguresError(f"--group-by: no run has config key {', '.join(unknown)}")
    groups: dict[tuple, list[Run]] = {}
    for run in runs:
        groups.setdefault(config_key(run, group_by), []).append(run)
    variants = [Variant(key, sorted(rs, key=lambda r: _sort_key(r.seed))) for key, rs in groups.items()]
    label_variants(variants, group_by)
    return variants


def _hashable(v):
    if isinstance(v, list):
        return tuple(map(_hashable, v))
    if isinstance(v, dict):     # an empty mapping: flatten keeps it as a leaf
        return tuple(sorted((k, _hashable(x)) for k, x in v.items()))
    return v


def _sort_key(v):
    return (0, v, "") if isinstance(v, (int, float)) else (1, 0, str(v))


# --- labels --------------------------------------------------------------------------------

def _fmt_value(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    return str(v)


def short_override(key: str, value: str) -> str:
    """``algo.rewards.bonus=10`` -> ``b=10``: the paper's names where it has them."""
    v = str(value).lower()
    flags = {
        "algo.rewards.relabel": ("relabel", "no relabel"),
        "algo.nstep.enabled": ("+L_n", "no L_n"),
        "algo.bc.enabled": ("+L_BC", "no L_BC"),
        "buffer.per.enabled": ("PER", "no PER"),
        "buffer.per.sacfd": ("SACfD PER", "standard PER"),
        "algo.bc.q_filter": ("Q-filter", "no Q-filter"),
        "algo.value_floor": ("value floor", "no value floor"),
    }
    if key in flags and v in ("true", "false"):
        return flags[key][0] if v == "true" else flags[key][1]
    names = {"algo.rewards.bonus": "b", "algo.rewards.horizon": "N", "algo.pretrain_updates": "pretrain",
             "algo.reset_to_demo": "reset", "algo.value_ceiling": "Q ceiling", "demo.initial": "initial demos", "algo.rewards.scheme": "rewards",
             "buffer.demo_fraction": "demo fraction", "algo.l2": "L2"}
    if key == "demo" and v == "none":
        return "no demos"
    if key == "variant":        # a named curve of conf/variant/: its name says it all
        return str(value)
    if key in names:
        return f"{names[key]}={value}"
    if "." not in key:          # a config group: buffer=two, budget=smoke, demo=file
        return f"{key}={value}"
    return f"{key.rsplit('.', 1)[-1]}={value}"


def override_tokens(run: Run) -> list[str]:
    """The run's overrides that define its experiment, shortened; ``algo=...`` and ignored keys dropped."""
    tokens = []
    for o in run.overrides:
        if "=" not in o:
            continue
        key, value = o.split("=", 1)
        key = key.lstrip("+~")
        if key == "algo" or is_ignored(key, IGNORED_KEYS) or key.startswith("hydra"):
            continue
        tokens.append(short_override(key, value))
    return tokens


def label_variants(variants: Sequence[Variant], group_by: Sequence[str] | None = None,
                   keep_algo: bool = True) -> list[str]:
    """Readable labels: algo name plus the overrides that differ between the variants.

    Overrides shared by every variant (``budget=smoke`` on all) are dropped; see
    :func:`common_overrides`. When two variants end up with the same label (same overrides,
    configs that differ some other way), the config keys that tell them apart are appended.
    ``keep_algo=False`` leaves the algo name out when it is the same for all (to tell apart
    variants already known to share it)."""
    if group_by:
        for v in variants:
            parts = []
            for k, val in v.key:
                parts.append(_fmt_value(val) if k == "algo.name" else short_override(k, _fmt_value(val)))
            v.label = " ".join(parts)
        return [v.label for v in variants]
    tokens = [override_tokens(v.runs[0]) for v in variants]
    common = set.intersection(*map(set, tokens)) if len(variants) > 1 else set(tokens[0]) if tokens else set()
    algos = {v.algo for v in variants}
    for v, toks in zip(variants, tokens):
        rest = [t for t in toks if t not in common]
        named = any(o.lstrip("+").startswith("variant=") for o in v.runs[0].overrides)  # names its algo too
        head = [v.algo] if (keep_algo or len(algos) > 1) and not named else []
        v.label = " ".join(head + rest) or "default"
    _disambiguate(variants)
    return [v.label for v in variants]


def common_overrides(variants: Sequence[Variant]) -> list[str]:
    """The override tokens every variant shares (for a figure's subtitle)."""
    if not variants:
        return []
    tokens = [override_tokens(v.runs[0]) for v in variants]
    common = set.intersection(*map(set, tokens))
    return [t for t in tokens[0] if t in common]


def _disambiguate(variants: Sequence[Variant]) -> None:
    by_label: dict[str, list[Variant]] = {}
    for v in variants:
        by_label.setdefault(v.label, []).append(v)
    for same in by_label.values():
        if len(same) < 2:
            continue
        flats = [dict(v.key) for v in same]
        keys = sorted({k for f in flats for k in f if len({_hashable(g.get(k)) for g in flats}) > 1})
        for v, f in zip(same, flats):
            extra = ", ".join(f"{k}={_fmt_value(f.get(k))}" for k in keys)
            v.label = f"{v.label} [{extra}]"


# --- selecting -----------------------------------------------------------------------------

def matches(flat: dict, spec: dict) -> bool:
    """Whether a flattened config has every ``key: value`` of ``spec`` (a value may be a predicate)."""
    for key, want in spec.items():
        have = flat.get(key)
        if callable(want):
            if not want(have):
                return False
        elif not _equal(have, want):
            return False
    return True


def _equal(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b or (isinstance(a, bool) and isinstance(b, bool) and a == b)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    return a == b
