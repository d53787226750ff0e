"""Which learner to use with demos: one table per task, each learner against a reference.

Every learner is read at the same env-step budget H, the shortest run's last step, so that a
learner run for longer is not credited for it. The exception is *env steps to 90%*, which each seed
counts over its whole run. Columns, per learner (mean ± s.e. over seeds unless named otherwise):

* **solved**, **env steps to 90%**: as in :mod:`.summary`;
* **success at H**: the rolling success rate at H;
* **AUC to H**: the area under the rolling-success curve to H over H, IQM [95% CI] (rliable);
* **P(better than the reference)**: rliable's probability of improvement on that AUC, i.e. the
  chance that a random seed of this learner beats a random seed of the reference [95% CI];
* **updates by H**: the gradient updates the schedule makes by then (:mod:`sacr2.schedule`), since
  on a CPU the updates are the cost;
* **wall time per run**: the training time of the whole run (:mod:`.wall_time`), on the machine its
  records name.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd

from sacr2.log.provenance import read_provenance
from sacr2.schedule import schedule_of, updates_at

from .curves import mean_se, run_curve
from .runs import Variant
from .summary import auc, iqm_ci, percent_label, plus_minus, probability_of_improvement, steps_to_threshold


def success_at(run, step: float, window: int = 100) -> float:
    """The rolling success rate at env step ``step``, read off the run's curve as it is drawn."""
    x, y = run_curve(run, window)
    return float(np.interp(step, x, y))


def learners_table(members: Sequence[tuple[str, Variant]], reference: str, window: int = 100,
                   threshold: float = 0.9, reps: int = 5000, seed: int = 0) -> pd.DataFrame:
    """One row per ``(name, variant)``; ``reference`` names the member the others are compared to."""
    names = [n for n, _ in members]
    if reference not in names:
        raise ValueError(f"reference {reference!r} is not one of the members ({', '.join(names)})")
    horizon = min(r.last_step for _, v in members for r in v.runs)
    aucs = {n: [auc(r, horizon, window) for r in v.runs] for n, v in members}
    pct = percent_label(threshold)
    rows = []
    for name, v in members:
        steps = [s for s in (steps_to_threshold(r, window, threshold) for r in v.runs) if s is not None]
        s_mean, s_se = mean_se(steps) if steps else (math.nan, math.nan)
        at_mean, at_se = mean_se([success_at(r, horizon, window) for r in v.runs])
        a = iqm_ci(aucs[name], reps=reps, seed=seed)
        poi = (math.nan,) * 3 if name == reference else probability_of_improvement(
            aucs[name], aucs[reference], reps=reps, seed=seed)
        walls = [r.wall_s for r in v.runs if r.wall_s is not None]
        w_mean, w_se = mean_se(np.array(walls) / 3600) if walls else (math.nan, math.nan)
        rows.append({
            "learner": name, "n_seeds": len(v.runs), "n_solved": len(steps),
            f"steps_to_{pct}_mean": float(s_mean), f"steps_to_{pct}_se": float(s_se),
            "success_at_h_mean": float(at_mean), "success_at_h_se": float(at_se),
            "auc_iqm": a[0], "auc_ci_low": a[1], "auc_ci_high": a[2],
            "p_better": poi[0], "p_better_ci_low": poi[1], "p_better_ci_high": poi[2],
            "updates_by_h": int(updates_at(horizon, **schedule_of(v.flat))),
            "wall_h_mean": float(w_mean), "wall_h_se": float(w_se), "wall_n": len(walls),
            "cpu": ", ".join(sorted({c for r in v.runs for c in _cpus(r)})) or None,
            "horizon": float(horizon), "reference": reference,
        })
    return pd.DataFrame(rows)


def _cpus(run) -> list[str]:
    """The CPU models a run's provenance names (records made before it recorded one name none)."""
    return [e["cpu"]["model"] for e in read_provenance(run.path) if isinstance(e, dict) and isinstance(e.get("cpu"), dict)]


def learners_markdown(table: pd.DataFrame, title: str, window: int = 100, threshold: float = 0.9) -> str:
    pct = percent_label(threshold)
    h = table["horizon"].iloc[0]
    ref = table["reference"].iloc[0]
    lines = [f"### {title}", "",
             f"| learner | seeds | solved | env steps to {pct}% | success at {h / 1000:,.0f}k | AUC to "
             f"{h / 1000:,.0f}k, IQM [95% CI] | P(better than {ref}) [95% CI] | updates by {h / 1000:,.0f}k "
             "| wall time per run (h) |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for _, r in table.iterrows():
        steps = plus_minus(r[f"steps_to_{pct}_mean"], r[f"steps_to_{pct}_se"], ",.0f")
        at = plus_minus(r["success_at_h_mean"], r["success_at_h_se"], ".2f")
        a = f"{r['auc_iqm']:.2f} [{r['auc_ci_low']:.2f}, {r['auc_ci_high']:.2f}]"
        p = "—" if math.isnan(r["p_better"]) else f"{r['p_better']:.2f} [{r['p_better_ci_low']:.2f}, {r['p_better_ci_high']:.2f}]"
        wall = plus_minus(r["wall_h_mean"], r["wall_h_se"], ".2f")
        if 0 < r["wall_n"] < r["n_seeds"]:
            wall += f" ({r['wall_n']}/{r['n_seeds']})"
        lines.append(f"| {r['learner']} | {r['n_seeds']} | {r['n_solved']}/{r['n_seeds']} | {steps} | {at} | {a} "
                     f"| {p} | {r['updates_by_h']:,} | {wall} |")
    cpus = sorted({c for c in table["cpu"].dropna() for c in c.split(", ")})
    lines += ["",
              f"Every column but *env steps to {pct}%* is read at {h:,.0f} env steps, the shortest run's end, "
              f"so that a learner run for longer is not credited for it. Success is over a rolling window of "
              f"{window} episodes. *AUC*: the area under that curve to {h / 1000:,.0f}k, over "
              f"{h / 1000:,.0f}k. *P(better)*: rliable's probability of improvement on that AUC, the chance "
              f"that a seed of the learner beats a seed of {ref}. *Wall time*: the whole run's training time "
              f"from its log" + (f", on {' and '.join(cpus)}" if cpus else "") + ".",
              ""]
    return "\n".join(lines)
