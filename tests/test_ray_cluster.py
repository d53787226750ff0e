"""hydra/launcher=ray_cluster on a real Ray cluster: a head started here on loopback, a 2-run smoke
sweep through the launcher whose runs equal the same runs typed alone, and a run whose worker is
killed mid-run, relaunched into its folder (by Ray itself, or by typing the sweep again), where it
resumes from its checkpoint and ends as the uninterrupted run."""
from __future__ import annotations

import importlib.util
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from typing import Iterator

import pytest
import torch

from sacr2.log.provenance import read_provenance
from test_cli import ROOT
from test_run_folder import wait_for

if importlib.util.find_spec("ray") is None or importlib.util.find_spec("hydra_plugins.hydra_ray_launcher") is None:
    # CI installs it with make test: there the skip fails the run (tests/conftest.py)
    pytest.skip('Ray is not installed: pip install -e ".[ray]" (make test installs it)', allow_module_level=True)

RAY = Path(sys.executable).with_name("ray")
# checkpoint_every cannot change metrics.csv (sacr2.log.run_folder): it only gives the killed run
# a checkpoint to resume from well before its end.
ARGS = ["algo=sac", "budget=smoke", "logger.rollout_every=0", "logger.progress=false", "train.checkpoint_every=50"]
SEEDS = (0, 1)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rows(run: Path) -> int:
    metrics = run / "metrics.csv"
    return len(metrics.read_bytes().splitlines()) - 1 if metrics.is_file() else 0


@pytest.fixture(scope="module")
def cluster(tmp_path_factory) -> Iterator[dict[str, str]]:
    """A Ray head on 127.0.0.1 (no dashboard, its own temp dir); yields the environment of a
    driver that joins it (RAY_ADDRESS). The head runs with --block in a process group of its own,
    and is stopped by signalling that group: `ray stop` would stop every Ray cluster of the machine."""
    tmp = tmp_path_factory.mktemp("ray")
    port = free_port()
    env = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    env.update({
        "PYTHONPATH": str(ROOT),  # the workers import this checkout's sacr2
        # Ray swaps 127.0.0.1 for the machine's outward address unless multi-node clusters are
        # off; off, every socket of the head and its workers stays on loopback.
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",
        # Ray 2.61 requires a token by default; one for this cluster alone.
        "RAY_AUTH_TOKEN": secrets.token_hex(32),
        "RAY_USAGE_STATS_ENABLED": "0",
    })
    log = tmp / "head.log"
    with open(log, "wb") as out:
        head = subprocess.Popen(
            [RAY, "start", "--head", "--block", "--node-ip-address=127.0.0.1", f"--port={port}",
             f"--ray-client-server-port={free_port()}", f"--dashboard-agent-listen-port={free_port()}",
             "--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={tmp / 'session'}",
             "--num-cpus=2"],
            env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        wait_for(lambda: b"Ray runtime started" in log.read_bytes(), head, "the Ray head started", timeout=180)
        yield {**env, "RAY_ADDRESS": f"127.0.0.1:{port}", "HYDRA_FULL_ERROR": "0"}
    finally:
        stop_group(head)


def stop_group(head: subprocess.Popen) -> None:
    """SIGTERM the head's process group (ray start, GCS, raylet, agents, workers), SIGKILL what is
    left after a grace period (the GCS outlasts a SIGTERM by far longer), and check nothing survived."""
    group = head.pid  # start_new_session: the group is the head's pid
    for sig, grace in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 10.0)):
        try:
            os.killpg(group, sig)
        except ProcessLookupError:
            break
        deadline = time.time() + grace
        while time.time() < deadline:
            if head.poll() is None:
                time.sleep(0.2)
                continue
            try:
                os.killpg(group, 0)
            except ProcessLookupError:
                return
            time.sleep(0.2)
    if head.poll() is None:
        head.wait(timeout=10)
    try:
        os.killpg(group, 0)
    except ProcessLookupError:
        return
    raise AssertionError(f"processes of the Ray head's group {group} outlived SIGKILL")


def sweep(cluster: dict[str, str], sweep_dir: Path, log: Path, *extra: str) -> subprocess.Popen:
    """The sweep's driver, its output in ``log`` (a pipe left unread while the test waits on the
    run could fill and stall it)."""
    with open(log, "wb") as out:
        return subprocess.Popen(
            [sys.executable, "-m", "sacr2", "-m", "hydra/launcher=ray_cluster", *ARGS, *extra,
             f"hydra.sweep.dir={sweep_dir}"],
            cwd=ROOT, env=cluster, stdout=out, stderr=subprocess.STDOUT)


