"""Success length (sacr2.figures.lengths) on run folders whose episode lengths are set by hand."""
import csv
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("pandas", reason="needs the figures extra")

from sacr2.figures import lengths as L  # noqa: E402
from sacr2.figures.runs import group_runs, load_runs  # noqa: E402
from sacr2.figures.summary import summary_markdown, summary_table  # noqa: E402

# (success, length) per episode; env_step is the running sum of the lengths.
SEED0 = [(0, 100), (1, 20), (1, 10), (0, 100), (1, 30), (1, 8), (1, 12)]   # ends at env step 280
SEED1 = [(1, 40), (0, 100), (0, 100), (1, 9), (1, 11)]                     # ends at env step 260


def write(folder: Path, seed: int, episodes) -> None:
    (folder / ".hydra").mkdir(parents=True)
    (folder / ".hydra" / "config.yaml").write_text(yaml.safe_dump({"seed": seed, "algo": {"name": "sacr2"}}))
    with open(folder / "metrics.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "env_step", "success", "length"])
        step = 0
        for i, (s, n) in enumerate(episodes):
            step += n
            w.writerow([i + 1, step, s, n])


@pytest.fixture()
def variant(tmp_path):
    write(tmp_path / "s0", 0, SEED0)
    write(tmp_path / "s1", 1, SEED1)
    (v,) = group_runs(load_runs([tmp_path]))
    return v


def test_final_success_length_is_the_median_of_the_last_windows_successes(variant):
    r0, r1 = sorted(variant.runs, key=lambda r: r.seed)
    assert L.final_success_length(r0, window=4) == 12.0   # last 4: (0,100) (1,30) (1,8) (1,12) -> median of 30, 8, 12
    assert L.final_success_length(r1, window=3) == 10.0   # (0,100) (1,9) (1,11)


def test_final_success_length_is_nan_without_a_success_in_the_window(tmp_path):
    write(tmp_path / "s0", 0, [(1, 5), (0, 100), (0, 100)])
    (run,) = load_runs([tmp_path])
    assert np.isnan(L.final_success_length(run, window=2)) and L.final_success_length(run, window=3) == 5.0


def test_success_length_curve_bins_successes_by_the_env_step_their_episode_ended(variant):
    r0, r1 = sorted(variant.runs, key=lambda r: r.seed)
    edges = np.array([0.0, 150.0, 300.0])
    # seed 0 ends its episodes at 100, 120, 130, 230, 260, 268, 280: successes 120/20, 130/10 | 260/30, 268/8, 280/12
    assert np.allclose(L.success_length_curve(r0, edges), [15.0, 12.0])
    # seed 1 at 40, 140, 240, 249, 260: successes 40/40 | 249/9, 260/11
    assert np.allclose(L.success_length_curve(r1, edges), [40.0, 10.0])
    assert np.isnan(L.success_length_curve(r0, np.array([0.0, 50.0, 100.0]))).all()  # no success before 120


def test_variant_curve_averages_the_seeds_that_succeeded_in_each_window(variant):
    c = L.variant_length_curve(variant, bin_steps=130)   # windows [0,130) and [130,260): the shorter seed ends at 260
    assert np.allclose(c.grid, [65.0, 195.0])
    # [0,130): seed 0 has 120/20 -> 20 (130 is the next window's); seed 1 has 40/40 -> 40. Mean 30, s.e. 10.
    # [130,260): seed 0 has 130/10, 230 failed -> 10; seed 1 has 249/9 -> 9. Mean 9.5, s.e. 0.5.
    assert np.allclose(c.mean, [30.0, 9.5]) and np.allclose(c.se, [10.0, 0.5])
    one = L.variant_length_curve(type(variant)(variant.key, variant.runs[:1]), bin_steps=100)
    assert np.isnan(one.se).all()   # one seed: no s.e.


def test_summary_reports_the_final_success_length(variant):
    t = summary_table([variant], window=4).iloc[0]
    # seed 0: 12 (above); seed 1's last 4: (0,100) (0,100) (1,9) (1,11) -> 10. Mean 11, s.e. 1.
    assert t.final_success_length_mean == pytest.approx(11.0) and t.final_success_length_se == pytest.approx(1.0)
    assert "| 11.0 ± 1.0 |" in summary_markdown(summary_table([variant], window=4), window=4)


def test_summary_leaves_a_seed_without_a_final_success_out_of_the_success_length(tmp_path):
    write(tmp_path / "s0", 0, SEED0)
    write(tmp_path / "s1", 1, SEED1)
    write(tmp_path / "s2", 2, [(1, 7), (0, 100), (0, 100), (0, 100), (0, 100)])   # none in its last 4
    (v,) = group_runs(load_runs([tmp_path]))
    t = summary_table([v], window=4)
    # seeds 0 and 1 as above (12 and 10); seed 2 has no length, so not 0 or a NaN mean: 11 ± 1 over 2 of 3.
    assert t.iloc[0].final_success_length_mean == pytest.approx(11.0) and t.iloc[0].final_success_length_n == 2
    assert "| 11.0 ± 1.0 (2/3) |" in summary_markdown(t, window=4)


def test_a_record_older_than_a_config_key_reads_as_its_old_default(tmp_path):
    """Records of the default planner from before goal_depth / goal_samples existed are one variant
    with the runs made since, which carry the defaults (null, 1) explicitly."""
    for seed, planner in ((0, {"v_max": 0.6}), (1, {"v_max": 0.6, "goal_depth": None, "goal_samples": 1})):
        folder = tmp_path / f"s{seed}"
        write(folder, seed, SEED0)
        cfg = {"seed": seed, "algo": {"name": "sacr2"}, "demo": {"planner": planner}}
        (folder / ".hydra" / "config.yaml").write_text(yaml.safe_dump(cfg))
    (v,) = group_runs(load_runs([tmp_path]))
    assert sorted(v.seeds) == [0, 1]
    write(tmp_path / "fast", 2, SEED0)
    cfg = {"seed": 2, "algo": {"name": "sacr2"}, "demo": {"planner": {"v_max": 0.6, "goal_depth": 0.03}}}
    (tmp_path / "fast" / ".hydra" / "config.yaml").write_text(yaml.safe_dump(cfg))
    assert len(group_runs(load_runs([tmp_path]))) == 2  # a set value is not a default
