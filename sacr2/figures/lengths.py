"""Success length: how many env steps the *successful* episodes take, over training.

SACR2's bonus b is paid per step of a successful episode's last N - 1 non-final transitions, so it
can make a slow success worth more than a fast one (docs/horizon.md). The success rate cannot show
that; the length of the successes can, and when it starts to grow separates the causes (the demos'
speed early on, demo exhaustion mid-run, bootstrapped bonus values late).

* **final success length**: the median length of the successes among the last ``window`` episodes
  (NaN if none succeeded, or the run records no lengths).
* **success length curve**: the median length of the successes whose episode ended in each window
  of ``bin_steps`` env steps; over seeds, the mean and s.e. of the seeds that had a success there.
"""
from __future__ import annotations

import numpy as np

from .curves import Curve
from .runs import Run, Variant


def _lengths(run: Run) -> np.ndarray | None:
    """Steps to each episode's success: ``success_step``, which with task.end_on_success=false
    (ManiSkill's setting, every episode runs to its limit) is not the length; a record without the
    column ended its episodes at their success, so its length is that step."""
    for column in ("success_step", "length"):
        if column in run.metrics:
            return run.metrics[column].to_numpy(dtype=float)
    return None


def final_success_length(run: Run, window: int = 100) -> float:
    lengths = _lengths(run)
    if lengths is None:
        return float("nan")
    tail = lengths[-window:][run.success[-window:] > 0]
    return float(np.median(tail)) if len(tail) else float("nan")


def success_length_curve(run: Run, edges: np.ndarray) -> np.ndarray:
    """Median success length in each env-step window [edges[i], edges[i+1]); NaN where none."""
    lengths = _lengths(run)
    out = np.full(len(edges) - 1, np.nan)
    if lengths is None:
        return out
    ok = run.success > 0
    which = np.searchsorted(edges, run.env_step[ok], side="right") - 1
    for i in range(len(out)):
        hit = lengths[ok][which == i]
        if len(hit):
            out[i] = np.median(hit)
    return out


def variant_length_curve(variant: Variant, bin_steps: float = 10000, label: str | None = None) -> Curve:
    """Success length of each seed in windows of ``bin_steps`` env steps up to the shortest seed's
    end, drawn at the windows' centres; mean and s.e. over the seeds with a success in the window."""
    end = min(r.last_step for r in variant.runs)
    edges = np.arange(0.0, end + 1e-9, float(bin_steps))
    if len(edges) < 2:
        edges = np.array([0.0, max(end, 1.0)])
    m = np.vstack([success_length_curve(r, edges) for r in variant.runs])
    n = np.sum(~np.isnan(m), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n > 0, np.nansum(m, axis=0) / np.maximum(n, 1), np.nan)
        dev = np.where(np.isnan(m), 0.0, m - mean) ** 2
        se = np.where(n > 1, np.sqrt(dev.sum(axis=0) / np.maximum(n - 1, 1)) / np.sqrt(np.maximum(n, 1)), np.nan)
    return Curve(label or variant.label, (edges[:-1] + edges[1:]) / 2, mean, se, m)
