"""python -m sacr2.bench [key=value ...]: see conf/bench.yaml for the keys and sacr2/bench/__init__.py
for what is measured. ``quick=true`` finishes in under 3 minutes."""
from __future__ import annotations

import json
import os
import sys
import time
from datetime import datetime
from pathlib import Path

import torch

CONF = Path(__file__).resolve().parents[2] / "conf"


def _threads(spec) -> list[int]:
    out: list[int] = []
    for t in spec:
        n = (os.cpu_count() or 1) if str(t) == "all" else int(t)
        if n < 1:
            raise ValueError(f"threads={list(spec)} is invalid: expected positive integers or 'all'")
        if n not in out:
            out.append(n)
    return out


def run(bench, compose) -> dict:
    from sacr2.allocator import keep_freed_memory
    from sacr2.bench.env import demo_rate, env_rates
    from sacr2.bench.report import paper_run
    from sacr2.bench.timing import Replicas, interleaved, load_average, machine, paired_costs
    from sacr2.bench.updates import Shape, build_runners
    from sacr2.schedule import scaled

    sizes = bench.quick_sizes if bench.quick else bench.full_sizes
    size = {k: (bench[k] if bench.get(k) is not None else sizes[k]) for k in sizes}
    shape = Shape(obs_dim=int(bench.shape.obs_dim), act_dim=int(bench.shape.act_dim),
                  hidden=tuple(int(h) for h in bench.shape.hidden), batch_size=int(bench.shape.batch_size))
    threads = _threads(bench.threads)
    notes: list[str] = []
    result: dict = {"machine": machine(), "settings": {
        "quick": bool(bench.quick), **size, "threads": threads, "shape": {**vars(shape), "hidden": list(shape.hidden)},
        "sb3_settings": "SAC('MlpPolicy', net_arch=hidden, ent_coef='auto', lr 3e-4, tau 0.005, gamma 0.99), "
                        "model.train(gradient_steps=N) on a prefilled buffer",
        "sacr2_settings": "SACAgent.update on uniform batches from tensors (TensorBatches); mechanism rows "
                          "sample from sacr2.replay and update its priorities",
    }}
    start = time.perf_counter()
    torch.set_flush_denormal(True)  # as sacr2.train.Trainer does, for every implementation alike
    keep_freed_memory()  # likewise
    paper_cfg = compose(list(bench.paper_run))
    scale = paper_cfg.budget.warmup_scale
    total_updates = int(paper_cfg.budget.updates) + scaled(paper_cfg.algo.pretrain_updates, scale)
    env_steps = (int(paper_cfg.budget.updates) * int(paper_cfg.algo.env_steps_per_update)
                 + scaled(paper_cfg.algo.random_steps, scale))

    mechanisms = {name: list(ov) for name, ov in bench.mechanisms.items()}
    runners, missing = build_runners(shape, int(size["replay_fill"]), mechanisms, compose, total_updates,
                                     bool(bench.sb3), notes, compiled=bool(bench.compile),
                                     compiled_mechanisms=[str(bench.paper_mechanism)],
                                     replicas=int(size["replicas"]))
    result["compile_s"] = getattr(runners.get("sacr2_compiled"), "compile_s", None)
    default_threads = torch.get_num_threads()
    by_threads: dict[str, dict] = {}
    for t in threads:
        torch.set_num_threads(t)
        res = interleaved(runners, int(size["updates"]), int(size["repeats"]), warmup=max(2, int(size["updates"]) // 10),
                          max_round_s=float(size["max_round_s"]))
        rates = {n: res[n]["rate"] for n in runners if n != "floor"}
        rates.update(missing)
        ours, sb3 = rates.get("sacr2"), rates.get("sb3")
        floor = res["floor"]["rate"]
        compiled = rates.get("sacr2_compiled")
        by_threads[str(t)] = {
            "updates_per_s": rates,
            "ratio_vs_sb3": ours / sb3 if ours and sb3 else None,
            "compiled_ratio_vs_sb3": compiled / sb3 if compiled and sb3 else None,
            "floor_updates_per_s": floor,
            "fraction_of_floor": ours / floor if ours else None,
            "rounds": {n: res[n]["rounds"] for n in runners},
            # a mechanism's cost: its time per update over uniform 1-step replay's, round by round
            "cost_over_replay": (paired_costs({n: res[n]["rounds"] for n in runners if n not in ("floor", "sb3")},
                                              "replay") if "replay" in runners else {}),
        }
        if t == 1:  # CPU-time rates: steadier under other load, meaningful with one thread only
            cpu = {n: res[n]["cpu_rate"] for n in runners if n != "floor"}
            cpu.update(missing)
            by_threads[str(t)].update({
                "cpu_updates_per_s": cpu,
                "cpu_ratio_vs_sb3": cpu["sacr2"] / cpu["sb3"] if cpu.get("sb3") else None,
                "cpu_compiled_ratio_vs_sb3": (cpu["sacr2_compiled"] / cpu["sb3"]
                                              if cpu.get("sb3") and cpu.get("sacr2_compiled") else None),
                "cpu_floor_updates_per_s": res["floor"]["cpu_rate"],
            })
    torch.set_num_threads(default_threads)
    result["by_threads"] = by_threads
    # over all thread counts: the slowest replica's time per update over the fastest's, minus one
    result["replica_spread"] = {n: r.spread() for n, r in runners.items() if isinstance(r, Replicas)}
    first = by_threads[str(threads[0])]
    result.update({k: first[k] for k in ("updates_per_s", "ratio_vs_sb3", "compiled_ratio_vs_sb3",
                                         "floor_updates_per_s", "fraction_of_floor")})
    if "1" in by_threads:
        result["cpu_time_1_thread"] = {k: by_threads["1"][k] for k in
                                       ("cpu_updates_per_s", "cpu_ratio_vs_sb3", "cpu_compiled_ratio_vs_sb3",
                                        "cpu_floor_updates_per_s")}
    result["updates_threads"] = threads[0]

    torch.set_num_threads(1)
    result.update(env_rates(compose, int(size["env_steps"]), int(size["repeats"]), notes, float(size["max_round_s"])))
    result["env_by_task"] = {}
    for name, overrides in (bench.get("env_tasks") or {}).items():   # the other tasks' envs, the same way
        task_notes: list[str] = []
        result["env_by_task"][name] = env_rates(compose, int(size["env_steps"]), int(size["repeats"]), task_notes,
                                                float(size["max_round_s"]), [str(o) for o in overrides])
        notes += [f"{name}: {n}" for n in task_notes]
    result.update(demo_rate(compose, int(size["demos"]), notes))
    torch.set_num_threads(default_threads)

    mech = str(bench.paper_mechanism)
    rate = first["updates_per_s"].get(mech)
    if rate is None:
        rate = first["updates_per_s"].get("sacr2")
        notes.append(f"paper run: the '{mech}' row is n/a, extrapolated with plain sacr2's update rate")
        mech = "sacr2"
    env = result["env_steps_per_s"]
    compiled_rate = first["updates_per_s"].get(f"{mech}_compiled")
    task_rate, task_path = (compiled_rate, "compile=true") if compiled_rate else (rate, "eager")
    demos = int(paper_cfg.demo.get("count", 0) or 0) if "demo" in paper_cfg else 0
    result["paper_run"] = {
        "mechanism": mech, "threads": threads[0], "config": list(bench.paper_run),
        "sacr2": paper_run(total_updates, env_steps, rate, env.get("loop"), demos, result.get("demos_per_s")),
        "sacr2_compiled": paper_run(total_updates, env_steps, compiled_rate,
                                    env.get("loop"), demos, result.get("demos_per_s")),
        "sb3": paper_run(total_updates, env_steps, first["updates_per_s"].get("sb3"), env.get("raw")),
        # the same budget on another task: its own env in the loop, the update timed at shape's sizes
        "tasks": {name: {**paper_run(total_updates, env_steps, task_rate, t["env_steps_per_s"].get("loop")),
                         "update_path": task_path}
                  for name, t in result["env_by_task"].items()},
    }
    result["machine"]["load_average_end"] = load_average()
    cores = result["machine"]["cores"] or 1
    loads = [x for x in (result["machine"]["load_average_start"] or [])[:1] + (result["machine"]["load_average_end"] or [])[:1]]
    if loads and max(loads) > cores - 0.5:
        notes.append(f"the machine was loaded by other processes (load average up to {max(loads):.1f} on {cores} cores): "
                     "rates are low and noisy, multi-thread ones worst (OpenMP threads wait for descheduled peers); "
                     "compare ratios, and the CPU-time line")
    result["notes"] = notes
    result["wall_s"] = time.perf_counter() - start
    return result


def main(argv: list[str] | None = None) -> int:
    from hydra import compose, initialize_config_dir

    from sacr2.bench.report import table
    from sacr2.bench.updates import check_mechanisms

    overrides = list(sys.argv[1:] if argv is None else argv)
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3", job_name="bench"):
        try:
            bench = compose("bench", overrides=overrides)
            check_mechanisms(bench.mechanisms)
        except Exception as err:  # noqa: BLE001 - a bad override: one line, no traceback
            print(f"error: {err}", file=sys.stderr)
            return 2
        result = run(bench, lambda ov: compose("config", overrides=ov))
    out = Path(bench.out) if bench.out else Path("outputs/bench") / f"{datetime.now():%Y-%m-%d_%H-%M-%S}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2, default=str))
    print(table(result))
    print(f"\nwritten: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
