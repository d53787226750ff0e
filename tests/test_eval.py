"""Evaluation during training (eval.every, eval.episodes; sacr2.evaluation) through the real CLI:
training's numbers do not move, each evaluation is a row of eval.csv and scalars in run.rrd (read
back with Rerun's reader), and ManiSkill's setting (task.end_on_success=false) writes episodes that
run to their limit. Bad input stops in one line naming the key."""
import csv
import math

import pytest

from sacr2.figures.runs import load_run
from sacr2.figures.scalars import read_scalars
from sacr2.log.metrics import COLUMNS
from test_cli import ROOT, read_rows, run_cli

SMOKE = ("budget=smoke", "logger.rollout_every=0")
EVERY, EPISODES = 150, 2


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("eval")
    made = {}
    for name, extra in {"off": [], "on": [f"eval.every={EVERY}", f"eval.episodes={EPISODES}"],
                        "maniskill": ["task.end_on_success=false", f"eval.every={EVERY}", f"eval.episodes={EPISODES}"]}.items():
        proc = run_cli(*SMOKE, *extra, f"hydra.run.dir={out / name}", cwd=ROOT)
        assert proc.returncode == 0, proc.stderr[-3000:]
        made[name] = out / name
    return made


def test_training_is_byte_identical_with_evaluation_on_and_off(runs):
    assert (runs["on"] / "metrics.csv").read_bytes() == (runs["off"] / "metrics.csv").read_bytes()
    assert not (runs["off"] / "eval.csv").exists()


