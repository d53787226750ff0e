"""The paper's learning curves: success rate over a rolling window of episodes, mean and standard
error over seeds, against environment steps.

Each seed's curve is its rolling success rate at the env step where each episode ended, starting
from (0, 0) (no episode has succeeded before the first one ends), joined linearly in between. The
seeds' curves are read on a common grid of env steps that stops at the *shortest* seed's last
step, so every grid point averages all seeds (no curve is extrapolated past its data).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from sacr2.schedule import schedule_of, updates_at

from .runs import FiguresError, Run, Variant


def rolling_success(success: Sequence[float], window: int = 100, min_periods: int = 1) -> np.ndarray:
    """Mean of the last ``window`` episodes' success at each episode (fewer at the start: the
    training log's ``success_rate``). With ``min_periods=window`` the first ``window - 1`` are NaN."""
    if window < 1:
        raise ValueError(f"window must be >= 1, got {window}")
    s = pd.Series(np.asarray(success, dtype=float))
    return s.rolling(window, min_periods=min(min_periods, window)).mean().to_numpy()


def run_curve(run: Run, window: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """(env steps, rolling success) of one run, from (0, 0); of several episodes ending at the
    same env step (parallel envs) the last one's value is kept."""
    x = run.env_step
    y = rolling_success(run.success, window)
    last = np.r_[x[1:] != x[:-1], True]
    x, y = x[last], y[last]
    if len(x) == 0 or x[0] > 0:
        x, y = np.r_[0.0, x], np.r_[0.0, y]
    return x, y


def common_grid(runs: Sequence[Run], points: int = 200) -> np.ndarray:
    """``points`` env steps from 0 to the shortest run's last step."""
    end = min(r.last_step for r in runs)
    return np.linspace(0.0, end, max(int(points), 2))


def seed_matrix(runs: Sequence[Run], grid: np.ndarray, window: int = 100) -> np.ndarray:
    """(seeds, grid) rolling success of each run, linearly interpolated onto ``grid``."""
    rows = []
    for r in runs:
        x, y = run_curve(r, window)
        if grid[-1] > x[-1] + 1e-9:
            raise ValueError(f"{r.path}: grid ends at {grid[-1]:g} past the run's last step {x[-1]:g}")
        rows.append(np.interp(grid, x, y))
    return np.vstack(rows)


def mean_se(values: np.ndarray, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Mean and standard error (sample std, ddof=1, over sqrt(n)); the s.e. is NaN for one value."""
    values = np.asarray(values, dtype=float)
    n = values.shape[axis]
    mean = values.mean(axis=axis)
    if n < 2:
        return mean, np.full_like(mean, np.nan)
    return mean, values.std(axis=axis, ddof=1) / np.sqrt(n)


@dataclass
class Curve:
    label: str
    grid: np.ndarray     # env steps (gradient updates for variant_updates_curve)
    mean: np.ndarray     # mean over seeds of the rolling success rate
    se: np.ndarray       # standard error over seeds (NaN with one seed)
    seeds: np.ndarray    # (n_seeds, len(grid))

    @property
    def n(self) -> int:
        return len(self.seeds)


def variant_curve(variant: Variant, window: int = 100, points: int = 200,
                  grid: np.ndarray | None = None, label: str | None = None) -> Curve:
    grid = common_grid(variant.runs, points) if grid is None else np.asarray(grid, dtype=float)
    m = seed_matrix(variant.runs, grid, window)
    mean, se = mean_se(m)
    return Curve(label or variant.label, grid, mean, se, m)


def variant_eval_curve(variant: Variant, points: int = 200, label: str | None = None) -> Curve:
    """The evaluations' success_once (eval.csv; sacr2.evaluation) against env steps, each seed's
    rate held from one evaluation to the next, from (0, 0) to the earliest last evaluation."""
    evs = [r.evaluations for r in variant.runs]
    if any(ev is None or not len(ev) for ev in evs):
        raise FiguresError(f"{variant.label}: --eval needs every seed's evaluations (eval.csv; run with eval.every)")
    grid = np.linspace(0.0, min(float(ev["env_step"].iloc[-1]) for ev in evs), max(int(points), 2))
    m = np.vstack([_held(np.r_[0.0, ev["env_step"].to_numpy(float)], np.r_[0.0, ev["success_once"].to_numpy(float)], grid)
                   for ev in evs])
    mean, se = mean_se(m)
    return Curve(label or variant.label, grid, mean, se, m)


def _held(x: np.ndarray, y: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """y of the last x at or before each grid point (an evaluation holds until the next)."""
    return y[np.searchsorted(x, grid, side="right") - 1]


def variant_updates_curve(variant: Variant, window: int = 100, points: int = 200, label: str | None = None) -> Curve:
    """The success curve against gradient updates: the env-step grid read through the variant's
    schedule (:func:`sacr2.schedule.updates_at`; its seeds share it, as they share the config)."""
    c = variant_curve(variant, window, points, label=label)
    return Curve(c.label, updates_at(c.grid, **schedule_of(variant.flat)).astype(float), c.mean, c.se, c.seeds)


# --- plotting ------------------------------------------------------------------------------

def series_style(i: int) -> tuple[str, str, str]:
    """The i-th series' (colour, line style, marker): matplotlib's ten colours, then the same ten
    dashed and with another marker, so that up to 30 series of a figure never look alike."""
    return f"C{i % 10}", ("-", "--", ":")[i // 10 % 3], ("o", "s", "^")[i // 10 % 3]


def plot_panels(panels: Sequence[tuple[str, Sequence[Curve]]], path: str | Path, *, window: int = 100,
                title: str | None = None, ncols: int | None = None, panel_size=(6.0, 4.0),
                kinds: Sequence[str] | None = None) -> Path:
    """One axes per ``(title, curves)``: each curve's mean over seeds with a band of +- one s.e.
    ``kinds[i]`` is ``"success"`` (the default: rolling success rate), ``"eval"`` (the evaluations'
    success_once, :func:`variant_eval_curve`), ``"length"`` (the median
    length of the successful episodes, :mod:`.lengths`) or ``"updates"`` (the success rate against
    gradient updates). Written as a PNG with matplotlib's Agg
    canvas (no display, no global backend change)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    n = max(len(panels), 1)
    ncols = ncols or (1 if n == 1 else 2)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(panel_size[0] * ncols, panel_size[1] * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    kinds = list(kinds or ["success"] * len(panels))
    for ax, (panel_title, curves), kind in zip(axes, panels, kinds):
        for i, c in enumerate(curves):
            color, dashes, _ = series_style(i)
            ax.plot(c.grid, c.mean, color=color, linestyle=dashes, lw=1.6, label=f"{c.label} (n={c.n})")
            if c.n > 1:
                ax.fill_between(c.grid, c.mean - c.se, c.mean + c.se, color=color, alpha=0.2, lw=0)
        ax.set_title(panel_title, fontsize=10)
        ax.set_xlabel("gradient updates" if kind == "updates" else "environment steps")
        if kind == "length":
            ax.set_ylabel("length of successful episodes (median, env steps)")
            ax.set_ylim(bottom=0)
        elif kind == "eval":
            ax.set_ylabel("eval success_once (deterministic policy)")
            ax.set_ylim(-0.02, 1.02)
        else:
            ax.set_ylabel(f"success rate (rolling {window} episodes)")
            ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        if curves:
            ax.legend(fontsize=8, loc="upper left" if kind == "length" else "lower right")
        else:
            ax.text(0.5, 0.5, "no runs", ha="center", va="center", transform=ax.transAxes, color="gray")
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=110)
    return path
