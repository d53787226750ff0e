"""The benchmark's printed table and the paper-run extrapolation."""
from __future__ import annotations

from collections.abc import Mapping


def paper_run(updates: int, env_steps: int, update_rate: float | None, env_rate: float | None,
              demos: int = 0, demo_rate: float | None = None) -> dict:
    """Wall-clock (s) of ``updates`` updates and ``env_steps`` env steps at the given rates, and
    of generating ``demos`` demos (once: the file is cached)."""
    out: dict = {"updates": updates, "env_steps": env_steps, "update_s": None, "env_s": None, "total_s": None,
                 "demos": demos, "demo_s": None}
    if update_rate:
        out["update_s"] = updates / update_rate
    if env_rate:
        out["env_s"] = env_steps / env_rate
    if out["update_s"] is not None and out["env_s"] is not None:
        out["total_s"] = out["update_s"] + out["env_s"]
    if demos and demo_rate:
        out["demo_s"] = demos / demo_rate
    return out


def _num(v: float | None, fmt: str = "{:8.1f}") -> str:
    return " " * (len(fmt.format(0.0)) - 3) + "n/a" if v is None else fmt.format(v)


def _hours(s: float | None) -> str:
    return "n/a" if s is None else f"{s / 3600:.2f} h"


def table(result: Mapping) -> str:
    by = result["by_threads"]
    cols = list(by)
    names: list[str] = []
    for t in cols:
        names += [n for n in by[t]["updates_per_s"] if n not in names]
    shape = result["settings"]["shape"]
    lines = [
        f"SAC update, updates/s (batch {shape['batch_size']}, hidden {shape['hidden']}, obs {shape['obs_dim']}, "
        f"action {shape['act_dim']}; median of {result['settings']['repeats']} interleaved rounds of "
        f"{result['settings']['updates']})",
        f"  {'':28s}" + "".join(f"{t + (' thread' if t == '1' else ' threads'):>14s}" for t in cols),
        f"  {'floor (matmuls alone)':28s}" + "".join(f"{_num(by[t]['floor_updates_per_s']):>14s}" for t in cols),
    ]
    for n in names:
        label = {"sacr2": "sacr2 (SACAgent.update)", "sacr2_compiled": "sacr2, compile=true",
                 "sb3": "stable-baselines3 SAC"}.get(n, f"  + {n}")
        lines.append(f"  {label:28s}" + "".join(f"{_num(by[t]['updates_per_s'].get(n)):>14s}" for t in cols))
    lines.append(f"  {'sacr2 / sb3':28s}" + "".join(f"{_num(by[t]['ratio_vs_sb3'], '{:7.2f}x'):>14s}" for t in cols))
    lines.append(f"  {'sacr2 compile=true / sb3':28s}" + "".join(
        f"{_num(by[t].get('compiled_ratio_vs_sb3'), '{:7.2f}x'):>14s}" for t in cols))
    lines.append(f"  {'sacr2 / floor':28s}" + "".join(f"{_num(by[t]['fraction_of_floor'], '{:8.2f}'):>14s}"
                                                       for t in cols))
    costs = [f"{n} {c:+.0%}" for n, c in by[cols[0]].get("cost_over_replay", {}).items()
             if n not in ("sacr2", "sacr2_compiled") and not n.endswith("_compiled")]
    if costs:  # a mechanism's cost: its time per update over uniform 1-step replay's, paired by round
        lines.append(f"  cost over uniform 1-step replay, median of the rounds' ratios ({cols[0]} "
                     f"thread{'s' if cols[0] != '1' else ''}): " + ", ".join(costs))
    spread = {n: v for n, v in (result.get("replica_spread") or {}).items() if v is not None}
    if spread:  # how far apart identical instances ran: the resolution of a row, and of a cost
        lines.append(f"  each eager row over {result['settings'].get('replicas')} identical instances; slowest over "
                     f"fastest: median {sorted(spread.values())[len(spread) // 2]:+.0%}, "
                     + ", ".join(f"{n} {v:+.0%}" for n, v in spread.items()))
    if "1" in by:
        one = by["1"]
        lines.append(f"  in CPU time (1 thread): sacr2 {_num(one['cpu_updates_per_s']['sacr2'], '{:.1f}')}, "
                     f"sb3 {_num(one['cpu_updates_per_s'].get('sb3'), '{:.1f}')}, floor "
                     f"{_num(one['cpu_floor_updates_per_s'], '{:.1f}')}; sacr2 / sb3 "
                     f"{_num(one['cpu_ratio_vs_sb3'], '{:.2f}x')}, compile=true / sb3 "
                     f"{_num(one.get('cpu_compiled_ratio_vs_sb3'), '{:.2f}x')} (blind to other processes' load)")
    if result.get("compile_s") is not None:
        lines.append(f"  compile=true: the first update (compiling) took {result['compile_s']:.1f} s")
    env = result["env_steps_per_s"]
    pct = lambda x: "n/a" if x is None else f"{100 * x:.0f}%"  # noqa: E731
    upd = result.get("loop_updates_per_s") or {}
    lines += [
        "",
        f"Environment (reach), steps/s: raw {_num(env.get('raw'), '{:.0f}').strip()}, "
        f"in the training loop without updates {_num(env.get('loop'), '{:.0f}').strip()} "
        f"(overhead over raw env.step {pct(result.get('loop_overhead_env'))}, "
        f"method {result.get('loop_overhead_method') or 'n/a'})",
        f"Training loop, env steps + updates: {_num(upd.get('iteration'), '{:.0f}').strip()} iterations/s; "
        f"raw env steps + bare updates alternately {_num(upd.get('parts'), '{:.0f}').strip()}/s "
        f"(the update alone {_num(upd.get('update'), '{:.0f}').strip()}/s): "
        f"loop overhead {pct(result.get('loop_overhead'))}; against raw env steps acting on the policy and "
        f"bare updates ({_num(upd.get('acting'), '{:.0f}').strip()}/s): {pct(result.get('loop_overhead_acting'))}",
        f"Demo generation: {_num(result.get('demos_per_s'), '{:.2f}').strip()} demos/s "
        f"({_num(result.get('demo_env_steps_per_s'), '{:.0f}').strip()} demo env steps/s)",
    ]
    run = result["paper_run"]
    ours, sb3, comp = run["sacr2"], run["sb3"], run.get("sacr2_compiled") or {}
    lines += [
        f"budget=paper run ({ours['updates']} updates, {ours['env_steps']} env steps; update rate of "
        f"'{run['mechanism']}' at {run['threads']} thread(s)):",
        f"  sacr2  {_hours(ours['total_s'])} (updates {_hours(ours['update_s'])}, env + loop {_hours(ours['env_s'])})"
        + (f"; generating {ours['demos']} demos once: {_hours(ours['demo_s'])}" if ours.get("demo_s") else ""),
        f"  sacr2, compile=true  {_hours(comp.get('total_s'))} (updates {_hours(comp.get('update_s'))})",
        f"  sb3    {_hours(sb3['total_s'])} (updates {_hours(sb3['update_s'])}, raw env {_hours(sb3['env_s'])}; "
        "its own loop overhead not counted)",
    ]
    for name, t in (result.get("env_by_task") or {}).items():
        rates, extrapolated = t["env_steps_per_s"], (run.get("tasks") or {}).get(name) or {}
        lines.append(f"Environment ({name}), steps/s: raw {_num(rates.get('raw'), '{:.0f}').strip()}, in the "
                     f"training loop without updates {_num(rates.get('loop'), '{:.0f}').strip()}; a budget=paper run "
                     f"on it, {extrapolated.get('update_path', 'n/a')}: {_hours(extrapolated.get('total_s'))} (env + loop "
                     f"{_hours(extrapolated.get('env_s'))})")
    m = result["machine"]
    lines += ["", f"Machine: {m['cpu']}, {m['cores']} cores, torch {m['torch']} ({m['cpu_capability']}), "
                  f"stable-baselines3 {m.get('stable_baselines3') or 'absent'}, load average {m.get('load_average_start')} "
                  f"-> {m.get('load_average_end')}"]
    for note in result.get("notes", []):
        lines.append(f"note: {note}")
    return "\n".join(lines)
