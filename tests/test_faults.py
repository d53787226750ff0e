"""Faults a long sweep meets: a diverging loss, a full disk, bad demo files. Each ends in one clear
line and a non-zero exit, and nothing written before is damaged."""
import shutil
import subprocess

import pytest
import torch
from hydra import compose, initialize_config_dir

from skips import NO_TMPFS
from test_cli import ROOT, run_cli

SMOKE = ["algo=sac", "budget=smoke", "logger.rollout_every=0"]


def _cfg(*overrides):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def test_nan_loss_stops_with_the_loss_named_and_the_good_checkpoint_kept(tmp_path):
    from sacr2.log.checkpoint import load_checkpoint
    from sacr2.train import DivergedError, Trainer

    cfg = _cfg(*SMOKE, "train.checkpoint_every=50", "train.log_every=10")
    trainer = Trainer(cfg, tmp_path)
    real_update = trainer.agent.update

    def poisoned(batch):  # a real divergence: NaN weights in the critic from update 120 on
        if trainer.count.updates == 120:
            with torch.no_grad():
                trainer.agent.critic.layers[0].weight.fill_(float("nan"))
        return real_update(batch)

    trainer.agent.update = poisoned
    with pytest.raises(DivergedError) as err:
        trainer.run()
    message = str(err.value)
    assert "loss/critic_1step" in message and "last good checkpoint is kept" in message
    state = load_checkpoint(tmp_path / "checkpoint.pt")
    assert state["counters"]["updates"] < 120
    assert all(torch.isfinite(v).all() for v in state["agent"].values())


@pytest.fixture
def small_disk(tmp_path):
    mount = tmp_path / "disk"
    mount.mkdir()
    # 500 kB: room for the run's first checkpoint (~200 kB with the small networks below, written
    # beside the last one), not for its later ones, which the replay makes larger
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=500k", "tmpfs", str(mount)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(NO_TMPFS)
    yield mount
    subprocess.run(["umount", str(mount)], check=False)


def test_full_disk_is_one_line_and_the_previous_checkpoint_survives(small_disk):
    run = small_disk / "run"
    proc = run_cli(*SMOKE, "budget.updates=2000", "train.checkpoint_every=50", "algo.actor_hidden=[32,32]",
                   "algo.critic_hidden=[32,32]", f"hydra.run.dir={run}", cwd=ROOT)
    assert proc.returncode == 2, proc.stderr[-2000:]
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and "No space left on device" in last, last
    assert "Traceback" not in proc.stderr
    # a checkpoint written before the disk filled is there and intact, no half-written one beside it
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    assert state["counters"]["updates"] > 0 and state["counters"]["updates"] % 50 == 0
    assert not state["counters"]["finished"]
    assert all(torch.isfinite(v).all() for v in state["agent"].values())
    assert sorted(p.name for p in run.iterdir() if "checkpoint" in p.name) == ["checkpoint.pt"]
    rows = (run / "metrics.csv").read_text().splitlines()
    assert rows[0].startswith("episode,env_step")
    columns = len(rows[0].split(","))
    assert len(rows) > 2 and all(len(r.split(",")) == columns for r in rows[1:-1])  # only the row being written may be cut


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("demos") / "d.h5"
    proc = run_cli("demo.count=3", f"demo.path={path}", cwd=ROOT, module="sacr2.demos")
    assert proc.returncode == 0, proc.stderr[-2000:]
    return path


def _train_with_demos(path, tmp_path, *extra):
    return run_cli("algo=sac_demo", "demo=file", f"demo.path={path}", "budget=smoke", "logger.rollout_every=0",
                   f"hydra.run.dir={tmp_path / 'run'}", *extra, cwd=ROOT)


def test_missing_demo_file(tmp_path):
    proc = _train_with_demos(tmp_path / "nope.h5", tmp_path)
    assert proc.returncode == 2 and "nope.h5" in proc.stderr.strip().splitlines()[-1]
    assert "Traceback" not in proc.stderr


def test_corrupt_demo_file_is_refused_and_left_alone(demo_file, tmp_path):
    bad = tmp_path / "bad.h5"
    shutil.copy(demo_file.with_suffix(".json"), bad.with_suffix(".json"))
    bad.write_bytes(b"garbage" * 100)
    proc = _train_with_demos(bad, tmp_path)
    assert proc.returncode == 2 and "bad.h5" in proc.stderr.strip().splitlines()[-1]
    assert bad.read_bytes() == b"garbage" * 100


def test_demo_file_of_other_shapes_is_refused(demo_file, tmp_path):
    # the same file read by a task whose observations have another layout: another robot
    proc = _train_with_demos(demo_file, tmp_path, "task.robot=panda")
    assert proc.returncode == 2
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and str(demo_file) in last, last
