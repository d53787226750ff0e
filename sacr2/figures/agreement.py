"""``python -m sacr2.figures.agreement RECORD RUN``: whether a run reproduces a result record, and
where the two part if it does not.

It compares the episodes (metrics.csv: env step, success, length of each) and the logged scalars
(the critics' values, the temperature, the entropy: ``scalars.csv.xz``, or the run's recording),
row by row, and names each side's CPU and numerics mode from its provenance. A record made under
``numerics=portable`` is expected to agree with a rerun on any x86-64 CPU with AVX2
(docs/numerics.md); one made under ``numerics=native``, on the CPU kind it was made on only.
Exit status 0 if both agree in full, 1 if they part, 2 on a folder that cannot be read.
"""
from __future__ import annotations

import argparse
import io
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import pandas as pd

from sacr2.log.provenance import read_provenance
from sacr2.numerics import generation, widest_vectors

from .archive import KEPT_COLUMNS
from .runs import METRICS_FILES, FiguresError, metrics_file, one_line_errors, read_metrics
from .scalars import RECORD, record_text


@dataclass
class Parting:
    """How far two tables agree: ``same`` leading rows of ``total`` (the longer table's); the first
    row that differs (one-based; None where one table is a prefix of the other, or both are equal)
    and its differing columns, {column: (left, right)}."""

    same: int
    total: int
    row: int | None = None
    changes: dict | None = None

    @property
    def agree(self) -> bool:
        return self.same == self.total


def parting(a: pd.DataFrame, b: pd.DataFrame) -> Parting:
    """Compare ``a`` and ``b`` row by row over the columns they share."""
    cols = [c for c in a.columns if c in b.columns]
    n = min(len(a), len(b))
    left, right = a[cols].iloc[:n].reset_index(drop=True), b[cols].iloc[:n].reset_index(drop=True)
    differs = ~((left == right) | (left.isna() & right.isna())).all(axis=1)
    if differs.any():
        i = int(differs.to_numpy().argmax())
        changes = {c: (left.at[i, c], right.at[i, c]) for c in cols if left.at[i, c] != right.at[i, c]}
        return Parting(i, max(len(a), len(b)), i + 1, changes)
    return Parting(n, max(len(a), len(b)))


def _metrics(folder: Path) -> pd.DataFrame:
    path = metrics_file(folder)
    if path is None:
        raise FiguresError(f"{folder}: no {' or '.join(METRICS_FILES)}")
    df = read_metrics(path)
    return df[[c for c in KEPT_COLUMNS if c in df.columns]].astype("Int64")


def _scalars(folder: Path) -> pd.DataFrame | None:
    if (folder / RECORD).is_file():
        return pd.read_csv(folder / RECORD)
    text = record_text(folder)  # the same rounding as a record's, so that the two compare
    return None if text is None else pd.read_csv(io.StringIO(text))


def _machine(folder: Path) -> str:
    try:
        entries = read_provenance(folder)
    except ValueError as err:  # not YAML, or not a list of entries: the message names the file
        raise FiguresError(str(err)) from None
    if not entries:
        return "no provenance"
    seen = []
    for e in entries:
        cpu = e.get("cpu")  # entries older than the CPU's record have none
        mode = e.get("numerics", {}).get("mode", "native")
        if cpu:
            # what the CPU has beside what ATen ran (capped, an AVX-512 CPU runs AVX2 kernels); entries
            # before the family and model numbers were recorded have only the name
            has = widest_vectors(cpu.get("flags", []))
            parts = [generation(cpu.get("family"), cpu.get("model_number")), has and f"{has} CPU",
                     f"ATen {cpu['isa']} kernels"]
            seen.append(f"{cpu['model']} ({', '.join(p for p in parts if p)})")
        else:
            seen.append("CPU not recorded")
        seen[-1] += f", numerics={mode}"
    return "; then ".join(dict.fromkeys(seen))


@one_line_errors
def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m sacr2.figures.agreement", description=__doc__.splitlines()[0])
    p.add_argument("record", type=Path, help="a result record (docs/results/runs/...) or a run folder")
    p.add_argument("run", type=Path, help="the run folder to check against it")
    args = p.parse_args(argv)
    print(f"record: {args.record}: {_machine(args.record)}")
    print(f"run:    {args.run}: {_machine(args.run)}")
    episodes = parting(_metrics(args.record), _metrics(args.run))
    a, b = _scalars(args.record), _scalars(args.run)
    scalars = None if a is None or b is None else parting(a, b)
    for what, part in (("episodes", episodes), ("scalar logs", scalars)):
        if part is None:
            print(f"{what}: not compared (one side has none)")
        elif part.agree:
            print(f"{what}: all {part.total} agree")
        elif part.row is None:
            print(f"{what}: the first {part.same} of {part.total} agree; then one side ends")
        else:
            diff = ", ".join(f"{c} {x} vs {y}" for c, (x, y) in part.changes.items())
            print(f"{what}: the first {part.same} of {part.total} agree; they part at row {part.row} ({diff})")
    return 0 if episodes.agree and (scalars is None or scalars.agree) else 1


if __name__ == "__main__":
    sys.exit(main())
