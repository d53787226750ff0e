"""Tiny two-job sweeps through the real launchers: joblib (local parallel) and submitit (local)."""
import csv

import pytest
import torch

from test_cli import ROOT, run_cli

TINY = ["algo=sac", "seed=0,1", "budget=smoke", "budget.updates=40", "algo.random_steps=100",
        "logger.rollout_every=0"]


@pytest.mark.parametrize("launcher", ["local", "submitit_local_cpu"])
def test_two_job_sweep(launcher, tmp_path):
    pytest.importorskip({"local": "hydra_plugins.hydra_joblib_launcher",
                         "submitit_local_cpu": "hydra_plugins.hydra_submitit_launcher"}[launcher])
    proc = run_cli("-m", f"hydra/launcher={launcher}", *TINY, f"hydra.sweep.dir={tmp_path}", cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    runs = sorted(p for p in tmp_path.iterdir() if (p / "metrics.csv").exists())
    assert [r.name for r in runs] == ["0_sac_s0", "1_sac_s1"]
    first = [list(csv.DictReader(open(r / "metrics.csv"))) for r in runs]
    assert all(rows for rows in first)
    # each job ran its own seed to the end of its budget ...
    states = [torch.load(r / "checkpoint.pt", weights_only=False) for r in runs]
    for seed, state in enumerate(states):
        assert state["config"]["seed"] == seed and state["counters"]["finished"]
        assert state["counters"]["online_updates"] == 40
    # ... and two seeds are two different runs: each parameter of the agent differs between them
    for name, value in states[0]["agent"].items():
        assert value.numel() == 1 or not torch.equal(value, states[1]["agent"][name]), name
    assert not torch.equal(states[0]["rng"]["torch"], states[1]["rng"]["torch"])
