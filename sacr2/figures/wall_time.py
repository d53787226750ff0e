"""What a run cost in wall-clock time, read from its own log.

A run's ``train.log`` stamps every line, and the progress line comes every
``logger.progress_every_s`` seconds (60 by default). The training time is the sum of the gaps
between consecutive lines, each cut to three progress periods. A longer gap is a process that was
stopped (SIGSTOP while a benchmark ran) or gone (a session ended, the run later resumed from its
checkpoint), and that is not training time. Updates redone after a resume, since its last
checkpoint, are counted: they were paid for.

A result record keeps the figure as ``wall_time.yaml`` (:mod:`.archive`), since it does not keep
the log.
"""
from __future__ import annotations

import re
from datetime import datetime
from pathlib import Path

import yaml

from sacr2.log.run_folder import RUN_LOG

RECORD = "wall_time.yaml"
STAMP = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3})\]")


def log_seconds(log: Path, period_s: float = 60.0) -> float | None:
    """Training seconds in ``log`` (None if it has fewer than two stamped lines)."""
    stamps = []
    for line in Path(log).read_text(errors="replace").splitlines():
        m = STAMP.match(line)
        if m:
            stamps.append(datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S,%f"))
    if len(stamps) < 2:
        return None
    cap = 3 * period_s
    return float(sum(min((b - a).total_seconds(), cap) for a, b in zip(stamps, stamps[1:])))


def run_seconds(run_dir: Path, period_s: float = 60.0) -> float | None:
    """A run's training seconds: its record's ``wall_time.yaml``, else its log, else None."""
    run_dir = Path(run_dir)
    record = run_dir / RECORD
    if record.is_file():
        return float(yaml.safe_load(record.read_text())["seconds"])
    log = run_dir / RUN_LOG
    return log_seconds(log, period_s) if log.is_file() else None


def record_text(seconds: float) -> str:
    """``wall_time.yaml``'s text (rounded to the second: the same log gives the same bytes)."""
    return yaml.safe_dump({"seconds": int(round(seconds)),
                           "how": f"sum of the gaps between {RUN_LOG}'s lines, each cut to three progress periods"},
                          sort_keys=False)
