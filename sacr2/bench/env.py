"""Environment steps/s, raw and inside the training loop, and the demo generator's rate.

    raw        ``sacr2.envs.make_env(cfg.task)``, random actions, a reset when an episode ends
    loop       the training loop's own per-step work with updates disabled: ``Trainer._env_step``
               (the policy's action, the collector's staging, reward assignment, n-step
               transitions, the replay, the per-episode logs); if a Trainer cannot be driven that
               way, ``EpisodeCollector.step`` with random actions instead (method "collector")
    iteration  whole loop iterations (k env steps and an update), against their parts timed alone
"""
from __future__ import annotations

import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import torch
from torch import Tensor

from sacr2.bench.timing import Runner, interleaved, paired_costs


def raw_runner(task, policy: Callable[[Tensor], Tensor] | None = None) -> tuple[Runner, Callable[[], None]]:
    """Bare ``env.step``, a reset when an episode ends; actions uniform at random, or ``policy(obs)``."""
    from sacr2.envs import make_env

    env = make_env(task)
    space = env.unwrapped.single_action_space
    low = torch.as_tensor(space.low, dtype=torch.float32)
    high = torch.as_tensor(space.high, dtype=torch.float32)
    g = torch.Generator().manual_seed(0)
    obs = env.reset(seed=0)[0]

    def run(n: int) -> None:
        nonlocal obs
        for _ in range(n):
            action = (low + (high - low) * torch.rand(1, low.shape[0], generator=g) if policy is None
                      else policy(obs))
            obs, _, terminated, truncated, _ = env.step(action)
            if bool(terminated[0]) or bool(truncated[0]):
                obs = env.reset()[0]

    return run, env.close


class _PerEnvStep:
    """Runs work that spans ``k`` env steps (an update, a loop iteration) at ``run(n)`` = n env
    steps' worth, carrying the remainder, so that every runner's rate is in env steps/s."""

    def __init__(self, k: int, work: Callable[[], None]) -> None:
        self.k, self.work, self.carry = k, work, 0

    def __call__(self, n: int) -> None:
        self.carry += n
        while self.carry >= self.k:
            self.work()
            self.carry -= self.k


def trainer_runners(compose: Callable[[list[str]], object], run_dir: Path,
                    raw: Runner, overrides: Sequence[str] = ()) -> tuple[dict[str, Runner], int, Callable[[], None]]:
    """Runners of one Trainer, all in env steps/s; k = ``algo.env_steps_per_update``:

    loop       ``Trainer._env_step(random=False)``: one online env step of the loop, no update
    update     the update alone: ``replay.sample`` + ``SACAgent.update`` + ``update_priorities``,
               one per k env steps
    parts      what a loop without overhead would run: k ``raw`` env steps, then the update
               alone (alternating them, as a loop does, costs cache refills a sum of separate
               timings would leave out)
    acting     ``parts`` with the raw env steps acting on the trainer's policy (``SACAgent.act``):
               every loop has to run the policy, so its forward pass is left out of the overhead
    iteration  one real loop iteration, as ``Trainer._run_phases`` runs it: k env steps, then
               ``Trainer._update`` (with its bookkeeping and logs)
    """
    from sacr2.train import Trainer

    cfg = compose(["algo=sac", *overrides, "budget=smoke", "logger.rollout_every=0", "logger.progress=false",
                   "torch_threads=1"])
    run_dir.mkdir(parents=True, exist_ok=True)
    trainer = Trainer(cfg, run_dir)
    k = int(cfg.algo.env_steps_per_update)
    step = trainer._env_step  # noqa: SLF001 - the loop's per-step body, timed on its own
    while len(trainer.replay) < 4 * int(cfg.algo.batch_size):  # something to sample from
        step(random=True)

    def loop(n: int) -> None:
        for _ in range(n):
            step(random=False)

    def update() -> None:
        batch = trainer.replay.sample(cfg.algo.batch_size, trainer.generator)
        result = trainer.agent.update(batch)
        trainer.replay.update_priorities(batch["index"], result.td_error, result.actor_term)

    def parts() -> None:
        raw(k)
        update()

    policy_raw, close_policy_env = raw_runner(cfg.task, trainer.agent.act)

    def acting() -> None:
        policy_raw(k)
        update()

    def iteration() -> None:
        for _ in range(k):
            step(random=False)
        trainer._update()  # noqa: SLF001

    def close() -> None:
        close_policy_env()
        for name in ("metrics", "rec", "env"):
            obj = getattr(trainer, name, None)
            if obj is not None and hasattr(obj, "close"):
                obj.close()

    return {"loop": loop, "update": _PerEnvStep(k, update), "parts": _PerEnvStep(k, parts),
            "acting": _PerEnvStep(k, acting), "iteration": _PerEnvStep(k, iteration)}, k, close


def collector_runner(task) -> tuple[Runner, Callable[[], None]]:
    """The fallback: ``EpisodeCollector.step`` with random actions (staging and episodes only)."""
    from sacr2.collect import EpisodeCollector
    from sacr2.envs import make_env

    env = make_env(task)
    space = env.unwrapped.single_action_space
    low = torch.as_tensor(space.low, dtype=torch.float32)
    high = torch.as_tensor(space.high, dtype=torch.float32)
    g = torch.Generator().manual_seed(0)
    collector = EpisodeCollector(env, lambda k: k)

    def run(n: int) -> None:
        for _ in range(n):
            collector.step(low + (high - low) * torch.rand(1, low.shape[0], generator=g))

    return run, env.close


