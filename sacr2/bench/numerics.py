"""``python -m sacr2.bench.numerics``: what each numeric library's choice of kernels does to a run's
numbers, and what ``numerics=portable`` costs, in one run.

Each row is a worker process (``sacr2.bench.worker``) doing SACR2*'s update on the same seeded
batches, under ``numerics=portable`` with one library's setting changed back to what this CPU, or
another CPU kind, would choose by itself. After the same number of updates, a row whose
parameters differ from the portable row's shows a setting that decides the numbers, and so one
that portable mode must pin; ``native`` is this machine's own choice of all of them. The rows
take their rounds in turn (one thread each), so the rate of ``native`` over ``portable`` is the
mode's cost here.
"""
from __future__ import annotations

import argparse
import statistics

from sacr2.bench.against import ROOT, Worker
from sacr2.bench.timing import interleaved, load_average, machine
from sacr2.numerics import PORTABLE_ENV, PORTABLE_MARCH

# numerics.apply's settings as a worker's environment. Inductor's simdlen (256 there) has no
# variable; unset, inductor takes its vector ISA from ATEN_CPU_CAPABILITY: AVX2, 256 bits, the same.
PORTABLE = {**PORTABLE_ENV, "TORCHINDUCTOR_CPP_MARCH": PORTABLE_MARCH}
NATIVE = {k: None for k in PORTABLE}
# row: (what it stands for, the variables over PORTABLE; None unsets one)
ROWS: dict[str, tuple[str, dict[str, str | None]]] = {
    "portable": ("numerics=portable", {}),
    "native": ("this CPU's own choice of every library", NATIVE),
    "aten default": ("ATen without vector kernels (a CPU without AVX2)", {"ATEN_CPU_CAPABILITY": "default"}),
    "mkl auto": ("MKL's CNR AUTO branch (its own per-CPU dispatch)", {"MKL_CBWR": "AUTO"}),
    "mkl off": ("MKL without CNR", {"MKL_CBWR": None}),
    "onednn uncapped": ("oneDNN at this CPU's ISA", {"ONEDNN_MAX_CPU_ISA": None}),
    "march native": ("inductor's C++ for this CPU (-march=native)", {"TORCHINDUCTOR_CPP_MARCH": None}),
}
EAGER_ROWS = ("portable", "native", "aten default", "mkl off")
# Inductor (torch 2.13) cannot build its kernels under ATEN_CPU_CAPABILITY=default: it still emits
# at::vec code, without the ISA's macros. That row runs eager only.
COMPILED_ROWS = tuple(row for row in ROWS if row != "aten default")


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="python -m sacr2.bench.numerics", description=__doc__.splitlines()[0])
    p.add_argument("--updates", type=int, default=40, help="updates per round and row")
    p.add_argument("--rounds", type=int, default=11)
    p.add_argument("--setup", default="sacr2_star", help="a setup of sacr2.bench.worker.SETUPS")
    args = p.parse_args(argv)
    workers: dict[tuple[str, bool], Worker] = {}
    try:
        for compile_ in (True, False):
            for row, (_, env) in ROWS.items():
                if row in (COMPILED_ROWS if compile_ else EAGER_ROWS):
                    workers[row, compile_] = Worker(ROOT, args.setup, compile_, {**PORTABLE, **env})
        names = {f"{row} {'compiled' if c else 'eager'}": w for (row, c), w in workers.items()}
        res = interleaved(names, args.updates, args.rounds, warmup=max(2, args.updates // 10))
        digests = {key: w.digest() for key, w in workers.items()}
    finally:
        for w in workers.values():
            w.close()
    info = machine()
    print(f"CPU: {info['cpu']} ({info['cpu_capability']}), torch {info['torch']}, {args.setup}, 1 thread per row, "
          f"{1 + args.updates * (args.rounds + 1)} updates per row; load average at the end {load_average()}")
    for compile_ in (True, False):
        tag = "compiled" if compile_ else "eager"
        ref = res[f"portable {tag}"]["rounds"]
        print(f"\n{tag}: {'row':18s} {'same numbers as portable':>25s} {'updates/s':>10s} {'over portable':>14s}  stands for")
        for row, (what, _) in ROWS.items():
            if (row, compile_) not in workers:
                continue
            r = res[f"{row} {tag}"]
            same = "yes" if digests[row, compile_] == digests["portable", compile_] else "no"
            ratio = statistics.median(a / b for a, b in zip(r["rounds"], ref))
            print(f"{'':{len(tag) + 2}s}{row:18s} {same:>25s} {r['rate']:10.1f} {ratio:14.3f}  {what}")


if __name__ == "__main__":
    main()
