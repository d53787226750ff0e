"""Result records: the part of a run folder the figures read, small enough to commit.

A paper-budget run folder holds checkpoints and a Rerun recording (hundreds of MB); its figures
need only the episode outcomes and the resolved config. ``archive_runs`` writes, per run, under
``DEST/<run folder name>/``:

- ``metrics.csv.xz`` (episode, env_step, success, length);
- ``.hydra/`` (config and overrides) and ``provenance.yaml`` (the commit that produced it);
- ``wall_time.yaml``, its training time, from its log (:mod:`.wall_time`);
- ``scalars.csv.xz``, from the run's recording: the critics' values and the entropy (:mod:`.scalars`);
- ``eval.csv``, the run's evaluations (``eval.every``; sacr2.evaluation), as it is: a few dozen rows.

A record is itself a run folder for :func:`sacr2.figures.runs.load_runs`, a few tens of kB, so that
seeds run on different machines or days can be drawn together (``python -m sacr2.figures
docs/results/runs/sota multirun/sota``; a run present in both is counted once).
"""
from __future__ import annotations

import lzma
import shutil
from pathlib import Path
from typing import Sequence

from sacr2.log.provenance import PROVENANCE
from sacr2.log.run_folder import RUN_LOG

from .runs import CONFIG, EVALUATIONS, OVERRIDES, REQUIRED_COLUMNS, FiguresError, Run, is_run_dir, load_run, run_identity
from .wall_time import RECORD as WALL_TIME
from .wall_time import record_text as wall_time_text

ARCHIVED = "metrics.csv.xz"     # xz: a third of gzip's size on these columns; pandas reads both
# length: for the summary's final episode length; success_at_end and success_step: for runs with
# task.end_on_success=false, whose success is success_once and whose length is the time limit
KEPT_COLUMNS = (*REQUIRED_COLUMNS, "length", "success_at_end", "success_step")


def archive_runs(runs: Sequence[Run], dest: str | Path) -> list[Path]:
    """One record per run under ``dest``; the written folders, in the order of ``runs``.

    xz stores no time stamp and the CSV no float noise, so archiving the same run again writes
    the same bytes (git sees no change)."""
    # imported here, not with the package: python -m sacr2.figures.scalars would find its own
    # module already imported (runpy warns)
    from .scalars import RECORD as SCALARS
    from .scalars import record_text as scalars_text

    dest = Path(dest)
    # a record is never overwritten by another run's (two sweeps' 0_sac_s0, say): check all first
    names: dict[str, Run] = {}
    for run in runs:
        other = names.setdefault(run.path.name, run)
        if other is not run:
            raise FiguresError(f"--archive: {other.path} and {run.path} would both be {dest / run.path.name}; "
                               "archive them to different folders")
        there = dest / run.path.name
        if is_run_dir(there) and there.resolve() != run.path.resolve():
            if run_identity(load_run(there)) != run_identity(run):
                raise FiguresError(f"--archive: {there} holds another run (its config or seed differ from "
                                   f"{run.path}'s); archive to another folder")
    written = []
    for run in runs:
        folder = dest / run.path.name
        (folder / CONFIG.parent).mkdir(parents=True, exist_ok=True)
        # SCALARS: a record archived again has its scalars but no recording to draw them from
        for part in (CONFIG, OVERRIDES, Path(PROVENANCE), Path(SCALARS), Path(WALL_TIME), Path(EVALUATIONS)):
            if (run.path / part).is_file() and (run.path / part).resolve() != (folder / part).resolve():
                shutil.copyfile(run.path / part, folder / part)
        kept = [c for c in KEPT_COLUMNS if c in run.metrics]
        # Int64: success_step is empty where an episode failed
        _write_xz(folder / ARCHIVED, run.metrics[kept].astype("Int64").to_csv(index=False))
        scalars = scalars_text(run.path)
        if scalars is not None:
            _write_xz(folder / SCALARS, scalars)
        if (run.path / RUN_LOG).is_file() and run.wall_s is not None:  # a record's own was copied above
            (folder / WALL_TIME).write_text(wall_time_text(run.wall_s))
        written.append(folder)
    return written


def _write_xz(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(lzma.compress(text.encode(), preset=9 | lzma.PRESET_EXTREME))
    tmp.replace(path)      # an interrupted write leaves the old record whole
