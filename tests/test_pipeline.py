"""The DVC pipeline, demos -> training sweep -> figures, at budget=smoke in a temporary copy."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hydra import compose, initialize_config_dir

from sacr2.demos.generate import default_demo_path
from sacr2.figures.__main__ import parse_args as figures_args

ROOT = Path(__file__).resolve().parents[1]
DVC = Path(sys.executable).with_name("dvc")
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


@pytest.mark.skipif(not DVC.exists(), reason="dvc is not installed (pip install -e '.[pipeline]')")
def test_dvc_repro_at_smoke_budget(tmp_path):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    for f in files:
        if (ROOT / f).is_file() and not f.startswith(("outputs/", "multirun/")):
            (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / f, tmp_path / f)
    reach = PARAMS["tasks"]["reach"]
    (tmp_path / "params.yaml").write_text(yaml.safe_dump({
        "seeds": "0,1", "demo_count": 30, "launcher": "local",
        "train_args": "budget=smoke logger.rollout_every=0 budget.updates=60 demo.count=30",
        "tasks": {"reach": reach}, "experiments": {"no_demos": reach, "sota": reach},
        "figures": {f: PARAMS["figures"][f] for f in ("no_demos", "sota")}}))
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}", "PYTHONPATH": str(tmp_path)}
    subprocess.run([DVC, "init", "--no-scm", "-q"], cwd=tmp_path, env=env, check=True)
    proc = subprocess.run([DVC, "repro"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    demos = list((tmp_path / "outputs" / "demos").glob("*_n30_s0.h5"))
    assert len(demos) == 1
    for exp, variants in [("no_demos", ["sac", "sacr2_no_demo"]), ("sota", ["sac_demo_star", "sacr2_star_b5"])]:
        for v in variants:
            for seed in (0, 1):
                assert (tmp_path / "multirun" / exp / f"{v}_s{seed}" / "metrics.csv").is_file()
        png = tmp_path / "docs" / "results" / f"{exp}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # no_demos is one panel of its variants, fig. 3 the paper's panel with its members' names
    assert "sacr2" in (tmp_path / "docs" / "results" / "no_demos_summary.md").read_text()
    sota = (tmp_path / "docs" / "results" / "sota_summary.md").read_text()
    assert "SAC+Demo* vs SACR2* (paper fig. 3)" in sota and "| SACR2*, b = 5 |" in sota
    # nothing changed: a second repro runs no stage
    again = subprocess.run([DVC, "repro"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and "didn't change" in again.stdout + again.stderr
