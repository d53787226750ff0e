"""Per-variant numbers: env steps to reach the success threshold, final success rate, solved
seeds; and the robust aggregates (interquartile mean with stratified bootstrap confidence
intervals, Agarwal et al. 2021, via ``rliable``) for honest comparison with few seeds.

Definitions (per seed, then over the seeds of a variant):

* **steps to threshold**: the env step of the first episode at which the success rate over the
  last ``window`` episodes reaches ``threshold``. Only *full* windows count (at least ``window``
  episodes), so one lucky first episode is not "90%". A seed that never gets there has none.
* **solved**: the seed reached the threshold (as above).
* **final success**: the mean success of the last ``window`` episodes (all of them if fewer).
* **final episode length**: the mean length (env steps) of those episodes, when the runs record
  lengths: how fast the learnt policy succeeds, which a reward bonus per step can trade away.
* **final success length**: the median length of the successes among those episodes
  (:mod:`.lengths`), mean ± s.e. over seeds: the episode length without the failures' 100s.
* **after solving** (how stable a solved seed stays): from the first full window at the threshold
  on, the lowest window rate, and the share of those episodes whose window rate is below the
  threshold; mean ± s.e. over the solved seeds. A collapse shows in the first, a policy that
  keeps slipping under the threshold in the second.
* **AUC**: the area under the seed's rolling-success curve (as plotted) from 0 to a horizon,
  divided by the horizon: 1 = succeeding from the first step, 0 = never. The horizon is the same
  for all variants compared (the shortest run's last step), so the numbers are comparable.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from .curves import mean_se, rolling_success, run_curve
from .lengths import final_success_length
from .runs import Run, Variant

TOL = 1e-9


def _window_rate_and_first(run: Run, window: int, threshold: float) -> tuple[np.ndarray, int | None]:
    """The rate over full windows, and the episode index of the first at ``threshold`` (None: never)."""
    rate = rolling_success(run.success, window, min_periods=window)
    hit = np.flatnonzero(np.nan_to_num(rate, nan=-1.0) >= threshold - TOL)
    return rate, (int(hit[0]) if len(hit) else None)


def steps_to_threshold(run: Run, window: int = 100, threshold: float = 0.9) -> float | None:
    _, first = _window_rate_and_first(run, window, threshold)
    return None if first is None else float(run.env_step[first])


def after_solving(run: Run, window: int = 100, threshold: float = 0.9) -> tuple[float, float] | None:
    """(lowest window rate, share of episodes below ``threshold``) from the first full window at
    ``threshold`` on; None for a seed that never reaches it."""
    rate, first = _window_rate_and_first(run, window, threshold)
    if first is None:
        return None
    after = rate[first:]
    return float(after.min()), float(np.mean(after < threshold - TOL))


def final_success(run: Run, window: int = 100) -> float:
    return float(run.success[-window:].mean())


def final_length(run: Run, window: int = 100) -> float:
    """Mean length of the last ``window`` episodes; NaN for a run that does not record lengths."""
    if "length" not in run.metrics:
        return float("nan")
    return float(run.metrics["length"].to_numpy(dtype=float)[-window:].mean())


def auc(run: Run, horizon: float, window: int = 100) -> float:
    """Normalised area under the rolling-success curve on [0, horizon] (piecewise linear, exact)."""
    if horizon <= 0:
        return float("nan")
    x, y = run_curve(run, window)
    keep = x < horizon
    xs = np.r_[x[keep], horizon]
    ys = np.r_[y[keep], np.interp(horizon, x, y)]
    return float(np.trapezoid(ys, xs) / horizon)


def percent_label(threshold: float) -> str:
    """0.9 -> "90": the threshold as the tables' column names and headers write it."""
    p = threshold * 100
    return f"{p:g}"


