"""The training scalars a run logged to its Rerun recording (``run.rrd``: Q values, alpha, policy
entropy, losses, every ``logger.log_every`` updates), read back with Rerun's own chunk reader, as
numbers: the viewer draws them, this puts them side by side across runs.

    python -m sacr2.figures.scalars multirun/ablation --name q/mean --at 5000,10000,20000 --above 100

prints one row per run: the value at each env step (the last one logged at or before it, as the
viewer's latest-at), the largest value, and the last env step at which it was above ``--above``.
A result record keeps no recording, but ``--archive`` writes the critics' and the entropy's
scalars (``KEPT``) beside its metrics as ``scalars.csv.xz``, which this reads in its place.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from .runs import FiguresError, find_run_dirs, one_line_errors

RECORDING = "run.rrd"
RECORD = "scalars.csv.xz"      # a result record's copy of the scalars in KEPT
# what a record keeps: the critics' values and what sets the soft bonus (docs/results.md, fig. 2),
# and, under algo.value_ceiling, the share of 1-step targets the cap lowered (docs/pick.md)
KEPT = ("q/mean", "q/target_mean", "alpha", "policy/entropy", "q/target_capped")


def read_scalars(rrd: str | Path, names: Sequence[str], missing_ok: bool = False) -> dict[str, pd.DataFrame]:
    """{name: DataFrame(update, env_step, value)} sorted by update, for each scalar ``name``
    (an entity path, with or without its leading /) logged in ``rrd``; ``missing_ok``: leave out
    the names it does not hold instead of raising."""
    from rerun.chunk import RrdReader

    rrd = Path(rrd)
    if not rrd.is_file():
        raise FiguresError(f"{rrd}: no recording")
    wanted = {"/" + n.strip("/"): n for n in names}
    parts: dict[str, list[pd.DataFrame]] = {p: [] for p in wanted}
    seen: set[str] = set()
    try:
        for chunk in RrdReader(rrd).stream():
            path = chunk.entity_path
            if chunk.is_static or "update" not in chunk.timeline_names:
                continue
            seen.add(path)
            if path not in parts:
                continue
            batch = chunk.to_record_batch()
            column = next((c for c in batch.schema.names if c.endswith("Scalars:scalars")), None)
            if column is None:
                continue
            values = [v[0] if v is not None and len(v) else np.nan for v in batch.column(column).to_pylist()]
            parts[path].append(pd.DataFrame({"update": batch.column("update").to_numpy(zero_copy_only=False),
                                             "env_step": batch.column("env_step").to_numpy(zero_copy_only=False),
                                             "value": np.asarray(values, dtype=float)}))
    except (OSError, ValueError) as e:
        raise FiguresError(f"{rrd}: unreadable recording ({str(e).splitlines()[0]})") from None
    missing = [wanted[p] for p, v in parts.items() if not v]
    if missing and not missing_ok:
        have = sorted(p.lstrip("/") for p in seen if not p.startswith("/rollout"))
        raise FiguresError(f"{rrd}: no scalar {missing[0]!r} (it has: {', '.join(have) or 'none'})")
    # a resumed run's recording holds both segments: an update logged twice keeps its later value
    return {wanted[p]: pd.concat(v).drop_duplicates("update", keep="last").sort_values("update", ignore_index=True)
            for p, v in parts.items() if v}


def record_text(run_dir: Path) -> str | None:
    """What a record's ``scalars.csv.xz`` holds: the scalars in KEPT of ``run_dir``'s recording,
    one row per log (update, env_step, one column each), the same text for the same recording;
    None when ``run_dir`` has no recording."""
    rrd = Path(run_dir) / RECORDING
    if not rrd.is_file():
        return None
    series = read_scalars(rrd, KEPT, missing_ok=True)
    if not series:
        return None
    table = None
    for name, s in series.items():
        s = s.rename(columns={"value": name})
        table = s if table is None else table.merge(s, on=["update", "env_step"], how="outer")
    return table.sort_values("update").to_csv(index=False, float_format="%.6g", lineterminator="\n")


def has_scalars(run_dir: Path) -> bool:
    """Whether ``load_series`` has something to read: a recording, or a record's scalars."""
    return (Path(run_dir) / RECORDING).is_file() or (Path(run_dir) / RECORD).is_file()


