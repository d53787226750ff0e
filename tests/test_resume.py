"""Same seed, same metrics.csv; a run killed mid-way and resumed, the same metrics.csv again, and
the same final checkpoint, tensor for tensor."""
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from sacr2.log.provenance import read_provenance, source_version
from sacr2.log.run_folder import RUN_LOG
from test_cli import ROOT, run_cli

ARGS = ["algo=sacr2_star", "budget=smoke", "budget.updates=700", "logger.rollout_every=0",
        "train.checkpoint_every=150", "buffer=two", "algo.reset_to_demo=0.3"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    run = tmp_path_factory.mktemp("ref") / "run"
    proc = run_cli(*ARGS, f"hydra.run.dir={run}", cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return run


def test_same_seed_same_metrics(reference, tmp_path):
    run = tmp_path / "again"
    assert run_cli(*ARGS, f"hydra.run.dir={run}", cwd=ROOT).returncode == 0
    assert (run / "metrics.csv").read_bytes() == (reference / "metrics.csv").read_bytes()
    other = tmp_path / "seed1"
    assert run_cli(*ARGS, "seed=1", f"hydra.run.dir={other}", cwd=ROOT).returncode == 0
    assert (other / "metrics.csv").read_bytes() != (reference / "metrics.csv").read_bytes()


def _leaves(value, path=""):
    """Every value of a checkpoint by its path: tensors, numbers, RNG states."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, f"{path}/{k}")
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            yield from _leaves(v, f"{path}/{i}")
    else:
        yield path, value


def assert_same_final_checkpoint(run: Path, reference: Path) -> None:
    """The continuation's final checkpoint equals the uninterrupted run's bit for bit: every
    parameter and target parameter, Adam's moments and steps, log alpha, the replay's contents and
    priorities, the counters and the RNG states (the config differs: it names the run's folder)."""
    got, want = (torch.load(r / "checkpoint.pt", weights_only=False) for r in (run, reference))
    assert got["counters"]["finished"] and want["counters"]["finished"]
    got, want = ({p: v for p, v in _leaves(s) if not p.startswith("/config/")} for s in (got, want))
    assert got.keys() == want.keys()
    tensors = [p for p, v in want.items() if isinstance(v, torch.Tensor)]
    # what the comparison covers, so that a checkpoint that lost a part cannot pass by omission
    assert "/agent/log_alpha" in tensors and any(p.startswith("/agent/critic_target.") for p in tensors)
    for opt in ("actor_opt", "critic_opt", "alpha_opt"):
        for moment in ("exp_avg", "exp_avg_sq", "step"):
            assert any(p.startswith(f"/optimizers/{opt}/state/") and p.endswith(moment) for p in tensors), (opt, moment)
    for part in ("/storage/data", "/sampler/tree/leaves"):  # the transitions and their priorities
        assert any(p.startswith("/replay/") and p.endswith(part) for p in tensors), part
    for p, v in want.items():
        if isinstance(v, torch.Tensor):
            assert v.dtype == got[p].dtype and v.shape == got[p].shape and torch.equal(v, got[p]), p
        else:
            assert type(v) is type(got[p]) and (np.array_equal(v, got[p]) if isinstance(v, np.ndarray) else v == got[p]), p


def _kill_when(run: Path, proc: subprocess.Popen, rows: int, sig: int) -> None:
    deadline = time.time() + 240
    metrics = run / "metrics.csv"
    while time.time() < deadline and proc.poll() is None:
        if (run / "checkpoint.pt").exists() and metrics.exists() and len(metrics.read_text().splitlines()) > rows:
            proc.send_signal(sig)
            break
        time.sleep(0.2)
    proc.wait(timeout=240)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_killed_and_resumed_run_matches(reference, tmp_path, sig):
    run = tmp_path / "run"
    env = {"PYTHONPATH": str(ROOT), "PATH": str(Path(sys.executable).parent)}
    proc = subprocess.Popen([sys.executable, "-m", "sacr2", *ARGS, f"hydra.run.dir={run}"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _kill_when(run, proc, rows=4, sig=sig)
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    assert not state["counters"]["finished"], "the run ended before it was interrupted"
    partial = (run / "metrics.csv").read_bytes()
    resumed = run_cli(f"resume={run}", cwd=ROOT)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert (run / "metrics.csv").read_bytes() == (reference / "metrics.csv").read_bytes()
    assert partial and (reference / "metrics.csv").read_bytes().startswith(partial[: partial.rfind(b"\n") + 1])
    assert_same_final_checkpoint(run, reference)
    verify = subprocess.run([Path(sys.executable).with_name("rerun"), "rrd", "verify", run / "run.rrd"],
                            capture_output=True)
    assert verify.returncode == 0
    # one provenance entry per process that trained in the folder, each saying where it started
    entries = read_provenance(run)
    assert [e["start_update"] for e in entries] == [0, state["counters"]["online_updates"]]
    assert entries[1]["commit"] == source_version()["commit"]
    # and the run's log says where the continuation began
    c = state["counters"]
    assert (f"resumed from the checkpoint at {c['updates']} updates, {c['env_steps']} env steps "
            f"({c['episodes']} episodes)") in (run / RUN_LOG).read_text()


def test_a_run_started_again_where_an_attempt_left_rows_but_no_checkpoint_starts_anew(reference, tmp_path):
    """A job killed before its first checkpoint and launched again (a requeued job) writes its
    metrics.csv from the first episode, not after the attempt's rows."""
    run = tmp_path / "run"
    run.mkdir()
    rows = (reference / "metrics.csv").read_bytes().splitlines(keepends=True)
    (run / "metrics.csv").write_bytes(b"".join(rows[:3]))    # the attempt's header and 2 episodes
    again = run_cli(*ARGS, f"hydra.run.dir={run}", cwd=ROOT)
    assert again.returncode == 0, again.stderr[-3000:]
    assert (run / "metrics.csv").read_bytes() == (reference / "metrics.csv").read_bytes()


def test_resume_of_a_folder_without_run_is_one_line(tmp_path):
    proc = run_cli(f"resume={tmp_path}", cwd=ROOT)
    assert proc.returncode == 2
    assert f"resume={tmp_path}: no run there" in proc.stderr and "Traceback" not in proc.stderr


def test_corrupt_checkpoint_is_one_line_and_left_alone(reference, tmp_path):
    run = tmp_path / "run"
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "config.yaml").write_bytes((reference / ".hydra" / "config.yaml").read_bytes())
    (run / "checkpoint.pt").write_bytes(b"not a checkpoint")
    (run / "metrics.csv").write_bytes(b"kept\n")
    proc = run_cli(f"resume={run}", cwd=ROOT)
    assert proc.returncode == 2
    assert "checkpoint.pt: not a readable checkpoint" in proc.stderr and "Traceback" not in proc.stderr
    assert (run / "metrics.csv").read_bytes() == b"kept\n"
    assert (run / "checkpoint.pt").read_bytes() == b"not a checkpoint"


def test_two_envs_killed_mid_episode_and_resumed_matches(tmp_path):
    """With two sub-environments episodes end at different steps: the checkpoint holds the
    episodes in flight, and the continuation is still exact."""
    args = [*ARGS, "task.num_envs=2", "budget.updates=400", "train.checkpoint_every=100"]
    ref = tmp_path / "ref"
    assert run_cli(*args, f"hydra.run.dir={ref}", cwd=ROOT).returncode == 0
    run = tmp_path / "run"
    env = {"PYTHONPATH": str(ROOT), "PATH": str(Path(sys.executable).parent)}
    proc = subprocess.Popen([sys.executable, "-m", "sacr2", *args, f"hydra.run.dir={run}"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _kill_when(run, proc, rows=3, sig=signal.SIGKILL)
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    assert not state["counters"]["finished"]
    assert run_cli(f"resume={run}", cwd=ROOT).returncode == 0
    rows = (ref / "metrics.csv").read_bytes()
    assert (run / "metrics.csv").read_bytes() == rows and rows.count(b"\n") > 4
    assert_same_final_checkpoint(run, ref)
