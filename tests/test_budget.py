"""A budget in env steps (budget=env_steps): each learner gets the updates of its own pace and
warm-up, worked by hand here; a bad one is one line; resume= extends it in env steps, the same run
as one started with the larger budget."""
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from sacr2.config import ConfigError, validate
from sacr2.schedule import updates_at, updates_for
from test_cli import ROOT, run_cli
from test_run_folder import files, one_line_error


def _compose(*overrides: str):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides))


def test_updates_for_hand_worked_paces():
    # paper sec. 5: 1000 random steps, then 1 update per 2 env steps: (261000 - 1000) / 2
    assert updates_for(261000, random_steps=1000, k=2, u=1) == 130000
    # RLPD's wall-time pace: 5000 random steps, then 16 updates per 32 env steps: 16 x 8000
    assert updates_for(261000, random_steps=5000, k=32, u=16) == 128000
    # 1 update per env step after 5000: 256000; a budget between two rounds pays only whole rounds
    assert updates_for(261000, random_steps=5000, k=1, u=1) == 256000
    assert updates_for(5031, random_steps=5000, k=32, u=16) == 0
    # 100 random steps with 8 envs take 13 collector steps (104 env steps): 1000 online env steps left
    assert updates_for(1104, random_steps=100, k=1, u=16, num_envs=8) == 16000


def test_updates_for_is_the_schedule_read_at_the_budget():
    """The loop's schedule (updates_at) has paid exactly the budget's updates once the env steps are spent."""
    for random_steps, k, u, envs in [(1000, 2, 1, 1), (5000, 32, 16, 8), (100, 1, 16, 8)]:
        n = updates_for(50000, random_steps=random_steps, k=k, u=u, num_envs=envs)
        paid = updates_at(50000 + envs, random_steps=random_steps, pretrain_updates=0, k=k, u=u, num_envs=envs)
        assert int(paid) == n > 0


@pytest.mark.parametrize("variant, preset", [
    ("sac_demo_star", "paper"),                         # 130000 at 2 env steps per update
    ("rlpd_walltime", "paper_rlpd"),                    # 128000 at RLPD's wall-time pace
    ("rlpd_low_alpha_utd1_pretrain", "paper_rlpd_utd1"),  # 256000 at 1 update per env step
])
def test_the_papers_env_steps_give_each_learner_its_presets_updates(variant, preset):
    cfg = _compose(f"variant={variant}", "budget=env_steps")
    validate(cfg)
    assert cfg.budget.env_steps == 261000
    assert cfg.budget.updates == _compose(f"variant={variant}", f"budget={preset}").budget.updates


def test_the_budget_follows_the_warm_up_scale_and_a_typed_env_step_count():
    # 1000 random steps x 0.1 = 100: (500000 - 100) / 2
    cfg = _compose("variant=sac_demo_star", "budget=env_steps", "budget.env_steps=500000", "budget.warmup_scale=0.1")
    assert cfg.budget.updates == 249950


@pytest.mark.parametrize("overrides, message", [
    (["budget.env_steps=900"], "budget.env_steps=900 is invalid: the 1000 random env steps before the first update"),
    (["budget.updates=5"], "budget.updates=5 disagrees with budget.env_steps=261000, which is 130000 updates"),
])
def test_a_budget_that_does_not_hold_is_refused_by_name(overrides, message):
    with pytest.raises(ConfigError, match=message):
        validate(_compose("algo=sac", "budget=env_steps", *overrides))


ARGS = ["algo=sac", "budget=env_steps", "budget.warmup_scale=0.1", "logger.rollout_every=0",
        "logger.progress=false", "train.checkpoint_every=100"]


def test_a_budget_too_small_is_one_line_at_the_cli(tmp_path):
    line = one_line_error(run_cli(*ARGS, "budget.env_steps=50", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT))
    assert "budget.env_steps=50 is invalid: the 100 random env steps" in line, line
    assert not (tmp_path / "run" / "metrics.csv").exists()


def test_resume_extends_a_run_in_env_steps_as_a_run_started_with_them(tmp_path):
    run = tmp_path / "run"
    first = run_cli(*ARGS, "budget.env_steps=500", f"hydra.run.dir={run}", cwd=ROOT)  # (500 - 100) / 2 = 200
    assert first.returncode == 0, first.stderr[-3000:]
    assert "done: 200 updates" in (run / "train.log").read_text()
    before = files(run)
    # an extension in updates would leave the env steps stating another budget: refused, nothing touched
    line = one_line_error(run_cli(f"resume={run}", "budget.updates=400", cwd=ROOT))
    assert "budget.updates=400 disagrees with budget.env_steps=500, which is 200 updates" in line, line
    assert files(run) == before
    extended = run_cli(f"resume={run}", "budget.env_steps=900", cwd=ROOT)  # (900 - 100) / 2 = 400
    assert extended.returncode == 0, extended.stderr[-3000:]
    fresh = tmp_path / "fresh"
    assert run_cli(*ARGS, "budget.env_steps=900", f"hydra.run.dir={fresh}", cwd=ROOT).returncode == 0
    assert (run / "metrics.csv").read_bytes() == (fresh / "metrics.csv").read_bytes()
    assert "extending the run from 200 to 400 updates" in (run / "train.log").read_text()
    config = (run / ".hydra" / "config.yaml").read_text()
    assert "env_steps: 900" in config and "${sacr2.updates_for:" in config  # the updates still follow it
    overrides = (run / ".hydra" / "overrides.yaml").read_text()
    assert "budget.env_steps=900" in overrides and "budget.env_steps=500" not in overrides
    again = run_cli(f"resume={run}", cwd=ROOT)
    assert again.returncode == 0 and "the run is already finished" in again.stdout + again.stderr


def test_a_finished_run_in_env_steps_hints_its_own_extension(tmp_path: Path):
    run = tmp_path / "run"
    assert run_cli(*ARGS, "budget.env_steps=500", f"hydra.run.dir={run}", cwd=ROOT).returncode == 0
    line = one_line_error(run_cli(*ARGS, "budget.env_steps=900", f"hydra.run.dir={run}", cwd=ROOT))
    assert "holds a run of another config" in line and f"resume={run} budget.env_steps=N" in line, line
