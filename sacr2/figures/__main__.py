"""python -m sacr2.figures RUN_DIRS... : one experiment's curves, summary and aggregate tables."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from .curves import plot_panels, variant_curve, variant_eval_curve
from .paper import FIGURES
from .runs import FiguresError, common_overrides, group_runs, load_runs
from .summary import write_tables


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(
        prog="python -m sacr2.figures",
        description="Learning curves (success rate over a rolling window, mean and s.e. over seeds, against env "
                    "steps), a summary table and IQM aggregates of the runs under RUN_DIRS, seeds grouped into "
                    "variants by config.")
    ap.add_argument("runs", nargs="+", metavar="RUN_DIRS", help="run folders, or folders holding them (searched recursively)")
    # Not docs/results: a user's own runs drawn as --name sota would overwrite the committed results.
    ap.add_argument("--out", default="outputs/figures",
                    help="output folder (default: outputs/figures, which git ignores; the committed results "
                         "are written with --out docs/results)")
    ap.add_argument("--name", default="results", help="file stem: NAME.png, NAME_summary.md/.csv, NAME_aggregate.csv")
    ap.add_argument("--window", type=int, default=100, help="rolling window in episodes (default: 100, the paper's)")
    ap.add_argument("--threshold", type=float, default=0.9, help="success rate that counts as solved (default: 0.9)")
    ap.add_argument("--group-by", default=None, metavar="KEYS",
                    help="comma-separated config keys defining a variant (default: the whole config minus the seed)")
    ap.add_argument("--points", type=int, default=200, help="env-step grid points per curve (default: 200)")
    ap.add_argument("--title", default=None, help="figure title (default: the overrides all runs share)")
    ap.add_argument("--reps", type=int, default=5000, help="bootstrap replications for the CIs (default: 5000)")
    ap.add_argument("--paper", action="store_true",
                    help="write the paper's figures (ablation, sota, nodemo, ablation_star) that the runs allow, "
                         "instead of one figure of all variants")
    ap.add_argument("--figure", action="append", default=None, metavar="NAME",
                    help="only this figure (repeatable; implies --paper): the paper's ablation, sota, nodemo "
                         "and ablation_star, or one of the studies' figures: "
                         f"{', '.join(n for n in FIGURES if n not in ('ablation', 'sota', 'nodemo', 'ablation_star'))} "
                         "(each named in docs/reproducing.md). Each writes NAME.png and NAME_summary/_aggregate")
    ap.add_argument("--eval", action="store_true",
                    help="draw the evaluations' success_once (eval.csv, runs made with eval.every) instead of "
                         "the rolling training success")
    ap.add_argument("--archive", default=None, metavar="DIR",
                    help="also write each run's result record (episode outcomes and config, a few tens of kB, "
                         "to commit) to DIR/<run folder name>/; records are run folders for this command")
    ap.add_argument("--rerun", action="store_true",
                    help="also write NAME.rbl and print the rerun command comparing the runs' recordings")
    args = ap.parse_args(argv)
    if args.window < 1:
        ap.error("--window must be >= 1")
    if not 0 < args.threshold <= 1:
        ap.error("--threshold must be in (0, 1]")
    if args.figure:
        unknown = [f for f in args.figure if f not in FIGURES]
        if unknown:
            ap.error(f"--figure {unknown[0]!r} is not a figure; one of: {', '.join(FIGURES)}")
        args.paper = True
    return args


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    note = lambda m: print(m, file=sys.stderr)  # noqa: E731
    try:
        group_by = [k.strip() for k in args.group_by.split(",") if k.strip()] if args.group_by else None
        runs = load_runs(args.runs, warn=note)
        variants = group_runs(runs, group_by)
        out = Path(args.out)
        written: list[Path] = []
        undrawn: list[str] = []
        if args.paper:
            from . import paper

            for name in args.figure or paper.PAPER_FIGURES:
                res = paper.make_figure(variants, name, out, window=args.window, threshold=args.threshold,
                                        points=args.points, reps=args.reps, note=note)
                if res is not None:
                    written += list(res.files.values())
                elif args.figure:  # named, not "what the runs allow": its absence is the user's to know
                    undrawn.append(name)
        else:
            title = args.title or " ".join(common_overrides(variants)) or None
            if args.eval:
                curves = [variant_eval_curve(v, args.points) for v in variants]
            else:
                curves = [variant_curve(v, args.window, args.points) for v in variants]
            written.append(plot_panels([(title or "", curves)], out / f"{args.name}.png", window=args.window,
                                       kinds=["eval" if args.eval else "success"]))
            written += write_tables(variants, out, args.name, args.window, args.threshold, title, args.reps).values()
        if args.archive:
            from .archive import archive_runs

            written += archive_runs(runs, args.archive)
        if args.rerun:
            from .compare import rerun_command, write_blueprint
            import shlex

            bp = write_blueprint(out / f"{args.name}.rbl")
            written.append(bp)
            try:
                print("rerun:", shlex.join(rerun_command([r.path for r in runs], bp)))
            except FiguresError as e:  # figures written; only the recordings are missing
                note(f"note: {e}")
    except FiguresError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    for v in variants:
        print(f"{v.label}: {len(v)} seed(s) ({', '.join(map(str, v.seeds))})")
    for p in written:
        print(f"wrote {p}")
    if undrawn:
        print(f"error: --figure {', '.join(undrawn)}: no run under {', '.join(args.runs)} is one of its variants",
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
