"""The learners table (sacr2.figures.learners), the updates axis and the runs' wall time, on run
folders whose every number is worked out by hand below (a rolling window of 4 episodes)."""
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rliable", reason="needs the figures extra")

from sacr2.figures import wall_time  # noqa: E402
from sacr2.figures.archive import archive_runs  # noqa: E402
from sacr2.figures.curves import variant_curve, variant_updates_curve  # noqa: E402
from sacr2.figures.learners import learners_table, success_at  # noqa: E402
from sacr2.figures.runs import group_runs, load_run, load_runs  # noqa: E402

from test_figures import write_run  # noqa: E402

# Episodes of 100 env steps. Reference X (SAC+Demo*, smoke budget): AUCs to 800 of 0.25 and 0.0625;
# learner Y (SAC, smoke budget): 0.9375 and 0.677083 (trapezoids of the rolling rate, by hand).
X = {0: [0, 0, 0, 0, 1, 1, 1, 1], 1: [0, 0, 0, 0, 0, 0, 1, 1]}
Y = {0: [1, 1, 1, 1, 1, 1, 1, 1], 1: [0, 1, 1, 1, 1, 1, 1, 1]}
LOG = """[2026-01-01 10:00:00,000][sacr2][INFO] - update: compiled (algo.compile=true)
[2026-01-01 10:01:00,000][sacr2.progress][INFO] - updates 10/300
[2026-01-01 10:02:00,000][sacr2.progress][INFO] - updates 20/300
[2026-01-01 11:25:20,000][sacr2][INFO] - update: compiled (algo.compile=true)
[2026-01-01 11:25:50,000][sacr2][INFO] - done: 300 updates
"""
LOG_SECONDS = 60 + 60 + 180 + 30   # the 83 min 20 s gap (the process gone) counts as 3 x 60 s


@pytest.fixture()
def learners(tmp_path):
    for name, overrides, runs in (("x", ["algo=sac_demo_star", "budget=smoke"], X), ("y", ["algo=sac", "budget=smoke"], Y)):
        for seed, success in runs.items():
            write_run(tmp_path / f"{name}_s{seed}", [*overrides, f"seed={seed}"], success)
    (tmp_path / "y_s0" / "train.log").write_text(LOG)
    variants = {v.algo: v for v in group_runs(load_runs([tmp_path], warn=lambda *_: None))}
    return tmp_path, [("SAC+Demo*", variants["sac_demo_star"]), ("SAC", variants["sac"])]


def test_learners_table_by_hand(learners):
    _, members = learners
    t = learners_table(members, "SAC+Demo*", window=4, threshold=0.9, reps=500).set_index("learner")
    assert t["horizon"].tolist() == [800.0, 800.0]
    x, y = t.loc["SAC+Demo*"], t.loc["SAC"]
    # full windows at 90%: X seed 0 at its 8th episode, seed 1 never; Y at the 4th and the 5th
    assert (x["n_solved"], x["steps_to_90_mean"]) == (1, 800.0)
    assert (y["n_solved"], y["steps_to_90_mean"]) == (2, 450.0)
    assert x["success_at_h_mean"] == pytest.approx(0.75) and y["success_at_h_mean"] == pytest.approx(1.0)
    # IQM of two values is their mean
    assert x["auc_iqm"] == pytest.approx((0.25 + 0.0625) / 2)
    assert y["auc_iqm"] == pytest.approx((0.9375 + 541.6667 / 800) / 2, abs=1e-6)
    # every Y seed beats every X seed, so Y is better with probability 1, in every resample too
    assert (y["p_better"], y["p_better_ci_low"], y["p_better_ci_high"]) == (1.0, 1.0, 1.0)
    assert math.isnan(x["p_better"])
    # the smoke schedule: 100 random steps; X pre-trains 300 updates; both 1 update per 2 env steps,
    # capped at the budget's 300: by 800 env steps 300 + min((800 - 1 - 100) // 2, 300)
    assert (x["updates_by_h"], y["updates_by_h"]) == (600, 300)
    # wall time: only Y seed 0 has a log
    assert (y["wall_n"], x["wall_n"]) == (1, 0)
    assert y["wall_by_cpu"] == f"{LOG_SECONDS / 3600:.2f} on a CPU not recorded" and x["wall_by_cpu"] is None