def env_rates(compose: Callable[[list[str]], object], steps: int, rounds: int, notes: list[str],
              max_round_s: float | None = None, overrides: Sequence[str] = ()) -> dict:
    """Env steps/s raw, in the loop without updates and in whole loop iterations, and the loop's
    overheads (None where n/a), for the task that ``overrides`` choose (the default's, the reach, if none):

    loop_overhead      a loop iteration's time over that of its parts, k raw env steps and one
                       bare update run alternately: t_iteration / t_parts - 1
    loop_overhead_acting  the same against ``acting``, whose env steps act on the policy: the
                       loop's own bookkeeping (staging, replay writes, logs), the policy's forward
                       pass being work any loop does
    loop_overhead_env  the stricter one, updates left out: t_loop_step / t_raw_step - 1 (the
                       policy's forward pass, staging and per-episode logs against bare env.step)
    All three are medians over rounds of the round's ratio; the rates are medians over rounds.
    """
    out: dict = {"env_steps_per_s": {"raw": None, "loop": None}, "loop_overhead": None,
                 "loop_overhead_acting": None, "loop_overhead_env": None, "loop_overhead_method": None}
    closers: list[Callable[[], None]] = []
    threads = torch.get_num_threads()
    with tempfile.TemporaryDirectory(prefix="sacr2-bench-") as tmp:
        try:
            cfg = compose(["algo=sac", *overrides])
            raw, close = raw_runner(cfg.task)
            closers.append(close)
            runners = {"raw": raw}
            try:
                loop_runners, k, close = trainer_runners(compose, Path(tmp) / "run", raw, overrides)
                runners.update(loop_runners)
                method = "trainer"
            except Exception as err:  # noqa: BLE001 - fall back to the collector, and say so
                notes.append(f"loop: Trainer could not be driven ({type(err).__name__}: {err}); "
                             "timed EpisodeCollector.step instead")
                runners["loop"], close = collector_runner(cfg.task)
                method = "collector"
            closers.append(close)
            res = interleaved(runners, steps, rounds, warmup=min(steps, 50), max_round_s=max_round_s)
            rate = {name: r["rate"] for name, r in res.items()}
            rounds_of = {n: r["rounds"] for n, r in res.items()}
            # overheads paired round by round (timing.paired_costs), as the mechanisms' costs are
            out = {"env_steps_per_s": {"raw": rate["raw"], "loop": rate["loop"]},
                   "loop_overhead_env": paired_costs({n: rounds_of[n] for n in ("raw", "loop")}, "raw")["loop"],
                   "loop_overhead": None, "loop_overhead_method": method, "env_rounds": rounds_of}
            if "iteration" in rate:
                out["env_steps_per_s"].update(parts=rate["parts"], acting=rate["acting"], iteration=rate["iteration"])
                out["loop_updates_per_s"] = {n: rate[n] / k for n in ("update", "parts", "acting", "iteration")}
                for key, base in (("loop_overhead", "parts"), ("loop_overhead_acting", "acting")):
                    out[key] = paired_costs({n: rounds_of[n] for n in (base, "iteration")}, base)["iteration"]
            else:
                notes.append("loop_overhead: n/a without a Trainer (only loop_overhead_env was measured)")
        except Exception as err:  # noqa: BLE001
            notes.append(f"env: n/a, {type(err).__name__}: {err}")
        finally:
            for close in closers:
                try:
                    close()
                except Exception:  # noqa: BLE001 - closing is best effort
                    pass
            torch.set_num_threads(threads)  # the Trainer sets its own
    return out


def demo_rate(compose: Callable[[list[str]], object], count: int, notes: list[str]) -> dict:
    """Motion-planned demos per second (``sacr2.demos.generate.generate_demos``, ``count`` demos)."""
    out: dict = {"demos_per_s": None, "demo_env_steps_per_s": None}
    if count <= 0:
        notes.append("demos: n/a, switched off (demos=0)")
        return out
    try:
        from sacr2.demos.generate import generate_demos
    except ImportError as err:
        notes.append(f"demos: n/a, sacr2.demos provides no generator yet ({err})")
        return out
    with tempfile.TemporaryDirectory(prefix="sacr2-bench-demos-") as tmp:
        try:
            cfg = compose(["algo=sac", "demo=planner", f"demo.count={count}", "demo.seed=0"])
            start = time.perf_counter()
            stats = generate_demos(cfg.demo, cfg.task, Path(tmp) / "demos.h5")
            wall = time.perf_counter() - start
            seconds = stats.seconds if getattr(stats, "seconds", 0) else wall
            out = {"demos_per_s": stats.successes / seconds, "demo_env_steps_per_s": sum(stats.lengths) / seconds,
                   "demo_attempts": stats.attempts, "demo_successes": stats.successes,
                   "demo_seconds": seconds, "demo_wall_s": wall}
        except Exception as err:  # noqa: BLE001
            notes.append(f"demos: n/a, {type(err).__name__}: {err}")
    return out