def summary_table(variants: Sequence[Variant], window: int = 100, threshold: float = 0.9) -> pd.DataFrame:
    """One row per variant. Steps-to-threshold statistics are over the seeds that reached it."""
    pct = percent_label(threshold)
    rows = []
    for v in variants:
        steps = [steps_to_threshold(r, window, threshold) for r in v.runs]
        reached = np.array([s for s in steps if s is not None], dtype=float)
        finals = np.array([final_success(r, window) for r in v.runs])
        s_mean, s_se = mean_se(reached) if len(reached) else (float("nan"), float("nan"))
        f_mean, f_se = mean_se(finals)
        l_mean, l_se = mean_se([final_length(r, window) for r in v.runs])    # NaN if any run lacks lengths
        after = [a for a in (after_solving(r, window, threshold) for r in v.runs) if a is not None]
        nan2 = (float("nan"), float("nan"))
        # A seed with no success in its last window has no success length: over the seeds that have one.
        slengths = [x for x in (final_success_length(r, window) for r in v.runs) if not math.isnan(x)]
        sl_mean, sl_se = mean_se(slengths) if slengths else nan2
        low_mean, low_se = mean_se([a[0] for a in after]) if after else nan2
        below_mean, below_se = mean_se([a[1] for a in after]) if after else nan2
        rows.append({
            "variant": v.label,
            "n_seeds": len(v.runs),
            "n_solved": len(reached),
            f"steps_to_{pct}_mean": float(s_mean),
            f"steps_to_{pct}_se": float(s_se),
            "final_success_mean": float(f_mean),
            "final_success_se": float(f_se),
            "final_length_mean": float(l_mean),
            "final_length_se": float(l_se),
            "final_success_length_mean": float(sl_mean),
            "final_success_length_se": float(sl_se),
            "final_success_length_n": len(slengths),
            f"low_after_{pct}_mean": float(low_mean),
            f"low_after_{pct}_se": float(low_se),
            f"below_after_{pct}_mean": float(below_mean),
            f"below_after_{pct}_se": float(below_se),
            "last_env_step_min": min(r.last_step for r in v.runs),
            "last_env_step_max": max(r.last_step for r in v.runs),
            "seeds": " ".join(str(s) for s in v.seeds),
            f"steps_to_{pct}_per_seed": " ".join("-" if s is None else f"{s:g}" for s in steps),
        })
    return pd.DataFrame(rows)


def plus_minus(mean: float, se: float, fmt: str) -> str:
    """"mean ± se" in ``fmt``; the mean alone where the s.e. is NaN (one seed), "—" where the mean is."""
    if mean is None or (isinstance(mean, float) and math.isnan(mean)):
        return "—"
    text = format(mean, fmt)
    if not (isinstance(se, float) and math.isnan(se)):
        text += " ± " + format(se, fmt)
    return text