def test_wall_times_are_told_per_cpu_never_averaged_across(learners):
    import yaml

    tmp, _ = learners
    zen1 = {"model": "AMD EPYC", "family": 23, "model_number": 1, "isa": "AVX2", "flags": []}
    zen4 = {**zen1, "family": 25, "model_number": 17}
    xeon = {"model": "Intel Xeon", "family": 6, "model_number": 85, "isa": "AVX512", "flags": []}
    cpus = {"y_s0": [zen1], "y_s1": [zen4, zen4], "x_s0": [zen4], "x_s1": [zen4, xeon]}  # x_s1 resumed on a Xeon
    seconds = {"y_s0": 7200, "y_s1": 1800, "x_s0": 3600, "x_s1": 5400}
    for run, entries in cpus.items():
        (tmp / run / "provenance.yaml").write_text(yaml.safe_dump([{"cpu": c} for c in entries]))
        (tmp / run / wall_time.RECORD).write_text(wall_time.record_text(seconds[run]))
    variants = {v.algo: v for v in group_runs(load_runs([tmp], warn=lambda *_: None))}
    t = learners_table([("X", variants["sac_demo_star"]), ("Y", variants["sac"])], "X", window=4, reps=50)
    y, x = t.set_index("learner").loc["Y"], t.set_index("learner").loc["X"]
    assert y["wall_by_cpu"] == "2.00 on AMD EPYC Zen 1; 0.50 on AMD EPYC Zen 4"
    assert x["wall_by_cpu"] == "1.00 on AMD EPYC Zen 4; 1.50 on AMD EPYC Zen 4 then Intel Xeon family 6 model 85"
    assert (x["wall_n"], y["wall_n"]) == (2, 2)
    # to 90%: Y's seeds reach it at 400 and 500 env steps, after (400 - 1 - 100) // 2 = 149 and 199
    # of the 300 updates their runs make (capped by the budget); X's solved seed 0 at its end
    assert y["wall_to_90_by_cpu"] == f"{2 * 149 / 300:.2f} on AMD EPYC Zen 1; {0.5 * 199 / 300:.2f} on AMD EPYC Zen 4"
    assert x["wall_to_90_by_cpu"] == "1.00 on AMD EPYC Zen 4"


def test_reference_must_be_a_member(learners):
    with pytest.raises(ValueError, match="reference 'RLPD' is not one of the members"):
        learners_table(learners[1], "RLPD", window=4)


def test_success_at_reads_the_drawn_curve(learners):
    tmp, _ = learners
    run = load_run(tmp / "x_s0")
    # rolling rates 0.25 at 500 and 0.5 at 600, joined linearly
    assert success_at(run, 550, window=4) == pytest.approx(0.375)


def test_updates_curve_is_the_env_step_curve_through_the_schedule(learners):
    _, members = learners
    v = members[0][1]
    c, u = variant_curve(v, 4, 9), variant_updates_curve(v, 4, 9)
    assert np.array_equal(c.mean, u.mean)
    # grid 0, 100, ..., 800: nothing until the 100 random steps end, then 300 pre-training updates
    # and one update per 2 env steps, the online part capped at 300
    assert u.grid.tolist() == [0, 0, 349, 399, 449, 499, 549, 599, 600]


def test_log_seconds_cuts_gaps_of_a_stopped_process(tmp_path):
    (tmp_path / "train.log").write_text(LOG)
    assert wall_time.log_seconds(tmp_path / "train.log") == LOG_SECONDS
    # with progress lines every 10 min, the long gap counts 30 min
    assert wall_time.log_seconds(tmp_path / "train.log", period_s=600) == 60 + 60 + 1800 + 30
    (tmp_path / "train.log").write_text("no stamps here\n")
    assert wall_time.log_seconds(tmp_path / "train.log") is None


def test_a_record_keeps_the_wall_time_of_its_run(learners, tmp_path):
    tmp, _ = learners
    first = archive_runs([load_run(tmp / "y_s0")], tmp_path / "records")[0]
    assert not (first / "train.log").exists()
    assert load_run(first).wall_s == LOG_SECONDS
    again = archive_runs([load_run(first)], tmp_path / "again")[0]
    assert (again / wall_time.RECORD).read_bytes() == (first / wall_time.RECORD).read_bytes()
    # a run with no log gets no wall time, and its record none either
    none = archive_runs([load_run(tmp / "x_s0")], tmp_path / "records")[0]
    assert load_run(none).wall_s is None and not (none / wall_time.RECORD).exists()