def finish(proc: subprocess.Popen, log: Path, timeout: float = 900) -> tuple[int, str]:
    proc.wait(timeout=timeout)
    return proc.returncode, log.read_text(errors="replace")


@pytest.fixture(scope="module")
def alone(tmp_path_factory) -> dict[int, Path]:
    """Each seed's run typed alone (no launcher, no Ray), the two side by side."""
    root = tmp_path_factory.mktemp("alone")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "0"}
    procs = {}
    for seed in SEEDS:
        with open(root / f"{seed}.log", "wb") as out:  # a file: the other run's pipe would go unread
            procs[seed] = subprocess.Popen([sys.executable, "-m", "sacr2", *ARGS, f"seed={seed}",
                                            f"hydra.run.dir={root / str(seed)}"],
                                           cwd=ROOT, env=env, stdout=out, stderr=subprocess.STDOUT)
    for seed, proc in procs.items():
        rc, out = finish(proc, root / f"{seed}.log")
        assert rc == 0, out[-3000:]
    return {seed: root / str(seed) for seed in SEEDS}


def test_two_run_sweep_on_the_cluster_equals_the_runs_alone(cluster, alone, tmp_path):
    sweep_dir, log = tmp_path / "sweep", tmp_path / "driver.log"
    driver = sweep(cluster, sweep_dir, log, "seed=0,1")
    rc, out = finish(driver, log)
    assert rc == 0, out[-3000:]
    assert "Connected to Ray cluster" in out and cluster["RAY_ADDRESS"] in out
    runs = sorted(p for p in sweep_dir.iterdir() if p.is_dir())
    assert [r.name for r in runs] == ["0_sac_s0", "1_sac_s1"]
    for seed, run in zip(SEEDS, runs):
        # trained in a Ray worker, not in the driver
        assert not (run / "run.lock").read_text().startswith(f"pid {driver.pid} ")
        assert rows(run) >= 3
        assert (run / "metrics.csv").read_bytes() == (alone[seed] / "metrics.csv").read_bytes(), run.name
        assert torch.load(run / "checkpoint.pt", weights_only=False)["counters"]["finished"]


def worker_pid(run: Path) -> int:
    """The process that holds the run folder (sacr2.log.run_folder writes `pid PID host HOST ...`)."""
    words = (run / "run.lock").read_text().split()
    assert words[0] == "pid" and words[2] == "host" and words[3] == socket.gethostname(), words
    return int(words[1])


@pytest.mark.parametrize("relaunch", ["ray", "typed"])
def test_run_killed_on_its_worker_resumes_and_ends_as_the_run_alone(cluster, alone, tmp_path, relaunch):
    """SIGKILL the worker training seed 0 once it has a checkpoint and a few episodes. "ray": Ray
    reruns the task (max_retries) in a new worker; "typed": no retries, the sweep fails and the
    same command typed again relaunches the run. Either way the run resumes from its checkpoint."""
    extra = ["seed=0"] + (["hydra.launcher.ray.remote.max_retries=0"] if relaunch == "typed" else [])
    sweep_dir, log = tmp_path / "sweep", tmp_path / "driver.log"
    run = sweep_dir / "0_sac_s0"
    driver = sweep(cluster, sweep_dir, log, *extra)
    try:
        wait_for(lambda: (run / "checkpoint.pt").is_file() and rows(run) >= 2, driver,
                 "a checkpoint and two episodes", timeout=600)
        killed = worker_pid(run)
        assert killed != driver.pid
        os.kill(killed, signal.SIGKILL)
        rc, out = finish(driver, log)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait(timeout=60)
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    if relaunch == "typed":
        assert rc != 0, "the sweep succeeded although its only run was killed"
        assert not state["counters"]["finished"], "the run ended before it was killed"
        again = tmp_path / "again.log"
        rc, out = finish(sweep(cluster, sweep_dir, again, *extra), again)
    assert rc == 0, out[-3000:]
    assert worker_pid(run) != killed
    entries = read_provenance(run)
    assert len(entries) == 2 and entries[0]["start_update"] == 0 and entries[1]["start_update"] > 0, entries
    assert torch.load(run / "checkpoint.pt", weights_only=False)["counters"]["finished"]
    assert (run / "metrics.csv").read_bytes() == (alone[0] / "metrics.csv").read_bytes()