def test_each_evaluation_is_a_row_and_a_scalar(runs):
    rows = read_rows(runs["on"] / "eval.csv")
    assert list(rows[0]) == ["env_step", "update", "episodes", "success_once", "success_at_end", "return", "length"]
    steps = [int(r["env_step"]) for r in rows]
    final = int(read_rows(runs["on"] / "metrics.csv")[-1]["env_step"])
    # one at the first step past each multiple of eval.every, and one of the final policy
    assert [s // EVERY for s in steps[:-1]] == list(range(1, len(steps)))
    assert steps[-1] >= final and len(steps) >= 3
    for r in rows:
        assert int(r["episodes"]) == EPISODES
        assert float(r["success_once"]) == float(r["success_at_end"])  # the paper's setting: a success ends it
        assert 1 <= float(r["length"]) <= 100
        assert float(r["return"]) == pytest.approx(100.0 * float(r["success_once"]))
    scalars = read_scalars(runs["on"] / "run.rrd", ["eval/success_once", "eval/length"])
    recorded = scalars["eval/length"]
    assert len(recorded) == len(rows)
    assert recorded.iloc[:, -1].tolist() == pytest.approx([float(r["length"]) for r in rows])
    log = (runs["on"] / "train.log").read_text()
    assert log.count("evaluation at ") == len(rows)


def test_maniskill_setting_runs_every_episode_to_its_limit(runs):
    rows = read_rows(runs["maniskill"] / "metrics.csv")
    assert list(rows[0]) == COLUMNS
    for r in rows:
        assert int(r["length"]) == 100  # the reach's limit: success ends nothing
        success, step = int(r["success"]), r["success_step"]
        assert (step != "") == bool(success)
        if success:
            assert 1 <= int(step) <= 100 and float(r["return"]) >= 100.0
        else:
            assert float(r["return"]) == 0.0 and r["success_at_end"] == "0"
    ev = read_rows(runs["maniskill"] / "eval.csv")
    assert all(float(r["length"]) == 100.0 for r in ev)
    assert all(float(r["success_at_end"]) <= float(r["success_once"]) for r in ev)
    run = load_run(runs["maniskill"])  # the figures read the evaluations beside the episodes
    assert run.evaluations is not None and len(run.evaluations) == len(ev)


def test_a_default_run_records_success_at_end_and_success_step(runs):
    for r in read_rows(runs["off"] / "metrics.csv"):
        assert r["success_at_end"] == r["success"]
        assert r["success_step"] == (r["length"] if r["success"] == "1" else "")


@pytest.mark.parametrize("args, needle", [
    (["eval.every=100", "eval.episodes=0"], "eval.episodes=0 is invalid with eval.every=100"),
    (["eval.every=-5"], "eval.every=-5 is invalid"),
    (["task.num_envs=100000"], "task.num_envs=100000 is invalid here"),
    (["demo.hold=true"], "demo.hold=true is invalid with task.end_on_success=true"),
])
def test_bad_evaluation_env_count_or_held_demos_is_one_line(args, needle, tmp_path):
    proc = run_cli(*args, "budget=smoke", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT, timeout=120)
    assert proc.returncode == 2 and needle in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
    assert not (tmp_path / "run" / "metrics.csv").exists()  # stopped before any work


def test_maniskill_setting_on_a_task_without_success_is_one_line(tmp_path):
    """ManiSkill's Empty-v1 reports no success (its evaluate() is empty)."""
    proc = run_cli("task=pick", "task.id=Empty-v1", "task.reward_mode=none", "demo=none", "algo=sac",
                   "budget=smoke", "task.end_on_success=false", f"hydra.run.dir={tmp_path / 'run'}", cwd=ROOT,
                   timeout=180)
    assert proc.returncode == 2, proc.stderr[-2000:]
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("error: task.end_on_success=false") and "reports none" in last
    assert "Traceback" not in proc.stderr
    with open(tmp_path / "run" / "metrics.csv") as f:  # what was written stays readable
        assert next(csv.reader(f)) == COLUMNS


# -- the figures' eval columns and curves, on hand-made records -----------------------------------
def _with_evals(folder, rows):
    with open(folder / "eval.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["env_step", "update", "episodes", "success_once", "success_at_end", "return", "length"])
        for step, once in rows:
            w.writerow([step, step // 2, 50, once, once, once, 50])
    return folder


def test_learners_table_and_eval_curve_read_the_evaluations(tmp_path):
    from sacr2.figures.curves import variant_eval_curve
    from sacr2.figures.learners import learners_table
    from sacr2.figures.runs import group_runs, load_runs
    from test_figures import write_run

    ev = {0: [(10000, 0.2), (20000, 0.92), (30000, 0.96)], 1: [(10000, 0.5), (20000, 0.8), (30000, 0.9)]}
    for seed, rows in ev.items():
        _with_evals(write_run(tmp_path / "a" / f"s{seed}", ["algo=sac", f"seed={seed}"], [0] * 200 + [1] * 200), rows)
    write_run(tmp_path / "b" / "s0", ["algo=sacr2", "seed=0"], [1] * 400)  # no evaluations
    (a,) = group_runs(load_runs([tmp_path / "a"]))
    (b,) = group_runs(load_runs([tmp_path / "b"]))
    table = learners_table([("a", a), ("b", b)], reference="b", reps=200).set_index("learner")
    # first evaluation at >= 0.9: 20000 (seed 0), 30000 (seed 1); the last ones: 0.96 and 0.9
    assert table.loc["a", "eval_steps_to_90_mean"] == pytest.approx(25000.0)
    assert table.loc["a", "eval_steps_to_90_se"] == pytest.approx(5000.0)
    assert table.loc["a", "eval_final_mean"] == pytest.approx(0.93)
    assert table.loc["b", "eval_n"] == 0 and math.isnan(table.loc["b", "eval_final_mean"])
    # sac's schedule: 1000 random steps, then an update every 2 env steps
    steps = table.loc["a", "steps_to_90_mean"]
    assert table.loc["a", "updates_to_90_mean"] == pytest.approx((steps - 1000) / 2, abs=1)

    curve = variant_eval_curve(a, points=7)  # grid 0, 5000, ..., 30000
    assert curve.grid.tolist() == [0, 5000, 10000, 15000, 20000, 25000, 30000]
    # each evaluation's rate holds until the next; the mean over the two seeds
    assert curve.mean.tolist() == pytest.approx([0, 0, 0.35, 0.35, 0.86, 0.86, 0.93])


def test_maniskill_figure_sets_each_setting_apart_and_draws_the_evaluations(tmp_path):
    """--figure pick_rlpd_ms: each of its learners is one switch from the reference (the wall-time
    config in ManiSkill's setting), the paper's-setting runs never pass for ManiSkill's, the held
    demos never for the planned ones, and the eval panel's curve is the runs' own eval.csv."""
    from sacr2.figures import paper
    from sacr2.figures.runs import group_runs, load_runs
    from test_figures import write_run

    ms = ["+experiment=pick_rlpd_ms"]
    runs = {"ms": ms + ["variant=rlpd_walltime"], "ms_cold": ms + ["variant=rlpd_walltime_low_alpha"],
            "ms_10q": ms + ["variant=rlpd_walltime_ms"],
            "ms_hold": ["+experiment=pick_rlpd_ms_hold", "variant=rlpd_walltime_low_alpha"],
            "paper": ["variant=rlpd_walltime", "task=pick"],
            "paper_cold": ["variant=rlpd_walltime_low_alpha", "task=pick"],
            # one switch away from a member: the lead, and the floor, in ManiSkill's setting
            "ms_lead": ms + ["variant=rlpd_low_alpha_utd1_pretrain"], "ms_floor": ms + ["variant=rlpd_walltime_floor"]}
    evals = [(10000, 0.4), (20000, 0.9)]
    for name, ov in runs.items():
        folder = write_run(tmp_path / name, ov + ["seed=0"], [0] * 100 + [1] * 300, length=50)
        if name.startswith("ms"):
            _with_evals(folder, evals)
    variants = group_runs(load_runs([tmp_path]))
    train, evaluation = paper.FIGURES["pick_rlpd_ms"].panels
    assert [v.runs[0].path.name for _, v in paper.select(variants, train)] == [
        "ms", "ms_cold", "ms_10q", "ms_hold", "paper", "paper_cold"]
    assert evaluation.kind == "eval"
    assert [v.runs[0].path.name for _, v in paper.select(variants, evaluation)] == ["ms", "ms_cold", "ms_10q", "ms_hold"]

    res = paper.make_figure(variants, "pick_rlpd_ms", tmp_path / "out", reps=50, note=lambda m: None)
    assert res.files["png"].read_bytes()[:4] == b"\x89PNG"
    # the learners table's eval columns: every ManiSkill-setting run at 90% by its 20k evaluation
    table = res.markdown.split("### Training success, the grasp")[1]
    row = next(line for line in table.splitlines() if line.startswith("| RLPD (wall-time), ManiSkill's setting |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[-2:] == ["20,000 (1/1)", "0.90"]
