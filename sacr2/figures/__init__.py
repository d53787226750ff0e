"""Figures and tables of the paper from run folders: learning curves (rolling success rate, mean
and standard error over seeds, against env steps), per-variant summaries (env steps to 90%,
final success, solved seeds), robust aggregates (IQM with stratified bootstrap CIs, rliable) and
a Rerun blueprint to compare runs.

    python -m sacr2.figures RUN_DIRS... [--out DIR] [--name NAME] [--window 100] [--threshold 0.9]
    python -m sacr2.figures multirun --paper          # every paper figure whose runs exist
    python -m sacr2.figures multirun/sota --archive docs/results/runs/sota   # + result records to commit
    python -m sacr2.figures.compare RUN_DIRS...       # the rerun command comparing the runs
    python -m sacr2.figures.headline --write          # the README's headline table from the committed tables

Needs the ``figures`` extra (matplotlib, pandas, rliable).
"""
from .archive import archive_runs
from .curves import Curve, common_grid, mean_se, plot_panels, rolling_success, run_curve, seed_matrix, variant_curve
from .runs import (FiguresError, Run, Variant, common_overrides, find_run_dirs, group_runs, label_variants, load_run,
                   load_runs, matches)
from .summary import (after_solving, aggregate_table, auc, final_length, final_success, iqm, iqm_ci,
                      steps_to_threshold, summary_markdown, summary_table, write_tables)

__all__ = [
    "Curve", "FiguresError", "Run", "Variant", "after_solving", "aggregate_table", "archive_runs", "auc",
    "common_grid", "common_overrides", "final_length", "final_success", "find_run_dirs", "group_runs", "iqm",
    "iqm_ci", "label_variants", "load_run", "load_runs", "matches", "mean_se", "plot_panels", "rolling_success",
    "run_curve", "seed_matrix", "steps_to_threshold", "summary_markdown", "summary_table", "variant_curve",
    "write_tables",
]
