"""Compare runs in Rerun: a blueprint for the runs' own recordings, and the command to open them.

``python -m sacr2.figures.compare RUN_DIRS... [--out DIR] [--overlay]`` writes ``compare.rbl``
(time series of ``/train/success_rate``, ``/train/return``, the losses and Q values on the
``env_step`` timeline) and prints the ``rerun`` command that opens every run's ``run.rrd`` with
it: the viewer lists the recordings, one per run, and shows each with the same views.

The viewer draws one recording at a time; ``--overlay`` also writes ``compare.rrd``, a
recording made from the runs' metrics.csv with every seed's rolling success rate under
``/compare/<variant>/<seed>``, so that all runs share one plot.
"""
from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Sequence

import rerun as rr
import rerun.blueprint as rrb

from .curves import rolling_success
from .runs import FiguresError, find_run_dirs, group_runs, load_runs, one_line_errors

APP_ID = "sacr2"               # the application id of the training recordings (sacr2.log.recording)
OVERLAY_APP_ID = "sacr2_compare"
RERUN = Path(sys.executable).with_name("rerun")


def blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Grid(
            rrb.TimeSeriesView(origin="/train/success_rate", name="success rate"),
            rrb.TimeSeriesView(origin="/train/return", name="return"),
            rrb.TimeSeriesView(origin="/loss", name="losses"),
            rrb.TimeSeriesView(origin="/q", name="Q values"),
        ),
        rrb.TimePanel(timeline="env_step"),
        collapse_panels=True,
    )


def write_blueprint(path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    blueprint().save(APP_ID, str(path))
    return path


def rerun_command(run_dirs: Sequence[str | Path], blueprint_path: str | Path) -> list[str]:
    """``rerun RUN/run.rrd ... compare.rbl`` for the runs that have a recording."""
    rrds = [str(Path(d) / "run.rrd") for d in run_dirs if (Path(d) / "run.rrd").is_file()]
    if not rrds:
        raise FiguresError(f"{', '.join(map(str, run_dirs))}: no run.rrd in these runs")
    return [rerun_exe(), *rrds, str(blueprint_path)]


def rerun_exe() -> str:
    """The venv's ``rerun`` (same version as the SDK that wrote the recordings), else PATH's."""
    return str(RERUN) if RERUN.exists() else "rerun"


def write_overlay(run_dirs: Sequence[str | Path], path: str | Path, window: int = 100) -> Path:
    """A recording of every run's rolling success rate (from metrics.csv) under one origin."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    variants = group_runs(load_runs(run_dirs, warn=lambda m: print(m, file=sys.stderr)))
    stream = rr.RecordingStream(OVERLAY_APP_ID)
    stream.save(str(path), default_blueprint=rrb.Blueprint(
        rrb.TimeSeriesView(origin="/compare", name=f"success rate (rolling {window} episodes)"),
        rrb.TimePanel(timeline="env_step"), collapse_panels=True))
    for v in variants:
        for r in v.runs:
            entity = f"/compare/{rr.escape_entity_path_part(v.label)}/s{r.seed}"
            stream.send_columns(entity, indexes=[rr.TimeColumn("env_step", sequence=r.env_step.astype("int64"))],
                                columns=rr.Scalars.columns(scalars=rolling_success(r.success, window)))
    stream.flush()
    stream.disconnect()
    return path


@one_line_errors
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sacr2.figures.compare", description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="RUN_DIRS", help="run folders, or folders holding them")
    ap.add_argument("--out", default="outputs/compare", help="where compare.rbl (and compare.rrd) go")
    ap.add_argument("--overlay", action="store_true", help="also write compare.rrd: all runs' curves in one plot")
    ap.add_argument("--window", type=int, default=100)
    args = ap.parse_args(argv)
    dirs = find_run_dirs(args.runs)
    out = Path(args.out)
    bp = write_blueprint(out / "compare.rbl")
    print(shlex.join(rerun_command(dirs, bp)))
    if args.overlay:
        print(shlex.join([rerun_exe(), str(write_overlay(dirs, out / "compare.rrd", args.window))]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