def load_series(run_dir: Path, name: str) -> pd.DataFrame:
    """One scalar of a run folder (its recording) or of a result record (its scalars.csv.xz)."""
    run_dir = Path(run_dir)
    if not has_scalars(run_dir):
        raise FiguresError(f"{run_dir}: no {RECORDING} and no {RECORD}")
    if (run_dir / RECORDING).is_file():
        return read_scalars(run_dir / RECORDING, [name])[name]
    record = run_dir / RECORD
    table = pd.read_csv(record)
    kept = [c for c in table.columns if c not in ("update", "env_step")]
    column = next((c for c in kept if c.strip("/") == name.strip("/")), None)
    if column is None:
        raise FiguresError(f"{record}: no scalar {name!r} (it keeps: {', '.join(kept)})")
    s = table[["update", "env_step", column]].dropna()
    return s.set_axis(["update", "env_step", "value"], axis=1).reset_index(drop=True)


def value_at(series: pd.DataFrame, env_step: float) -> float:
    """The last value logged at or before ``env_step`` (NaN before the first)."""
    i = int(np.searchsorted(series["env_step"].to_numpy(), env_step, side="right")) - 1
    return float(series["value"].iloc[i]) if i >= 0 else float("nan")


def last_above(series: pd.DataFrame, level: float) -> int | None:
    """The env step of the last value above ``level``; None if none is."""
    above = series["env_step"].to_numpy()[series["value"].to_numpy() > level]
    return int(above[-1]) if len(above) else None


def _k(x: float) -> str:
    return f"{x / 1000:g}k"


def scalars_table(run_dirs: Sequence[Path], name: str, at: Sequence[float], above: float | None) -> str:
    head = ["run", *(f"{name} at {_k(a)}" for a in at), "max"]
    head += [f"last above {above:g}"] if above is not None else []
    lines = ["| " + " | ".join(head) + " |", "| --- |" + " ---: |" * (len(head) - 1)]
    for d in run_dirs:
        s = load_series(d, name)
        cells = [f"{value_at(s, a):.2f}" for a in at] + [f"{s['value'].max():.2f}"]
        if above is not None:
            last = last_above(s, above)
            cells.append("never" if last is None else _k(last))
        lines.append(f"| {d.name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


@one_line_errors
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sacr2.figures.scalars",
                                 description="A logged training scalar of each run, at given env steps.")
    ap.add_argument("runs", nargs="+", metavar="RUN_DIRS", help="run folders, or folders holding them")
    ap.add_argument("--name", default="q/mean", help="the scalar's entity path (default: %(default)s)")
    ap.add_argument("--at", default="5000,10000,20000,40000", help="comma-separated env steps (default: %(default)s)")
    ap.add_argument("--above", type=float, default=None, help="also the last env step with the scalar above this")
    args = ap.parse_args(argv)
    try:
        at = [float(a) for a in args.at.split(",") if a.strip()]
    except ValueError:
        ap.error(f"--at {args.at!r}: not a comma-separated list of env steps")
    dirs = find_run_dirs(args.runs)
    without = [d for d in dirs if not has_scalars(d)]
    if without and len(without) == len(dirs):
        raise FiguresError(f"{without[0]}: no {RECORDING} and no {RECORD} (a record archived before "
                           "records kept scalars; give its run folder)")
    for d in without:
        print(f"note: {d}: no {RECORDING} and no {RECORD}, skipped", file=sys.stderr)
    print(scalars_table([d for d in dirs if d not in without], args.name, at, args.above))
    return 0


if __name__ == "__main__":
    sys.exit(main())
