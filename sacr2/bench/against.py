"""``python -m sacr2.bench.against REF``: this checkout's SAC and RLPD updates against commit REF's,
interleaved in one run.

Each row is a worker process (``sacr2.bench.worker``) started in a checkout, REF's in a temporary
git worktree, this one's in place; the rows take their rounds in turn (A B C A B C ...), one thread
each, so that other load on the machine hits them alike. Prints updates/s per row; new over old
per setup, and whether the two end with the same parameters bit for bit (a change meant to be
faster only must say yes); each RLPD update against its floor (its matrix products alone,
``updates.floor_runner``, in this process); each RLPD update against the same update in JAX,
jitted in rounds of 16 as rfcl runs it (``jax_update``, where jax is installed: the bench extra); and
the time one run of each RLPD config would take here.
"""
from __future__ import annotations

import argparse
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import torch

from sacr2.bench.timing import interleaved, load_average, machine
from sacr2.bench.updates import Shape, floor_runner
from sacr2.bench.worker import SETUPS

ROOT = Path(__file__).resolve().parents[2]
WORKER = Path(__file__).with_name("worker.py")
JAX_ROW = "JAX (rfcl's rounds of 16)"
# RLPD's runs: 261k env steps, 5000 of them random, at each config's updates per env step
RLPD_RUN_UPDATES = {"rlpd_walltime": (261_000 - 5000) // 2, "rlpd_sample_efficient": (261_000 - 5000) * 16}


class Worker:
    """``run(n)``: n updates in a worker process; blocks until it reports them done."""

    def __init__(self, checkout: Path, setup: str, compile_: bool, env: dict[str, str | None] | None = None,
                 command: list[str] | None = None) -> None:
        """``env``: variables to set (a value) or unset (None) for this worker, over this process's;
        ``command``: another worker of the same protocol (``jax_update``'s) instead of ``worker.py``."""
        # the worker's source from this checkout, run against ``checkout``'s sacr2 (an older commit has no worker)
        env = {k: v for k, v in {**os.environ, **(env or {}), "PYTHONPATH": str(checkout)}.items() if v is not None}
        command = command or [sys.executable, "-c", WORKER.read_text(), setup, "1" if compile_ else "0"]
        self.proc = subprocess.Popen(command, cwd=checkout, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True)
        line = self.proc.stdout.readline().split()
        if not line or line[0] != "ready":
            raise RuntimeError(f"worker {setup} in {checkout} did not start")
        self.first_update_s = float(line[1])

    def __call__(self, n: int) -> None:
        self.proc.stdin.write(f"{n}\n")
        self.proc.stdin.flush()
        if self.proc.stdout.readline().strip() != "done":
            raise RuntimeError("worker died")

    def digest(self) -> str:
        """A hash of the worker's agent parameters as they stand."""
        self.proc.stdin.write("digest\n")
        self.proc.stdin.flush()
        return self.proc.stdout.readline().strip()

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=30)


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="python -m sacr2.bench.against", description=__doc__.splitlines()[0])
    p.add_argument("ref", help="the commit to compare with (e.g. 971a21a)")
    p.add_argument("--updates", type=int, default=40, help="updates per round and row")
    p.add_argument("--rounds", type=int, default=11)
    p.add_argument("--rlpd", action=argparse.BooleanOptionalAction, default=True, help="also time RLPD's updates")
    p.add_argument("--jax", action=argparse.BooleanOptionalAction, default=True,
                   help="and the same RLPD updates in JAX, jitted as rfcl runs them (sacr2.bench.jax_update)")
    args = p.parse_args(argv)
    jax = args.rlpd and args.jax and importlib.util.find_spec("jax") is not None
    if args.rlpd and args.jax and not jax:
        print("JAX rows left out: jax is not installed (the bench extra has it)")
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / "ref"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(old), args.ref], check=True)
        workers: dict[str, Worker] = {}
        try:
            for setup in ("sac", "sacr2_star"):
                for compile_ in (False, True):
                    tag = "compiled" if compile_ else "eager"
                    workers[f"{setup} {tag} @{args.ref}"] = Worker(old, setup, compile_)
                    workers[f"{setup} {tag} (this)"] = Worker(ROOT, setup, compile_)
            floors = {}
            if args.rlpd:
                torch.set_num_threads(1)  # the floors run here, one thread as each worker
                for setup in RLPD_RUN_UPDATES:
                    try:
                        workers[f"{setup} compiled @{args.ref}"] = Worker(old, setup, True)
                    except RuntimeError:
                        pass  # a commit from before RLPD: its row is left out
                    workers[f"{setup} compiled (this)"] = Worker(ROOT, setup, True)
                    if jax:
                        workers[f"{setup} {JAX_ROW}"] = Worker(ROOT, setup, True, command=[
                            sys.executable, "-m", "sacr2.bench.jax_update", setup])
                    obs, act, batch, hidden, extra = SETUPS[setup]
                    floors[f"{setup} floor"] = floor_runner(Shape(obs, act, tuple(hidden), batch, extra["critics"],
                                                                  extra.get("target_subset")))
            res = interleaved({**workers, **floors}, args.updates, args.rounds, warmup=max(2, args.updates // 10))
            # every row made the same updates on the same batches: equal digests, equal parameters
            digests = {name: w.digest() for name, w in workers.items()}
        finally:
            for w in workers.values():
                w.close()
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)
    info = machine()
    print(f"CPU: {info['cpu']} ({info['cpu_capability']}), torch {info['torch']}, 1 thread per row; "
          f"load average at the end {load_average()}")
    print(f"{'row':50s} {'updates/s':>10s} {'first update s':>15s}")
    for name, w in workers.items():
        print(f"{name:50s} {res[name]['rate']:10.1f} {w.first_update_s:15.1f}")
    for name in floors:
        print(f"{name:50s} {res[name]['rate']:10.1f}")
    print("\nthis checkout over REF, per setup (median over rounds of the in-round ratio), and whether both "
          "rows end with the same parameters, bit for bit:")
    for name in workers:
        if name.endswith("(this)") and (ref_name := name.replace("(this)", f"@{args.ref}")) in workers:
            new, ref = res[name]["rounds"], res[ref_name]["rounds"]
            same = "same parameters" if digests[name] == digests[ref_name] else "parameters differ"
            print(f"  {name.removesuffix(' (this)')}: {statistics.median(a / b for a, b in zip(new, ref)):.3f}, {same}")
    if args.rlpd:
        print("\nRLPD's updates over their floors (median over rounds of the in-round ratio):")
        for setup in RLPD_RUN_UPDATES:
            new, floor = res[f"{setup} compiled (this)"]["rounds"], res[f"{setup} floor"]["rounds"]
            print(f"  {setup}: {statistics.median(a / b for a, b in zip(new, floor)):.2f}")
        if jax:
            print(f"\nthis checkout's RLPD updates over the same updates in JAX ({JAX_ROW}; median over rounds "
                  "of the in-round ratio):")
            for setup in RLPD_RUN_UPDATES:
                new, ref = res[f"{setup} compiled (this)"]["rounds"], res[f"{setup} {JAX_ROW}"]["rounds"]
                print(f"  {setup}: {statistics.median(a / b for a, b in zip(new, ref)):.2f}")
        print("\none RLPD run here (261k env steps, updates only, at the measured rate):")
        for setup, updates in RLPD_RUN_UPDATES.items():
            rate = res[f"{setup} compiled (this)"]["rate"]
            print(f"  {setup}: {updates} updates / {rate:.1f} per s = {updates / rate / 3600:.1f} h")


if __name__ == "__main__":
    main()
