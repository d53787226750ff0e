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
* **updates to 90%**: the updates the schedule has made by each seed's env steps to 90%;
* **wall time per run**: the training time of the whole run (:mod:`.wall_time`), per CPU that its
  records name, since a run's hours are the machine's as much as the learner's;
* **wall time to 90%**: each solved seed's run time times the share of its updates made by its
  env steps to 90% (a run's time goes to its updates at a near-constant rate), per CPU likewise;
* **eval: env steps to 90%**, **eval: success_once at the end**: from the runs' evaluations
  (``eval.every``; :mod:`sacr2.evaluation`), as ManiSkill reports its curves: the first evaluation
  whose deterministic episodes succeed at least 90% of the time, and the last evaluation's rate.
  "—" for a learner whose records hold no evaluations.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd

from sacr2.log.provenance import read_provenance
from sacr2.numerics import cpu_label
from sacr2.schedule import schedule_of, updates_at

from .curves import mean_se, run_curve, series_style
from .runs import Variant
from .summary import auc, iqm_ci, percent_label, plus_minus, probability_of_improvement, steps_to_threshold


def success_at(run, step: float, window: int = 100) -> float:
    """The rolling success rate at env step ``step``, read off the run's curve as it is drawn."""
    x, y = run_curve(run, window)
    return float(np.interp(step, x, y))


def eval_steps_to(run, threshold: float = 0.9) -> float | None:
    """The env steps of the first evaluation with success_once >= ``threshold``; None if none."""
    ev = run.evaluations
    if ev is None or not len(ev):
        return None
    hit = ev.index[ev["success_once"] >= threshold]
    return float(ev.loc[hit[0], "env_step"]) if len(hit) else None


def eval_final(run) -> float | None:
    ev = run.evaluations
    return None if ev is None or not len(ev) else float(ev["success_once"].iloc[-1])


def _mean_se_or_nan(values: list[float]) -> tuple[float, float]:
    return tuple(map(float, mean_se(values))) if values else (math.nan, math.nan)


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
        per_run = [steps_to_threshold(r, window, threshold) for r in v.runs]   # None: never reached
        steps = [s for s in per_run if s is not None]
        s_mean, s_se = mean_se(steps) if steps else (math.nan, math.nan)
        at_mean, at_se = mean_se([success_at(r, horizon, window) for r in v.runs])
        a = iqm_ci(aucs[name], reps=reps, seed=seed)
        poi = (math.nan,) * 3 if name == reference else probability_of_improvement(
            aucs[name], aucs[reference], reps=reps, seed=seed)
        schedule = schedule_of(v.flat)
        by_cpu: dict[str, list[float]] = {}
        to_pct_by_cpu: dict[str, list[float]] = {}
        for r, st in zip(v.runs, per_run):
            if r.wall_s is None:
                continue
            cpu = _cpu(r) or "a CPU not recorded"
            by_cpu.setdefault(cpu, []).append(r.wall_s / 3600)
            if st is not None:
                share = updates_at(st, **schedule) / max(updates_at(r.last_step, **schedule), 1)
                to_pct_by_cpu.setdefault(cpu, []).append(r.wall_s / 3600 * share)
        u_mean, u_se = _mean_se_or_nan([float(updates_at(st, **schedule)) for st in steps])
        with_eval = [r for r in v.runs if r.evaluations is not None]
        ev_steps = [s for s in (eval_steps_to(r, threshold) for r in with_eval) if s is not None]
        ev_final = [f for f in (eval_final(r) for r in with_eval) if f is not None]
        rows.append({
            "learner": name, "n_seeds": len(v.runs), "n_solved": len(steps),
            f"updates_to_{pct}_mean": u_mean, f"updates_to_{pct}_se": u_se,
            "eval_n": len(with_eval), "eval_solved": len(ev_steps),
            **dict(zip((f"eval_steps_to_{pct}_mean", f"eval_steps_to_{pct}_se"), _mean_se_or_nan(ev_steps))),
            **dict(zip(("eval_final_mean", "eval_final_se"), _mean_se_or_nan(ev_final))),
            f"steps_to_{pct}_mean": float(s_mean), f"steps_to_{pct}_se": float(s_se),
            "success_at_h_mean": float(at_mean), "success_at_h_se": float(at_se),
            "auc_iqm": a[0], "auc_ci_low": a[1], "auc_ci_high": a[2],
            "p_better": poi[0], "p_better_ci_low": poi[1], "p_better_ci_high": poi[2],
            "updates_by_h": int(updates_at(horizon, **schedule)),
            "wall_n": sum(map(len, by_cpu.values())),
            "wall_by_cpu": _walls_text(by_cpu),
            f"wall_to_{pct}_by_cpu": _walls_text(to_pct_by_cpu),
            "horizon": float(horizon), "reference": reference,
        })
    return pd.DataFrame(rows)


def _walls_text(by_cpu: dict[str, list[float]]) -> str | None:
    """"0.80 ± 0.01 on AMD EPYC Zen 4 (2 runs); 2.38 on AMD EPYC Zen 1": hours per CPU, never averaged
    across CPUs."""
    parts = []
    for cpu, hours in sorted(by_cpu.items()):
        m, se = mean_se(hours)
        parts.append(f"{plus_minus(float(m), float(se), '.2f')} on {cpu}" + (f" ({len(hours)} runs)" if len(hours) > 1 else ""))
    return "; ".join(parts) or None


def _cpu(run) -> str | None:
    """The CPU a run's provenance names, "A then B" where it was resumed on another; None for records
    made before runs recorded one."""
    seen = [cpu_label(c["model"], c.get("family"), c.get("model_number"))
            for e in read_provenance(run.path) if isinstance(e, dict) and isinstance(c := e.get("cpu"), dict)]
    return " then ".join(dict.fromkeys(seen)) or None


def learners_markdown(table: pd.DataFrame, title: str, window: int = 100, threshold: float = 0.9) -> str:
    pct = percent_label(threshold)
    h = table["horizon"].iloc[0]
    ref = table["reference"].iloc[0]
    lines = [f"### {title}", "",
             f"| learner | seeds | solved | env steps to {pct}% | success at {h / 1000:,.0f}k | AUC to "
             f"{h / 1000:,.0f}k, IQM [95% CI] | P(better than {ref}) [95% CI] | updates to {pct}% "
             f"| updates by {h / 1000:,.0f}k | wall time per run (h) | wall time to {pct}% (h) "
             f"| eval: env steps to {pct}% | eval: success_once at the end |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for _, r in table.iterrows():
        steps = plus_minus(r[f"steps_to_{pct}_mean"], r[f"steps_to_{pct}_se"], ",.0f")
        at = plus_minus(r["success_at_h_mean"], r["success_at_h_se"], ".2f")
        a = f"{r['auc_iqm']:.2f} [{r['auc_ci_low']:.2f}, {r['auc_ci_high']:.2f}]"
        p = "—" if math.isnan(r["p_better"]) else f"{r['p_better']:.2f} [{r['p_better_ci_low']:.2f}, {r['p_better_ci_high']:.2f}]"
        wall = r["wall_by_cpu"] or "—"
        if 0 < r["wall_n"] < r["n_seeds"]:
            wall += f" ({r['wall_n']} of {r['n_seeds']} seeds)"
        wall_to = r[f"wall_to_{pct}_by_cpu"] or "—"
        upd = plus_minus(r[f"updates_to_{pct}_mean"], r[f"updates_to_{pct}_se"], ",.0f")
        if r["eval_n"]:
            ev_steps = (plus_minus(r[f"eval_steps_to_{pct}_mean"], r[f"eval_steps_to_{pct}_se"], ",.0f")
                        + f" ({r['eval_solved']}/{r['eval_n']})")
            ev_final = plus_minus(r["eval_final_mean"], r["eval_final_se"], ".2f")
        else:
            ev_steps = ev_final = "—"
        lines.append(f"| {r['learner']} | {r['n_seeds']} | {r['n_solved']}/{r['n_seeds']} | {steps} | {at} | {a} "
                     f"| {p} | {upd} | {r['updates_by_h']:,} | {wall} | {wall_to} | {ev_steps} | {ev_final} |")
    lines += ["",
              f"Every column but *env steps to {pct}%* is read at {h:,.0f} env steps, the shortest run's end, "
              f"so that a learner run for longer is not credited for it. Success is over a rolling window of "
              f"{window} episodes. *AUC*: the area under that curve to {h / 1000:,.0f}k, over "
              f"{h / 1000:,.0f}k. *P(better)*: rliable's probability of improvement on that AUC, the chance "
              f"that a seed of the learner beats a seed of {ref}. *Wall time*: the whole run's training time "
              f"from its log, per CPU that the run's provenance names; *to {pct}%*: each solved seed's "
              f"wall time times the share of its updates made by its env steps to {pct}%. *eval*: the "
              "deterministic policy's success_once on the runs' own evaluations (eval.every), as ManiSkill "
              "reports its curves; "
              "— where the records hold none.",
              ""]
    return "\n".join(lines)


def plot_cost(tables: Sequence[tuple[str, pd.DataFrame]], path, threshold: float = 0.9):
    """Env steps to ``threshold`` against updates to it, one point per learner (mean ± s.e. over
    the seeds that got there), one panel per table: sample efficiency against compute, since on a
    CPU the updates are what a run pays. A learner no seed of which got there is left out."""
    from pathlib import Path

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    pct = percent_label(threshold)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = Figure(figsize=(6.0 * len(tables), 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(tables), squeeze=False).ravel()
    for ax, (title, t) in zip(axes, tables):
        for i, (_, r) in enumerate(t.iterrows()):
            x, y = r[f"updates_to_{pct}_mean"], r[f"steps_to_{pct}_mean"]
            if math.isnan(x) or math.isnan(y):
                continue
            xe, ye = (0.0 if math.isnan(v) else v for v in (r[f"updates_to_{pct}_se"], r[f"steps_to_{pct}_se"]))
            color, _, marker = series_style(i)
            ax.errorbar(x, y, xerr=xe, yerr=ye, fmt=marker, color=color,
                        label=f"{r['learner']} ({r['n_solved']}/{r['n_seeds']})")
        ax.set_xlabel(f"gradient updates to {pct}%")
        ax.set_ylabel(f"env steps to {pct}%")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.savefig(path, dpi=110)
    return path
