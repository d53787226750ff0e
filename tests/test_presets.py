"""Every algorithm preset composes and completes budget=smoke, in one real Hydra multirun."""
import csv

import pytest
import yaml

from test_cli import ROOT, run_cli

PRESETS = ["sac", "sac_demo", "sacfd", "sacbc", "sqil", "sacr2", "sac_demo_star", "sacr2_star", "rlpd"]


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("presets")
    proc = run_cli("-m", f"algo={','.join(PRESETS)}", "budget=smoke", "logger.rollout_every=0",
                   f"hydra.sweep.dir={out}", "hydra.sweep.subdir=${algo.name}", cwd=ROOT, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out


@pytest.mark.parametrize("preset", PRESETS)
def test_preset_completes_smoke(sweep, preset):
    run = sweep / preset
    cfg = yaml.safe_load((run / ".hydra" / "config.yaml").read_text())
    assert cfg["algo"]["name"] == preset
    with open(run / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows, "no episode finished"
    uses_demos = preset != "sac"
    assert (int(rows[-1]["demo_transitions"]) > 0) == uses_demos
    assert (run / "checkpoint.pt").is_file() and (run / "run.rrd").is_file()


def test_presets_are_compositions(sweep):
    """Each preset differs from its parent only in the switches the paper names."""
    cfg = {p: yaml.safe_load((sweep / p / ".hydra" / "config.yaml").read_text()) for p in PRESETS}
    assert cfg["sac"]["demo"]["source"] == "none" and not cfg["sac"]["buffer"]["per"]["enabled"]
    assert cfg["sac_demo"]["buffer"]["per"]["enabled"] and cfg["sac_demo"]["algo"]["pretrain_updates"] == 3000
    assert cfg["sacfd"]["algo"]["nstep"]["enabled"] and cfg["sacfd"]["buffer"]["per"]["sacfd"]
    assert cfg["sacbc"]["buffer"]["kind"] == "two" and cfg["sacbc"]["algo"]["bc"]["enabled"]
    assert cfg["sacbc"]["algo"]["reset_to_demo"] == 0.1
    assert cfg["sqil"]["algo"]["rewards"]["scheme"] == "sqil" and cfg["sqil"]["buffer"]["demo_fraction"] == 0.5
    assert cfg["sacr2"]["algo"]["rewards"]["scheme"] == "sacr2"
    rlpd = cfg["rlpd"]  # on SAC, not on SAC+Demo: no PER, pre-training or L2 (tests/test_rlpd.py has its values)
    assert rlpd["buffer"]["kind"] == "two" and not rlpd["buffer"]["per"]["enabled"]
    assert rlpd["algo"]["pretrain_updates"] == 0 and rlpd["algo"]["l2"] == 0 and rlpd["algo"]["critics"] == 10
    for star, base in [("sac_demo_star", "sac_demo"), ("sacr2_star", "sacr2")]:
        a, b = cfg[star]["algo"], cfg[base]["algo"]
        assert a["nstep"]["enabled"] and a["bc"]["enabled"]
        assert {k: v for k, v in a.items() if k not in ("name", "nstep", "bc")} == \
               {k: v for k, v in b.items() if k not in ("name", "nstep", "bc")}
