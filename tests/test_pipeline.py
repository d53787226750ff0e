"""The DVC pipeline, demos -> training sweep -> figures, at budget=smoke in a fresh clone.

The clone is of this checkout's committed HEAD (uncommitted changes are not in it, as in CI's clean
clone), with no set-up of its own but the user's .venv (make setup): a symlink to the venv that runs
the tests. dvc runs as .venv/bin/dvc from inside it, as the README types it."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir

from sacr2.demos.generate import default_demo_path
from sacr2.figures.__main__ import parse_args as figures_args

ROOT = Path(__file__).resolve().parents[1]
VENV = Path(sys.executable).parents[1]  # the venv running the tests: ROOT/.venv after make setup
DVC = Path(".venv/bin/dvc")             # run from the clone
PARAMS = yaml.safe_load((ROOT / "params.yaml").read_text())


@pytest.mark.parametrize("task", sorted(PARAMS["tasks"]))
def test_each_tasks_demo_stage_writes_the_file_its_training_runs_look_for(task):
    """dvc.yaml's demos@<task> out and train@<experiment> dep are params.yaml's stem; a training run
    with demo=planner reads default_demo_path, so the two must agree or dvc plans a file nobody reads."""
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("config", overrides=[f"task={task}", "algo=sac_demo", "demo=planner",
                                           f"demo.count={PARAMS['demo_count']}"])
    assert default_demo_path(cfg.demo, cfg.task).name == f"{PARAMS['tasks'][task]}_n{PARAMS['demo_count']}_s0.h5"


def test_every_experiment_trains_on_a_task_the_pipeline_plans_demos_for():
    assert set(PARAMS["experiments"].values()) <= set(PARAMS["tasks"].values())
    assert all((ROOT / "conf" / "experiment" / f"{e}.yaml").is_file() for e in PARAMS["experiments"])


@pytest.mark.parametrize("figure", sorted(PARAMS["figures"]))
def test_each_figure_stage_writes_the_files_it_declares_from_the_pipelines_runs(figure):
    """figures@<figure>'s outs are docs/results/<figure>.*: sacr2.figures must write that stem
    (--figure <figure> or --name <figure>) from runs the pipeline's train stages make."""
    args = figures_args(PARAMS["figures"][figure].split())
    assert (args.figure == [figure]) if args.paper else (args.name == figure)
    for path in args.runs:
        assert path == "multirun" or path.removeprefix("multirun/") in PARAMS["experiments"]


needs_dvc = pytest.mark.skipif(not (VENV / "bin" / "dvc").exists(),
                               reason="dvc is not installed (pip install -e '.[pipeline]')")


@pytest.fixture
def clone(tmp_path):
    """A fresh `git clone` of the repository with the user's .venv beside its code."""
    path = tmp_path / "sacr2"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(path)], check=True)
    (path / ".venv").symlink_to(VENV, target_is_directory=True)
    return path


def dvc(clone, *args, timeout=300):
    return subprocess.run([DVC, *args], cwd=clone, capture_output=True, text=True, timeout=timeout)


def untracked_or_modified(clone):
    out = subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True, check=True)
    return sorted(line[3:] for line in out.stdout.splitlines())


