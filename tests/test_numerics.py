"""numerics=portable: each library runs the pinned kernels (read back from the library itself), a
process that already chose others is refused, and a run records its mode."""
import subprocess
import sys

import pytest

from sacr2.log.provenance import read_provenance
from test_cli import ROOT, run_cli

# A fresh process: what a mode does depends on what the process has already run.
PROBE = """
import sys, torch
import torch._inductor.config as inductor
from sacr2 import numerics
{before}
try:
    numerics.apply(sys.argv[1])
except Exception as err:
    print("refused:", err)
    raise SystemExit(0)
torch.randn(8, 8) @ torch.randn(8, 8)
print(torch.backends.cpu.get_cpu_capability(), numerics.mkl_branch(), inductor.cpp.march, numerics.describe()["mode"])
"""


def probe(mode: str, before: str = "", env: dict | None = None) -> str:
    import os

    out = subprocess.run([sys.executable, "-c", PROBE.format(before=before), mode], cwd=ROOT, capture_output=True,
                         text=True, timeout=300, env={**os.environ, **(env or {})})
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.strip().splitlines()[-1]


def test_portable_pins_every_library():
    # MKL's report is the proof: it names the branch it actually runs, which on a CPU not made by
    # Intel is AUTO for any ISA branch (AVX2 included) and COMPATIBLE only when asked for that.
    assert probe("portable") == "AVX2 COMPATIBLE,STRICT x86-64-v3 portable"


def test_native_leaves_the_libraries_alone():
    isa, mkl, march, mode = probe("native").split()
    assert (mkl, march, mode) == ("OFF", "None", "native")
    assert isa in ("AVX2", "AVX512")


def test_a_process_that_already_chose_its_kernels_is_refused():
    # ATen and MKL fix their choice at their first operation: here, with ATen capped lower still.
    out = probe("portable", before="torch.ones(3).sum(); torch.ones(2, 2) @ torch.ones(2, 2)",
                env={"ATEN_CPU_CAPABILITY": "default"})
    assert out.startswith("refused: numerics=portable: this process already runs ATen DEFAULT and MKL OFF")


def test_a_run_records_its_mode(tmp_path):
    runs = {}
    for mode in ("portable", "native"):
        run = tmp_path / mode
        proc = run_cli("algo=sac", "budget=smoke", "budget.updates=60", "logger.rollout_every=0", f"numerics={mode}",
                       f"hydra.run.dir={run}", cwd=ROOT)
        assert proc.returncode == 0, proc.stderr[-3000:]
        [entry] = read_provenance(run)
        runs[mode] = entry["numerics"]
    portable, native = runs["portable"], runs["native"]
    assert portable["mode"] == "portable" and portable["mkl_branch"] == "COMPATIBLE,STRICT"
    assert portable["env"]["ATEN_CPU_CAPABILITY"] == "avx2" and portable["inductor_march"] == "x86-64-v3"
    assert native["mode"] == "native" and native["env"]["MKL_CBWR"] is None


@pytest.mark.parametrize("value,shown", [("fast", "'fast'"), ("true", "True")])
def test_an_unknown_mode_is_one_line(value, shown, tmp_path):
    proc = run_cli(f"numerics={value}", "budget=smoke", f"hydra.run.dir={tmp_path / 'r'}", cwd=ROOT)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [f"error: numerics={shown} is invalid: expected one of native, portable"]