def summary_markdown(table: pd.DataFrame, window: int = 100, threshold: float = 0.9,
                     title: str | None = None) -> str:
    pct = percent_label(threshold)
    lines = [f"## {title}", ""] if title else []
    lines += [
        f"| variant | seeds | solved | env steps to {pct}% | final success | final episode length "
        f"| final success length | lowest after {pct}% | episodes below {pct}% after |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for _, r in table.iterrows():
        steps = plus_minus(r[f"steps_to_{pct}_mean"], r[f"steps_to_{pct}_se"], ",.0f")
        steps += f" ({r['n_solved']}/{r['n_seeds']})"
        final = plus_minus(r["final_success_mean"], r["final_success_se"], ".3f")
        length = plus_minus(r["final_length_mean"], r["final_length_se"], ".1f")
        slength = plus_minus(r["final_success_length_mean"], r["final_success_length_se"], ".1f")
        if 0 < r["final_success_length_n"] < r["n_seeds"]:
            slength += f" ({r['final_success_length_n']}/{r['n_seeds']})"
        low = plus_minus(r[f"low_after_{pct}_mean"], r[f"low_after_{pct}_se"], ".2f")
        below = plus_minus(r[f"below_after_{pct}_mean"], r[f"below_after_{pct}_se"], ".2f")
        lines.append(f"| {r['variant']} | {r['n_seeds']} | {r['n_solved']}/{r['n_seeds']} | {steps} | {final} "
                     f"| {length} | {slength} | {low} | {below} |")
    lines += [
        "",
        f"Success rate over a rolling window of {window} episodes. *Solved*: the rate over a full window "
        f"reached {pct}%. *Env steps to {pct}%*: mean ± s.e. over the seeds that reached it (how many in "
        f"brackets). *Final success*: mean of the last {window} episodes, mean ± s.e. over seeds; "
        f"*final episode length*: their mean length in env steps, likewise; *final success length*: the "
        f"median length of the successful ones among them, likewise, over the seeds with a success there "
        f"(how many in brackets, if not all). *Lowest after {pct}%*, *episodes "
        f"below {pct}% after*: from a seed's first full window at {pct}% on, its lowest rate and the share "
        f"of its episodes under {pct}%, mean ± s.e. over the seeds that reached it.",
        "",
    ]
    return "\n".join(lines)


def trimmed_iqm(scores: np.ndarray) -> float:
    """The interquartile mean exactly as rliable defines it (``metrics.aggregate_iqm``:
    ``scipy.stats.trim_mean(scores, 0.25, axis=None)``: sort, drop ``int(0.25 n)`` values at each
    end, average the rest), without scipy's per-call overhead, which dominates the bootstrap."""
    a = np.sort(np.asarray(scores, dtype=float).ravel())
    k = int(0.25 * len(a))
    return float(a[k:len(a) - k].mean())


def iqm(values: Sequence[float]) -> float:
    """Interquartile mean, rliable's definition: the 25%-trimmed mean."""
    from rliable import metrics

    return float(metrics.aggregate_iqm(np.asarray(values, dtype=float).reshape(-1, 1)))


def bootstrap_ci(scores: dict[str, np.ndarray | tuple[np.ndarray, np.ndarray]], func, reps: int = 5000,
                 ci: float = 0.95, seed: int = 0) -> tuple[dict, dict]:
    """rliable's ``get_interval_estimates`` (stratified bootstrap, percentile CIs), made a function of
    its inputs and ``seed``: rliable 1.2's StratifiedBootstrap draws its resamples from numpy's global
    generator and ignores ``random_state``, so that generator is seeded for the call and put back."""
    from rliable import library as rly

    outer = np.random.get_state()
    np.random.seed(seed)
    try:
        with warnings.catch_warnings():  # arch's notice that rliable still passes a RandomState
            warnings.filterwarnings("ignore", message="random_state is deprecated", category=FutureWarning)
            return rly.get_interval_estimates(scores, func, reps=reps, confidence_interval_size=ci,
                                              random_state=np.random.RandomState(seed))
    finally:
        np.random.set_state(outer)


def iqm_ci(values: Sequence[float], reps: int = 5000, ci: float = 0.95, seed: int = 0) -> tuple[float, float, float]:
    """IQM and its stratified-bootstrap percentile CI over runs (one task, so the strata are
    trivial: a bootstrap over seeds)."""
    scores = {"x": np.asarray(values, dtype=float).reshape(-1, 1)}
    point, interval = bootstrap_ci(scores, lambda s: np.array([trimmed_iqm(s)]), reps, ci, seed)
    return float(point["x"][0]), float(interval["x"][0, 0]), float(interval["x"][1, 0])


def probability_of_improvement(x: Sequence[float], y: Sequence[float], reps: int = 5000, ci: float = 0.95,
                               seed: int = 0) -> tuple[float, float, float]:
    """P(X > Y) (Agarwal et al. 2021, rliable's ``probability_of_improvement``: the Mann-Whitney U
    statistic over all pairs of runs, ties counting a half) and its bootstrap CI, each set of runs
    resampled on its own."""
    from rliable import metrics

    pair = (np.asarray(x, dtype=float).reshape(-1, 1), np.asarray(y, dtype=float).reshape(-1, 1))
    point, interval = bootstrap_ci({"x,y": pair}, lambda a, b: np.array([metrics.probability_of_improvement(a, b)]),
                                   reps, ci, seed)
    return float(point["x,y"][0]), float(interval["x,y"][0, 0]), float(interval["x,y"][1, 0])


def aggregate_table(variants: Sequence[Variant], window: int = 100, horizon: float | None = None,
                    reps: int = 5000, seed: int = 0) -> pd.DataFrame:
    """Per variant: IQM [95% CI] of the final success rate and of the normalised AUC across seeds."""
    if horizon is None:
        horizon = min(r.last_step for v in variants for r in v.runs)
    rows = []
    for v in variants:
        finals = [final_success(r, window) for r in v.runs]
        aucs = [auc(r, horizon, window) for r in v.runs]
        f = iqm_ci(finals, reps=reps, seed=seed)
        a = iqm_ci(aucs, reps=reps, seed=seed)
        rows.append({
            "variant": v.label, "n_seeds": len(v.runs),
            "final_success_iqm": f[0], "final_success_ci_low": f[1], "final_success_ci_high": f[2],
            "final_success_mean": float(np.mean(finals)),
            "auc_iqm": a[0], "auc_ci_low": a[1], "auc_ci_high": a[2], "auc_mean": float(np.mean(aucs)),
            "auc_horizon": float(horizon),
        })
    return pd.DataFrame(rows)


def write_tables(variants: Sequence[Variant], out: Path, name: str, window: int = 100, threshold: float = 0.9,
                 title: str | None = None, reps: int = 5000) -> dict[str, Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = summary_table(variants, window, threshold)
    paths = {"summary_md": out / f"{name}_summary.md", "summary_csv": out / f"{name}_summary.csv",
             "aggregate_csv": out / f"{name}_aggregate.csv"}
    paths["summary_md"].write_text(summary_markdown(table, window, threshold, title))
    table.to_csv(paths["summary_csv"], index=False)
    aggregate_table(variants, window, reps=reps).to_csv(paths["aggregate_csv"], index=False)
    return paths
