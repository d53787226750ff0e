"""The real CLI, end to end, and its answers to bad input."""
import csv
import math
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from hydra._internal.utils import get_args_parser

from sacr2.__main__ import hydra_argv
from sacr2.config import ConfigError, check_added_keys, check_plain_keys

ROOT = Path(__file__).resolve().parents[1]
RERUN = Path(sys.executable).with_name("rerun")


def run_cli(*args: str, cwd: Path, module: str = "sacr2", timeout: int = 300) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "0"}
    return subprocess.run([sys.executable, "-m", module, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)


def read_rows(path: Path) -> list[dict]:
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("smoke")
    run_dir = out / "run"
    proc = run_cli("algo=sac", "budget=smoke", "logger.rollout_every=5", f"hydra.run.dir={run_dir}", cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return run_dir


def test_smoke_run_writes_metrics_checkpoint_and_config(smoke_run):
    rows = read_rows(smoke_run / "metrics.csv")
    assert len(rows) >= 5
    assert list(rows[0]) == ["episode", "env_step", "update", "success", "return", "length", "success_rate",
                             "demo_transitions", "relabelled", "success_at_end", "success_step"]
    steps = [int(r["env_step"]) for r in rows]
    lengths = [int(r["length"]) for r in rows]
    # env_step is the running total of episode lengths; episodes are at most 100 steps
    assert steps == [sum(lengths[: i + 1]) for i in range(len(lengths))]
    assert all(1 <= n <= 100 for n in lengths)
    for r in rows:  # sparse reward: +100 exactly on success, else 0
        assert float(r["return"]) == (100.0 if r["success"] == "1" else 0.0)
        assert (r["success"] == "1") == (int(r["length"]) < 100 or float(r["return"]) == 100.0)
    # rolling success rate recomputed independently
    succ = [int(r["success"]) for r in rows]
    for i, r in enumerate(rows):
        window = succ[max(0, i - 99): i + 1]
        assert float(r["success_rate"]) == pytest.approx(sum(window) / len(window), abs=1e-5)
    # smoke: 300 online updates after 100 random steps (warmup_scale 0.1)
    assert int(rows[-1]["update"]) <= 300 and steps[-1] >= 100
    assert (smoke_run / "checkpoint.pt").stat().st_size > 10_000
    assert (smoke_run / ".hydra" / "config.yaml").is_file()


def test_schedule_read_backwards_gives_each_episodes_update_count(smoke_run):
    """The figures' updates axis (sacr2.schedule.updates_at, from the config) against the run's own
    count of updates at each episode's end."""
    import yaml

    from sacr2.config_upgrade import flatten
    from sacr2.schedule import schedule_of, updates_at

    rows = read_rows(smoke_run / "metrics.csv")
    flat = flatten(yaml.safe_load((smoke_run / ".hydra" / "config.yaml").read_text()))
    predicted = updates_at([int(r["env_step"]) for r in rows], **schedule_of(flat))
    assert predicted.tolist() == [int(r["update"]) for r in rows]
    assert predicted[-1] > 0


def test_recording_has_curves_and_a_rollout(smoke_run):
    rrd = smoke_run / "run.rrd"
    verify = subprocess.run([RERUN, "rrd", "verify", rrd], capture_output=True, text=True)
    assert verify.returncode == 0, verify.stderr
    printed = subprocess.run([RERUN, "rrd", "print", "-v", rrd], capture_output=True, text=True).stdout
    for entity in ["/train/success_rate", "/train/return", "/loss/critic_1step", "/loss/actor", "/alpha",
                   "/q/mean", "/throughput/updates_per_s", "/rollout/camera", "/rollout/world/tcp_path",
                   "/rollout/world/target", "/rollout/joints"]:
        assert f"- {entity} -" in printed, entity
    assert "EncodedImage" in printed


@pytest.mark.parametrize("args, needle", [
    (["algo=nope"], "algo"),
    # a plain key the config lacks (Hydra's struct mode would refuse it in several lines)
    (["algo.batchsize=3"], "error: algo.batchsize is not a key of the config; the nearest valid key is algo.batch_size"),
    (["-m", "algo=sac,sacr2", "algo.nstep.m=3"], "error: algo.nstep.m is not a key of the config; "
                                                 "the nearest valid key is algo.nstep.n"),
    (["task.render_backend=cpu"], "error: task.render_backend is set by no config file here: "
                                  "add it with +task.render_backend=VALUE"),
    (["algo.batch_size=-1"], "algo.batch_size=-1"),
    (["demo.ratio=1.5"], "demo.ratio=1.5"),
    (["buffer=two", "buffer.demo_fraction=2"], "buffer.demo_fraction=2"),
    (["task.target_radius=abc"], "task.target_radius='abc'"),
    # a new user's mistakes that once gave a traceback, went unnoticed, hung or printed Hydra's whole help
    (["algo.critic_hidden=[256,-1]"], "algo.critic_hidden=[256, -1] is invalid"),
    (["device=cuda"] if not torch.cuda.is_available() else ["device=tpu"], "device="),
    (["buffer.demo_fraction=1.5"], "buffer.demo_fraction=1.5 is invalid"),
    (["demo.count=-1"], "demo.count=-1 is invalid"),
    (["algo.value_ceiling=-1"], "algo.value_ceiling=-1 is invalid"),
    (["algo.rewards.bonus=-5"], "algo.rewards.bonus=-5 is invalid"),
    (["algo.batch_size=100000000"], "algo.batch_size=100000000 is invalid"),
    (["algo.critics=2", "algo.target_subset=3"], "algo.target_subset=3 is invalid"),
    (["variant=nope"], "variant=nope is not an option of variant"),
    (["+experiment=nope"], "experiment=nope is not an option of experiment"),
    (["hydra/launcher=nope"], "hydra/launcher=nope is not an option of hydra/launcher; valid: basic,"),
])
def test_bad_config_is_one_clear_line(args, needle, tmp_path):
    proc = run_cli(*args, "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT, timeout=120)
    assert proc.returncode != 0
    assert needle in proc.stderr
    assert "Traceback" not in proc.stderr
    if args[0] != "algo=nope":  # Hydra's own few lines
        assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "run" / "metrics.csv").exists()  # stopped before any work



def test_a_config_that_leaves_a_key_out_is_one_line(tmp_path):
    """A user's own demo file without ``initial`` once ran on a silent 0, and no demo ever entered
    the buffer. Hydra's delete override composes the same config from the shipped files."""
    proc = run_cli("demo=file", "~demo.initial", "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}",
                   cwd=ROOT, timeout=120)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "demo.initial is missing: expected an integer >= 0 (every shipped config sets it" in proc.stderr
    assert not (tmp_path / "run" / "metrics.csv").exists()

# -------------------------------------------------------------------------- the README's own commands
# What each documented command gets appended, and nothing else: a budget a test can afford.
SMALL = {
    "sacr2": ["budget=smoke", "budget.updates=20", "logger.rollout_every=0"],
    "sacr2.evaluate": ["episodes=1"],  # recorded: the README opens its eval.rrd next
}


def users_day_commands() -> list[list[str]]:
    """The command lines of the README's "A user's day" block, as written (comments dropped)."""
    section = (ROOT / "README.md").read_text().split("## A user's day", 1)[1]
    block = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    return [argv for argv in (shlex.split(line, comments=True) for line in block.splitlines()) if argv]


def resolve(arg: str, cwd: Path) -> str:
    """A path with placeholders (``multirun/<date>/...``) as the one folder it names under cwd."""
    if "<" not in arg:
        return arg
    found = list(cwd.glob(re.sub(r"<[^>]+>", "*", arg)))
    assert len(found) == 1, f"{arg}: {found}"
    return str(found[0].relative_to(cwd))


def expected_jobs(args: list[str]) -> int:
    """Runs a command makes: with -m, the product of its comma-separated sweeps."""
    if "-m" not in args and "--multirun" not in args:
        return 1
    return math.prod(len(a.split("=", 1)[1].split(",")) for a in args if "=" in a and not a.startswith("-"))


def test_readme_users_day_runs_as_written(tmp_path):
    """Every command of "A user's day" in the README's own order, run in an empty folder (runs
    land where the README says, demos are planned there), with only a small budget appended."""
    commands = users_day_commands()
    assert any(argv[:3] == [".venv/bin/python", "-m", "sacr2"] and "-m" in argv[3:] for argv in commands)
    for argv in commands:
        argv = [resolve(a, tmp_path) for a in argv]
        if argv[0] == ".venv/bin/rerun":  # the viewer is a GUI: what it opens must be a valid recording
            assert len(argv) == 2, argv
            verify = subprocess.run([RERUN, "rrd", "verify", tmp_path / argv[1]], capture_output=True, text=True)
            assert verify.returncode == 0, (argv, verify.stderr)
            continue
        assert argv[:2] == [".venv/bin/python", "-m"] and argv[2] in SMALL, f"no small budget known for {argv}"
        before = set(tmp_path.glob("**/metrics.csv"))
        proc = run_cli(*argv[3:], *SMALL[argv[2]], cwd=tmp_path, module=argv[2], timeout=900)
        assert proc.returncode == 0, (argv, proc.stderr[-3000:])
        if argv[2] == "sacr2":
            made = set(tmp_path.glob("**/metrics.csv")) - before
            assert len(made) == expected_jobs(argv[3:]), (argv, sorted(made))


# ------------------------------------------------------------------ Hydra's flags among the overrides
@pytest.mark.parametrize("argv", [
    ["algo=sacr2", "task=reach", "-m", "seed=0,1,2,3"],
    ["-m", "algo=sacr2", "seed=0,1"],
    ["algo=sacr2", "seed=0,1", "--multirun"],
    ["algo=sac", "--multirun", "seed=0,1", "hydra/launcher=local", "-m"],
    ["--cfg", "job", "algo=sac", "-p", "algo", "seed=1"],
    ["algo=sac", "--cfg=job", "seed=1", "--resolve"],
    ["algo=sac", "seed=1", "--info"],
    ["algo=sac", "-cn", "config", "seed=1", "--config-dir", "/tmp/a=b"],
])
def test_hydra_flags_may_stand_anywhere_among_overrides(argv):
    """What Hydra's parser gets reads as the command line read intermixed: every flag, and every
    override in the order typed (a later one wins in Hydra); a flag's value that looks like an
    override (/tmp/a=b) stays the flag's."""
    parser = get_args_parser()
    fixed = hydra_argv(argv)
    assert parser.parse_args(fixed) == parser.parse_intermixed_args(argv)  # overrides: the typed order


# ---------------------------------------------------------------------- keys added with + or ++
@pytest.mark.parametrize("added, nearest", [
    ("+algo.batchsize=128", "algo.batch_size"),
    ("++algo.batchsize=128", "algo.batch_size"),
    ("+train.log_evry=5", "train.log_every"),
])
def test_unknown_key_added_with_plus_is_one_line_before_any_work(added, nearest, tmp_path):
    proc = run_cli(added, "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT, timeout=120)
    key = added.lstrip("+").split("=")[0]
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [f"error: {key} is not a key of the config; "
                                                f"the nearest valid key is {nearest}"]
    assert not (tmp_path / "run" / "metrics.csv").exists()


@pytest.mark.parametrize("args", [
    ["+task.render_backend=cpu"],  # read by the run, set by no config file (sacr2.config.OPTIONAL_KEYS)
    ["++algo.batch_size=32"],  # ++ on a key the files define: a plain override
    ["+hydra.job.env_set.SACR2_TEST=1"],  # Hydra's own
    ["+experiment=no_demos", "-m"],  # a config group, not a key
])
def test_keys_added_legitimately_pass(args, tmp_path):
    """Past the key check, the next check refuses seed=-1: the command got as far as values."""
    proc = run_cli(*args, "seed=-1", "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}",
                   f"hydra.sweep.dir={tmp_path / 'sweep'}", cwd=tmp_path, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1] == "error: seed=-1 is invalid: expected an integer >= 0"


def test_a_users_own_group_file_outside_conf_is_an_option(tmp_path):
    """A group file in a user's own folder, found through Hydra's search path (hydra.searchpath or
    -cd), was refused as "not an option": the check listed conf/ only. So were Hydra's own
    launchers (hydra/launcher=basic). The key check composes with the user's file too, -cd's
    included (Hydra searches that folder after conf/, so conf/config.yaml is still the config)."""
    folder = tmp_path / "my_conf"
    (folder / "demo").mkdir(parents=True)
    (folder / "demo" / "mine.yaml").write_text(
        (ROOT / "conf" / "demo" / "planner.yaml").read_text().replace("count: 1000", "count: 37"))
    searchpath = f"hydra.searchpath=[file://{folder}]"
    for how in ([searchpath], ["-cd", str(folder)]):
        proc = run_cli(*how, "demo=mine", "demo.ratio=0.2", "--cfg", "job", cwd=tmp_path, timeout=120)
        assert proc.returncode == 0, proc.stderr
        demo = proc.stdout[proc.stdout.index("\ndemo:"):]
        assert "  count: 37" in demo and "  ratio: 0.2" in demo   # the user's file, then the override

    proc = run_cli(searchpath, "demo=nope", "--cfg", "job", cwd=tmp_path, timeout=120)
    assert proc.returncode == 2 and proc.stderr.strip().splitlines() == [
        f"error: demo=nope is not an option of demo; valid: file, mine, none, planner, planner_fast "
        f"(conf/demo/, {folder}/demo/)"], proc.stderr
    for how in ([searchpath], ["-cd", str(folder)]):
        proc = run_cli(*how, "demo=mine", "demo.cont=3", "--cfg", "job", cwd=tmp_path, timeout=120)
        assert proc.returncode == 2 and proc.stderr.strip().splitlines() == [
            "error: demo.cont is not a key of the config; the nearest valid key is demo.count"], proc.stderr

    proc = run_cli("hydra/launcher=basic", "--cfg", "hydra", cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "basic_launcher.BasicLauncher" in proc.stdout


def test_added_keys_are_checked_against_the_schema_and_optional_keys():
    schema = ["algo", "algo.batch_size", "algo.nstep", "algo.nstep.n"]
    check_added_keys(["algo.batch_size", "task.render_backend"], schema)
    with pytest.raises(ConfigError, match=r"^algo\.nstep\.m is not a key of the config; "
                                          r"the nearest valid key is algo\.nstep\.n$"):
        check_added_keys(["algo.nstep.m"], schema)
    with pytest.raises(ConfigError, match=r"^zzz is not a key of the config$"):
        check_added_keys(["zzz"], schema)


def test_plain_keys_are_checked_against_the_composed_config():
    """A plain override sets a key the composed config has, optional ones included where a file
    sets them (the pick's task.reward_mode); elsewhere an optional key needs its +."""
    check_plain_keys(["algo.batch_size", "task.reward_mode"], ["algo.batch_size", "task.reward_mode"])
    with pytest.raises(ConfigError, match=r"^task\.reward_mode is set by no config file here: "
                                          r"add it with \+task\.reward_mode=VALUE$"):
        check_plain_keys(["task.reward_mode"], ["algo.batch_size"])
    with pytest.raises(ConfigError, match=r"^algo\.batchsize is not a key of the config; "
                                          r"the nearest valid key is algo\.batch_size$"):
        check_plain_keys(["algo.batchsize"], ["algo.batch_size"])