@needs_dvc
def test_a_fresh_clone_is_a_dvc_project_whose_demo_stage_runs(clone):
    """README: `dvc repro` in a fresh clone. The clone is a DVC project with git as its SCM (no
    dvc init), lists every stage and runs one demos stage with the clone's code; what it writes is
    ignored by git but the lock file."""
    assert (clone / ".dvc" / "config").is_file() and "analytics = false" in (clone / ".dvc" / "config").read_text()
    assert not (clone / "outputs").exists()  # generated only: nothing under it is tracked (docs/outputs.md)
    listed = dvc(clone, "stage", "list")
    assert listed.returncode == 0, listed.stdout + listed.stderr
    stages = [line.split()[0] for line in listed.stdout.splitlines() if line.strip()]
    assert stages == ([f"demos@{t}" for t in PARAMS["tasks"]] + [f"train@{e}" for e in PARAMS["experiments"]]
                      + [f"figures@{f}" for f in PARAMS["figures"]])
    # `dvc repro --dry` stops at the first stage whose dep an upstream stage has yet to write
    # (treeverse/dvc#9021), so in a fresh clone it dries the stages that start the pipeline
    dry = dvc(clone, "repro", "--dry", *(f"demos@{t}" for t in PARAMS["tasks"]))
    assert dry.returncode == 0, dry.stdout + dry.stderr
    for t in PARAMS["tasks"]:
        assert f"Running stage 'demos@{t}'" in dry.stdout
        assert f".venv/bin/python -m sacr2.demos task={t} demo=planner demo.count={PARAMS['demo_count']}" in dry.stdout
    assert not (clone / "outputs" / "demos").exists() and not (clone / "dvc.lock").exists()
    # the stage runs the clone's package, not the one the venv was installed from
    where = subprocess.run([".venv/bin/python", "-c", "import sacr2; print(sacr2.__file__)"], cwd=clone,
                           capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).parent == clone / "sacr2"

    params = clone / "params.yaml"
    params.write_text(params.read_text().replace(f"demo_count: {PARAMS['demo_count']} ", "demo_count: 10 ", 1))
    ran = dvc(clone, "repro", "demos@reach")
    assert ran.returncode == 0, (ran.stdout + ran.stderr)[-4000:]
    stem = f"{PARAMS['tasks']['reach']}_n10_s0"
    assert all((clone / "outputs" / "demos" / f"{stem}.{ext}").is_file() for ext in ("h5", "json"))
    assert untracked_or_modified(clone) == ["dvc.lock", "params.yaml"]
    # its out is the dep train@no_demos reads: the dry run now reaches the training sweep
    dry = dvc(clone, "repro", "--dry", "train@no_demos")
    assert dry.returncode == 0, dry.stdout + dry.stderr
    assert "'demos@reach' didn't change" in dry.stdout and "Running stage 'train@no_demos'" in dry.stdout


@needs_dvc
def test_dvc_repro_at_smoke_budget(clone):
    reach = PARAMS["tasks"]["reach"]
    (clone / "params.yaml").write_text(yaml.safe_dump({
        "seeds": "0,1", "demo_count": 30, "launcher": "local",
        "train_args": "budget=smoke logger.rollout_every=0 budget.updates=60 demo.count=30",
        "tasks": {"reach": reach}, "experiments": {"no_demos": reach, "sota": reach},
        "figures": {f: PARAMS["figures"][f] for f in ("no_demos", "sota")}}))
    proc = dvc(clone, "repro", timeout=900)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    demos = list((clone / "outputs" / "demos").glob("*_n30_s0.h5"))
    assert len(demos) == 1
    for exp, variants in [("no_demos", ["sac", "sacr2_no_demo"]), ("sota", ["sac_demo_star", "sacr2_star_b5"])]:
        for v in variants:
            for seed in (0, 1):
                assert (clone / "multirun" / exp / f"{v}_s{seed}" / "metrics.csv").is_file()
        png = clone / "docs" / "results" / f"{exp}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # no_demos is one panel of its variants, fig. 3 the paper's panel with its members' names
    assert "sacr2" in (clone / "docs" / "results" / "no_demos_summary.md").read_text()
    sota = (clone / "docs" / "results" / "sota_summary.md").read_text()
    assert "SAC+Demo* vs SACR2* (paper fig. 3)" in sota and "| SACR2*, b = 5 |" in sota
    # the runs and demos stay out of git; the redrawn figures replace the committed ones
    changed = untracked_or_modified(clone)
    assert "dvc.lock" in changed and not any(p.startswith(("outputs/", "multirun/", ".dvc/")) for p in changed)
    # nothing changed: a second repro runs no stage
    again = dvc(clone, "repro")
    assert again.returncode == 0 and "didn't change" in again.stdout + again.stderr
