"""Interleaved timing and the machine's description."""
from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable, Mapping

import torch

from sacr2.numerics import cpuinfo, generation

# A timed implementation: run(n) performs n units of work (updates, env steps).
Runner = Callable[[int], None]


class Replicas:
    """One implementation built several times over, timed as one runner: ``run(n)`` shares the n
    units out among the replicas in turn. Two identical SAC agents in one process can differ by
    10-25% in updates/s, stably for the process's life, with where their tensors happened to land
    in memory (cache-set conflicts): a row built once carries that luck, and the cost of a
    mechanism, a difference of two rows, carries both rows'. Averaged over replicas, it shrinks;
    ``spread`` reports what is left to see (the slowest replica's time per unit over the fastest's,
    minus one)."""

    def __init__(self, replicas: list[Runner]) -> None:
        if not replicas:
            raise ValueError("Replicas needs at least one runner")
        self.replicas = replicas
        self.seconds = [0.0] * len(replicas)
        self.units = [0] * len(replicas)
        self._next = 0  # who takes the next unit, so that small calls share fairly too
        self.compile_s = getattr(replicas[0], "compile_s", None)

    def __call__(self, n: int) -> None:
        k = len(self.replicas)
        shares = [n // k + ((i - self._next) % k < n % k) for i in range(k)]
        self._next = (self._next + n) % k
        for i, m in enumerate(shares):
            if m:
                start = time.perf_counter()
                self.replicas[i](m)
                self.seconds[i] += time.perf_counter() - start
                self.units[i] += m

    def spread(self) -> float | None:
        per_unit = [s / u for s, u in zip(self.seconds, self.units) if u]
        return max(per_unit) / min(per_unit) - 1 if len(per_unit) > 1 else None


def replicated(build: Callable[[], Runner], replicas: int) -> Runner:
    """``build()`` once, or ``replicas`` times as one ``Replicas`` runner."""
    return build() if replicas <= 1 else Replicas([build() for _ in range(replicas)])


def interleaved(runners: Mapping[str, Runner], units: int, rounds: int, warmup: int = 0,
                max_round_s: float | None = None) -> dict[str, dict]:
    """Rates (units/s) of each runner, measured A B C A B C ... for ``rounds`` rounds of ``units``.

    Returns {name: {"rate", "cpu_rate", "rounds"}}: the median wall-clock rate, the median rate in
    CPU time of the calling thread (``time.thread_time``: blind to the time other processes take
    the core, so steadier on a loaded machine, but it leaves out other threads' work: meaningful
    with one thread only), and the wall-clock rate of each round. Interleaving spreads any other
    load on the machine over all runners alike; the median drops the rounds it hit hardest.
    ``max_round_s`` cuts a runner's round short (in chunks of a tenth of ``units``) once it has
    taken that long, so that a machine far slower than expected still finishes.
    """
    chunk = units if max_round_s is None else max(1, units // 10)

    def bounded(run: Runner, total: int) -> int:
        done, start = 0, time.perf_counter()
        while done < total:
            n = min(chunk, total - done)
            run(n)
            done += n
            if max_round_s is not None and time.perf_counter() - start > max_round_s:
                break
        return done

    for run in runners.values():
        if warmup:
            bounded(run, warmup)
    wall: dict[str, list[float]] = {name: [] for name in runners}
    cpu: dict[str, list[float]] = {name: [] for name in runners}
    for _ in range(rounds):
        for name, run in runners.items():
            start, start_cpu = time.perf_counter(), time.thread_time()
            done = bounded(run, units)
            end_cpu, end = time.thread_time(), time.perf_counter()
            wall[name].append(done / (end - start))
            cpu[name].append(done / max(end_cpu - start_cpu, 1e-9))
    return {name: {"rate": statistics.median(wall[name]), "cpu_rate": statistics.median(cpu[name]),
                   "rounds": wall[name]} for name in runners}


def paired_costs(rounds: Mapping[str, list[float]], base: str) -> dict[str, float]:
    """Each runner's time per unit over ``base``'s, minus one: the median over rounds of the ratio
    of the two rates in the same round. Load that comes and goes on the machine (the rates of one
    runner swing by 20% from round to round on a shared VM) hits neighbours in a round alike, so the
    round's ratio keeps less of it than a ratio of medians."""
    ref = rounds[base]
    return {name: statistics.median(b / r for b, r in zip(ref, rs)) - 1
            for name, rs in rounds.items() if name != base and len(rs) == len(ref) and all(rs)}


def cpu_model() -> str:
    """The model name, with the family and model numbers that tell its generations apart."""
    info = cpuinfo()
    gen = generation(info.family, info.model_number)
    return f"{info.model} ({gen})" if gen else info.model


def load_average() -> list[float] | None:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def machine() -> dict:
    info = {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "torch": torch.__version__,
        "torch_default_threads": torch.get_num_threads(),
        "mkldnn": torch.backends.mkldnn.is_available(),
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "load_average_start": load_average(),
    }
    try:
        import stable_baselines3

        info["stable_baselines3"] = stable_baselines3.__version__
    except ImportError:
        info["stable_baselines3"] = None
    return info
