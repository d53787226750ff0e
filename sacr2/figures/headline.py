"""The headline table of docs/results.md, written from the committed summary and aggregate tables.

Which rows it shows, under which labels, is data: ``docs/results/headline.yaml`` names, per row,
the table (``docs/results/<table>_summary.csv`` and ``_aggregate.csv``, as ``python -m
sacr2.figures --figure <table>`` writes them) and the variant in it. The table goes between two
markers in docs/results.md, so that redrawing a figure and then this command is all it takes to bring
its numbers up to date, and ``--check`` (run by the tests) fails while they are not.

    python -m sacr2.figures.headline                  # print the table
    python -m sacr2.figures.headline --write          # replace the block in docs/results.md
    python -m sacr2.figures.headline --check          # exit 1 if that block is stale
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import pandas as pd
import yaml

from .runs import FiguresError, one_line_errors

# the rows come from docs/results/headline.yaml; the markers say so to whoever edits the page
BEGIN = "<!-- headline table: docs/results/headline.yaml, python -m sacr2.figures.headline --write -->"
END = "<!-- end of headline table -->"
ROW_KEYS = ("label", "demos", "table", "variant")

HEADER = ("| variant | demos | seeds | env steps to 90% (solved) | final success | final success, IQM [95% CI] "
          "| area under the curve, IQM [95% CI] | final episode length | final success length |\n"
          "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")


@dataclass(frozen=True)
class Row:
    label: str
    demos: str
    table: str
    variant: str


def load_spec(path: str | Path) -> list[Row]:
    """The rows of ``path`` (a YAML mapping with a ``rows`` list of label/demos/table/variant)."""
    path = Path(path)
    try:
        spec = yaml.safe_load(path.read_text())
    except OSError as e:
        raise FiguresError(f"{path}: cannot read ({e.strerror})") from None
    except yaml.YAMLError as e:
        raise FiguresError(f"{path}: not YAML ({str(e).splitlines()[0]})") from None
    rows = spec.get("rows") if isinstance(spec, dict) else None
    if not isinstance(rows, list) or not rows:
        raise FiguresError(f"{path}: needs a non-empty list under 'rows'")
    out = []
    for i, r in enumerate(rows):
        if not isinstance(r, dict) or set(r) != set(ROW_KEYS):
            got = sorted(r) if isinstance(r, dict) else type(r).__name__
            raise FiguresError(f"{path}: rows[{i}] needs exactly the keys {', '.join(ROW_KEYS)} (got {got})")
        out.append(Row(**{k: str(r[k]) for k in ROW_KEYS}))
    return out


def _read(path: Path) -> pd.DataFrame:
    if not path.is_file():
        figure = path.stem.rsplit("_", 1)[0]
        raise FiguresError(f"{path}: no such table (draw it with python -m sacr2.figures --figure {figure})")
    # round_trip: the floats as written, so that the same table always prints the same digits
    return pd.read_csv(path, float_precision="round_trip").set_index("variant")


def _k(x: float) -> str:
    return f"{x / 1000:.1f}k"


def format_row(row: Row, s: pd.Series, a: pd.Series) -> str:
    """One markdown row from a variant's summary (``s``) and aggregate (``a``) entries."""
    n, solved = int(s.n_seeds), int(s.n_solved)
    if solved == 0:
        steps = f"— (0/{n})"
    elif solved == 1:  # one seed has no spread
        steps = f"{_k(s.steps_to_90_mean)} (1/{n})"
    else:
        steps = f"{_k(s.steps_to_90_mean)} ± {_k(s.steps_to_90_se)} ({solved}/{n})"
    return (f"| {row.label} | {row.demos} | {n} | {steps} | {s.final_success_mean:.2f} ± {s.final_success_se:.2f} | "
            f"{a.final_success_iqm:.2f} [{a.final_success_ci_low:.2f}, {a.final_success_ci_high:.2f}] | "
            f"{a.auc_iqm:.2f} [{a.auc_ci_low:.2f}, {a.auc_ci_high:.2f}] | "
            f"{s.final_length_mean:.1f} ± {s.final_length_se:.1f} | "
            f"{s.final_success_length_mean:.1f} ± {s.final_success_length_se:.1f} |")


def headline_table(rows: Sequence[Row], results: str | Path) -> str:
    """The markdown table of ``rows``, read from ``results/<table>_summary.csv`` and ``_aggregate.csv``."""
    results = Path(results)
    tables: dict[str, tuple[pd.DataFrame, pd.DataFrame]] = {}
    lines = [HEADER]
    for row in rows:
        if row.table not in tables:
            tables[row.table] = (_read(results / f"{row.table}_summary.csv"),
                                 _read(results / f"{row.table}_aggregate.csv"))
        summary, aggregate = tables[row.table]
        for t, name in ((summary, "summary"), (aggregate, "aggregate")):
            if row.variant not in t.index:
                raise FiguresError(f"{results / f'{row.table}_{name}.csv'}: no variant {row.variant!r} "
                                   f"(row {row.label!r}); it has: {', '.join(map(str, t.index))}")
        lines.append(format_row(row, summary.loc[row.variant], aggregate.loc[row.variant]))
    return "\n".join(lines)


def _block(text: str, path: Path) -> tuple[int, int]:
    """The character span between the markers' lines (the table's place)."""
    b, e = text.find(BEGIN), text.find(END)
    if b < 0 or e < 0 or e < b or text.count(BEGIN) > 1 or text.count(END) > 1:
        raise FiguresError(f"{path}: needs the table between one {BEGIN} line and one {END} line after it")
    return b + len(BEGIN) + 1, e


def replace_block(text: str, table: str, path: Path) -> str:
    start, end = _block(text, path)
    # blank lines apart from the markers, so that no markdown reader takes them into the table
    return text[:start] + "\n" + table + "\n\n" + text[end:]


def current_block(text: str, path: Path) -> str:
    start, end = _block(text, path)
    return text[start:end].strip("\n")


def _write_atomic(path: Path, text: str) -> None:
    # a failed write leaves the page as it was, never half a file
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, path.stat().st_mode & 0o7777)  # mkstemp's 0600 is not the page's mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@one_line_errors
def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sacr2.figures.headline",
                                 description="The headline table of docs/results.md from the committed summary tables.")
    ap.add_argument("--spec", default="docs/results/headline.yaml", help="the rows (default: %(default)s)")
    ap.add_argument("--results", default=None,
                    help="folder of the <table>_summary.csv/_aggregate.csv files (default: the spec's folder)")
    ap.add_argument("--readme", default="docs/results.md", help="the file holding the table (default: %(default)s)")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true", help="replace the table in --readme")
    mode.add_argument("--check", action="store_true", help="exit 1 if the table in --readme differs")
    args = ap.parse_args(argv)
    readme = Path(args.readme)
    rows = load_spec(args.spec)
    table = headline_table(rows, args.results or Path(args.spec).parent)
    if not (args.write or args.check):
        print(table)
        return 0
    try:
        text = readme.read_text()
    except OSError as e:
        raise FiguresError(f"{readme}: cannot read ({e.strerror})") from None
    if args.check:
        if current_block(text, readme) != table:
            print(f"{readme}: the headline table is stale; run python -m sacr2.figures.headline --write",
                  file=sys.stderr)
            return 1
        print(f"{readme}: headline table up to date ({len(rows)} rows)")
        return 0
    new = replace_block(text, table, readme)
    if new != text:
        _write_atomic(readme, new)
    print(f"wrote {readme} ({len(rows)} rows{'' if new != text else ', unchanged'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
