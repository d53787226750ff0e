"""metrics.csv: one row per finished training episode, a function of config and seed alone.

Wall-clock figures (throughput) go to the Rerun recording, never here, so that two runs of the
same config and seed produce byte-identical files.
"""
from __future__ import annotations

import csv
import os
from collections import deque
from pathlib import Path

# success: at any step (ManiSkill's success_once); success_at_end: after the last step; success_step:
# the steps to the first success, empty for a failure. In the paper's setting (task.end_on_success)
# an episode ends at its success, so success_at_end = success and success_step = length there.
COLUMNS = ["episode", "env_step", "update", "success", "return", "length", "success_rate",
           "demo_transitions", "relabelled", "success_at_end", "success_step"]


class RollingRate:
    """Mean of the last ``window`` values (paper fig. 2: rolling window of 100 episodes)."""

    def __init__(self, window: int) -> None:
        self.values: deque[float] = deque(maxlen=window)

    def add(self, value: float) -> float:
        self.values.append(value)
        return sum(self.values) / len(self.values)

    def state_dict(self) -> dict:
        return {"window": self.values.maxlen, "values": list(self.values)}

    def load_state_dict(self, state: dict) -> None:
        self.values = deque(state["values"], maxlen=state["window"])


class MetricsCSV:
    """Appends rows and flushes each one, so a killed run keeps its curve up to the last episode.
    ``columns``: metrics.csv's by default; eval.csv's (sacr2.evaluation) for the evaluations."""

    def __init__(self, path: Path, keep_rows: int = 0, columns: list[str] = COLUMNS) -> None:
        """``keep_rows``: the rows a continuation keeps (its checkpoint's count); 0 starts the file
        anew, also over the rows of an earlier attempt that left no checkpoint."""
        self.path = Path(path)
        self.columns = list(columns)
        if keep_rows == 0:
            self.path.unlink(missing_ok=True)    # the header too: the attempt's code may have had other columns
        elif self.path.exists():
            self._truncate(keep_rows)
        new = not self.path.exists() or self.path.stat().st_size == 0
        self._file = open(self.path, "a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, lineterminator="\n")
        if new:
            self._writer.writeheader()
            self._file.flush()

    def _truncate(self, keep_rows: int) -> None:
        """On resume, drop rows written after the checkpoint (they will be produced again)."""
        lines = self.path.read_bytes().splitlines(keepends=True)[: keep_rows + 1]
        tmp = self.path.with_suffix(".csv.tmp")
        tmp.write_bytes(b"".join(lines))
        os.replace(tmp, self.path)

    def write(self, row: dict) -> None:
        try:
            self._writer.writerow({k: _fmt(row[k]) for k in self.columns})
            self._file.flush()
        except OSError as err:
            raise OSError(err.errno, f"{self.path}: could not append a row ({err.strerror})") from None

    def close(self) -> None:
        try:
            self._file.close()
        except OSError:  # a full disk already reported by write(); the rows before it are on disk
            pass


def _fmt(value: object) -> object:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    return value
