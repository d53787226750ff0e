"""A run folder belongs to one process and one config (issue 15), with real processes:
a second process is refused while the first runs and gets in once it died; a rerun with another
config is refused and leaves the folder as it was; resume= refuses overrides that change the
outcome, and extends the budget: bit-identical to a run started with it, or (PER) with the run's
first part unchanged."""
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from test_cli import ROOT, run_cli

ARGS = ["algo=sac", "budget=smoke", "logger.rollout_every=0", "logger.progress=false", "train.checkpoint_every=100"]
PER = ["buffer.per.enabled=true"]


def files(run: Path) -> dict[str, bytes]:
    return {str(p.relative_to(run)): p.read_bytes() for p in sorted(run.rglob("*")) if p.is_file()}


def popen(*args: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "0"}
    return subprocess.Popen([sys.executable, "-m", "sacr2", *args], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_for(predicate, proc: subprocess.Popen, what: str, timeout: float = 240) -> None:
    deadline = time.time() + timeout
    while not predicate():
        assert proc.poll() is None, f"the process ended (rc {proc.returncode}) before {what}"
        assert time.time() < deadline, f"timed out waiting for {what}"
        time.sleep(0.2)


def one_line_error(proc: subprocess.CompletedProcess) -> str:
    assert proc.returncode == 2, proc.stderr[-3000:]
    lines = [line for line in proc.stderr.splitlines() if line.startswith("error: ")]
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr[-3000:]
    return lines[0]


def finished_run(tmp_path_factory, name: str, *extra: str) -> Path:
    run = tmp_path_factory.mktemp(name) / "run"
    proc = run_cli(*ARGS, *extra, f"hydra.run.dir={run}", cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return run


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return finished_run(tmp_path_factory, "base", "budget.updates=200")


@pytest.fixture(scope="module")
def base_per(tmp_path_factory):
    return finished_run(tmp_path_factory, "base_per", "budget.updates=200", *PER)


def copy(run: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(run, tmp_path / "run"))


def test_second_process_is_refused_and_a_dead_holders_lock_is_free(tmp_path):
    run = tmp_path / "run"
    args = [*ARGS, "budget.updates=5000", "train.checkpoint_every=50", f"hydra.run.dir={run}"]
    first = popen(*args)
    try:
        wait_for(lambda: (run / "checkpoint.pt").is_file(), first, "the first checkpoint")
        assert (run / "run.lock").read_text().startswith(f"pid {first.pid} host ")
        hydra_before = files(run / ".hydra")
        for extra in ([], ["seed=5"]):  # the same command twice, or another config: the lock comes first
            second = run_cli(*args, *extra, cwd=ROOT)
            line = one_line_error(second)
            assert str(run) in line and f"pid {first.pid} host " in line, line
            assert files(run / ".hydra") == hydra_before
        assert first.poll() is None, "the refused process disturbed the first"
    finally:
        first.kill()
        first.wait(timeout=60)
    # The kernel released the dead process's lock: the requeued job gets in and resumes.
    partial = (run / "metrics.csv").read_bytes()
    requeued = popen(*args)
    try:
        wait_for(lambda: (run / "run.lock").read_text().startswith(f"pid {requeued.pid} host "),
                 requeued, "the requeued job took the lock")
        wait_for(lambda: len((run / "metrics.csv").read_bytes()) > len(partial), requeued,
                 "the requeued job wrote an episode")
        requeued.send_signal(signal.SIGTERM)  # checkpoint, stop
        assert requeued.wait(timeout=240) == 128 + signal.SIGTERM
    finally:
        if requeued.poll() is None:
            requeued.kill()
            requeued.wait(timeout=60)
    assert not torch.load(run / "checkpoint.pt", weights_only=False)["counters"]["finished"]


def test_rerun_with_another_config_is_refused_and_changes_nothing(base, tmp_path):
    run = copy(base, tmp_path)
    before = files(run)
    line = one_line_error(run_cli(*ARGS, "budget.updates=200", "seed=5", f"hydra.run.dir={run}", cwd=ROOT))
    assert f"{run}: holds a run of another config (seed: 0 -> 5)" in line, line
    assert files(run) == before
    line = one_line_error(run_cli(*ARGS, "budget.updates=400", f"hydra.run.dir={run}", cwd=ROOT))
    assert "budget.updates: 200 -> 400" in line and f"resume={run} budget.updates=N" in line, line
    assert files(run) == before
    # Keys that cannot change the outcome do not count: the (finished) run is found finished.
    same = run_cli(*ARGS, "budget.updates=200", "logger.spawn=false", "train.log_every=100",
                   f"hydra.run.dir={run}", cwd=ROOT)
    assert same.returncode == 0 and "the run is already finished" in same.stdout + same.stderr, same.stderr[-3000:]
    assert (run / "metrics.csv").read_bytes() == before["metrics.csv"]


@pytest.mark.parametrize("override, message", [
    ("seed=5", "would change the run's outcome (seed: 0 -> 5)"),
    ("algo.gamma=0.9", "would change the run's outcome (algo.gamma: 0.99 -> 0.9)"),
    ("algo=sacr2", "algo=sacr2 cannot apply"),
    ("budget.updates=100", "budget.updates=100: a run can only be extended (it has budget.updates=200)"),
])
def test_resume_refuses_overrides_that_change_the_outcome(base, tmp_path, override, message):
    run = copy(base, tmp_path)
    before = files(run)
    line = one_line_error(run_cli(f"resume={run}", override, cwd=ROOT))
    assert f"resume={run}: {message}" in line, line
    assert files(run) == before


def test_extended_run_equals_a_run_started_with_the_larger_budget(base, tmp_path):
    run = copy(base, tmp_path)
    extended = run_cli(f"resume={run}", "budget.updates=400", "logger.progress=false", cwd=ROOT)
    assert extended.returncode == 0, extended.stderr[-3000:]
    fresh = tmp_path / "fresh"
    assert run_cli(*ARGS, "budget.updates=400", f"hydra.run.dir={fresh}", cwd=ROOT).returncode == 0
    rows = (fresh / "metrics.csv").read_bytes()
    assert (run / "metrics.csv").read_bytes() == rows
    assert rows.count(b"\n") > (base / "metrics.csv").read_bytes().count(b"\n")
    assert "updates: 400" in (run / ".hydra" / "config.yaml").read_text()
    overrides = (run / ".hydra" / "overrides.yaml").read_text()
    assert "budget.updates=400" in overrides and "budget.updates=200" not in overrides
    # the continuation's lines follow the first part's in the run's own log (its wall time's source)
    log = (run / "train.log").read_text()
    assert log.startswith((base / "train.log").read_text()) and "done: 200 updates" in log
    assert "extending the run from 200 to 400 updates" in log and "done: 400 updates" in log
    again = run_cli(f"resume={run}", cwd=ROOT)
    assert again.returncode == 0 and "the run is already finished" in again.stdout + again.stderr


def test_extended_per_run_keeps_its_first_part_and_its_beta_schedule(base_per, tmp_path):
    run = copy(base_per, tmp_path)
    first_part = (base_per / "metrics.csv").read_bytes()
    extended = run_cli(f"resume={run}", "budget.updates=400", cwd=ROOT)
    assert extended.returncode == 0, extended.stderr[-3000:]
    rows = (run / "metrics.csv").read_bytes()
    assert rows.startswith(first_part) and rows.count(b"\n") > first_part.count(b"\n")
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    assert state["counters"]["finished"] and state["counters"]["online_updates"] == 400
    assert state["schedule_updates"] == 200  # beta reached 1 at the run's own end and stays there
