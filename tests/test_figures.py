"""sacr2.figures on synthetic run folders whose every number is computed by hand below.

Runs are written as training writes them: .hydra/config.yaml is the real resolved config of the
preset (composed from conf/ with Hydra), .hydra/overrides.yaml the overrides, metrics.csv one
row per episode with known success sequences. Most checks use a rolling window of 4 episodes so
that the arithmetic stays small.
"""
import csv
import itertools
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("matplotlib", reason="needs the figures extra")
pytest.importorskip("pandas", reason="needs the figures extra")
pytest.importorskip("rliable", reason="needs the figures extra")

from sacr2 import figures as F  # noqa: E402
from sacr2.figures import compare, paper  # noqa: E402
from sacr2.figures.__main__ import main as figures_main  # noqa: E402
from sacr2.figures.curves import series_style  # noqa: E402
from sacr2.figures.summary import bootstrap_ci, probability_of_improvement, trimmed_iqm  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# Seed A: 8 episodes of 100 steps; seed B: 8 episodes of 50 steps; seed C: 6 episodes, never.
A = [0, 0, 1, 1, 1, 1, 1, 0]
B = [1, 1, 1, 1, 0, 0, 0, 0]
C = [0, 0, 0, 0, 0, 0]


_configs: dict = {}


def config_for(overrides: tuple) -> dict:
    """The resolved config Hydra gives the training CLI for these overrides."""
    if overrides not in _configs:
        from hydra import compose, initialize_config_dir
        from omegaconf import OmegaConf

        with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
            _configs[overrides] = OmegaConf.to_container(compose("config", overrides=list(overrides)), resolve=True)
    return _configs[overrides]


def write_run(folder: Path, overrides: list[str], success: list[int], length: int = 100) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / ".hydra").mkdir(exist_ok=True)
    (folder / ".hydra" / "config.yaml").write_text(yaml.safe_dump(config_for(tuple(overrides)), sort_keys=False))
    (folder / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(overrides))
    with open(folder / "metrics.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "env_step", "update", "success", "return", "length", "success_rate",
                    "demo_transitions", "relabelled"])
        for i, s in enumerate(success):
            step = (i + 1) * length
            rate = sum(success[max(0, i - 99): i + 1]) / min(i + 1, 100)
            w.writerow([i + 1, step, step // 2, s, 100 * s, length, f"{rate:.6g}", 0, 0])
    return folder


@pytest.fixture()
def abc(tmp_path):
    """One variant (sac, budget=smoke) of three seeds A, B, C in a multirun-like layout."""
    base = tmp_path / "multirun" / "2026-01-01_00-00-00"
    for job, (seed, succ, length) in enumerate([(0, A, 100), (1, B, 50), (2, C, 100)]):
        write_run(base / f"{job}_sac_s{seed}", ["algo=sac", "budget=smoke", f"seed={seed}"], succ, length)
    return tmp_path / "multirun"


def variants_of(path, **kw):
    return F.group_runs(F.load_runs([path]), **kw)


# --- curves --------------------------------------------------------------------------------

def test_rolling_success_by_hand():
    np.testing.assert_allclose(F.rolling_success(A, 4), [0, 0, 1 / 3, 2 / 4, 3 / 4, 1, 1, 3 / 4])
    full = F.rolling_success(A, 4, min_periods=4)
    assert np.isnan(full[:3]).all()
    np.testing.assert_allclose(full[3:], [0.5, 0.75, 1, 1, 0.75])
    # window 100 over 8 episodes: the running mean, as the training log's success_rate column
    np.testing.assert_allclose(F.rolling_success(A, 100), np.cumsum(A) / np.arange(1, 9))


def test_mean_and_se_across_seeds_on_the_grid(abc):
    (v,) = variants_of(abc)
    runs = [r for r in v.runs if r.seed in (0, 1)]
    x, y = F.run_curve(runs[0], 4)                 # seed A, from (0, 0)
    np.testing.assert_allclose(x, [0, 100, 200, 300, 400, 500, 600, 700, 800])
    grid = F.common_grid(runs, points=5)
    np.testing.assert_allclose(grid, [0, 100, 200, 300, 400])   # stops at B's last step
    m = F.seed_matrix(runs, np.array([0, 25, 100, 200, 300, 400]), window=4)
    # A: 0 until ep 2 (step 200), 1/3 at 300, 1/2 at 400. B: 0 -> 1 at step 50 (0.5 at 25),
    # 1 at 100 (ep 2) and 200 (ep 4), 1/2 at 300 (ep 6), 0 at 400 (ep 8).
    np.testing.assert_allclose(m[0], [0, 0, 0, 0, 1 / 3, 1 / 2])
    np.testing.assert_allclose(m[1], [0, 0.5, 1, 1, 0.5, 0])
    mean, se = F.mean_se(m)
    np.testing.assert_allclose(mean, [0, 0.25, 0.5, 0.5, 5 / 12, 0.25])
    # two values: s.e. = sample std / sqrt(2) = |a - b| / 2
    np.testing.assert_allclose(se, [0, 0.25, 0.5, 0.5, 1 / 12, 0.25])
    curve = F.variant_curve(F.Variant(v.key, runs, "x"), window=4, points=5)
    np.testing.assert_allclose(curve.mean, [0, 0.5, 0.5, 5 / 12, 0.25])
    _, se1 = F.mean_se(m[:1])
    assert np.isnan(se1).all()                    # one seed: no s.e.


# --- summary -------------------------------------------------------------------------------

def test_steps_to_threshold_solved_and_final_success(abc):
    (v,) = variants_of(abc)
    a, b, c = v.runs
    assert F.steps_to_threshold(a, 4, 0.9) == 600      # full windows 0.5, 0.75, 1.0 at ep 6
    assert F.steps_to_threshold(b, 4, 0.9) == 200      # 1.0 at ep 4 (50 steps each)
    assert F.steps_to_threshold(c, 4, 0.9) is None
    assert F.steps_to_threshold(a, 4, 0.75) == 500
    assert [F.final_success(r, 4) for r in (a, b, c)] == [0.75, 0.0, 0.0]
    assert F.final_success(a, 100) == 5 / 8            # fewer episodes than the window: all of them

    t = F.summary_table([v], window=4, threshold=0.9).iloc[0]
    assert (t.n_seeds, t.n_solved) == (3, 2)
    assert t.steps_to_90_mean == 400 and t.steps_to_90_se == 200     # (600, 200): mean 400, |a-b|/2
    assert t.final_success_mean == pytest.approx(0.25)
    # sample std of (0.75, 0, 0) = sqrt(0.1875); / sqrt(3) = 0.25
    assert t.final_success_se == pytest.approx(0.25)
    assert t.last_env_step_min == 400 and t.last_env_step_max == 800
    assert t.steps_to_90_per_seed == "600 200 -"
    md = F.summary_markdown(F.summary_table([v], 4, 0.9), 4, 0.9)
    # lengths 100, 50, 100: mean 83.33; sample std 28.87, / sqrt(3) = 16.67
    assert t.final_length_mean == pytest.approx(250 / 3) and t.final_length_se == pytest.approx(50 / 3)
    assert "| sac | 3 | 2/3 | 400 ± 200 (2/3) | 0.250 ± 0.250 | 83.3 ± 16.7 |" in md


def test_stability_after_solving(abc):
    (v,) = variants_of(abc)
    a, b, c = v.runs
    # A's full windows of 4: 0.5, 0.75, 1, 1, 0.75 -> first at 90% the third; after it 1, 1, 0.75
    assert F.after_solving(a, 4, 0.9) == (0.75, pytest.approx(1 / 3))
    # B's: 1, 0.75, 0.5, 0.25, 0 -> solved at once, then slides to 0: 4 of 5 windows below 90%
    assert F.after_solving(b, 4, 0.9) == (0.0, pytest.approx(4 / 5))
    assert F.after_solving(c, 4, 0.9) is None
    assert F.after_solving(a, 4, 0.75) == (0.75, 0.0)  # from 0.75 on, never below it

    t = F.summary_table([v], window=4, threshold=0.9).iloc[0]    # over the solved seeds A and B
    assert t.low_after_90_mean == pytest.approx(0.375) and t.low_after_90_se == pytest.approx(0.375)
    assert t.below_after_90_mean == pytest.approx(17 / 30) and t.below_after_90_se == pytest.approx(7 / 30)
    md = F.summary_markdown(F.summary_table([v], 4, 0.9), 4, 0.9)
    # (0.375 is exact; its s.e., 0.75 / sqrt(2) / sqrt(2), rounds just under.) Only A has a success in
    # its last window (B slid to 0, C never succeeded), so the success length is A's alone: 100, 1 of 3.
    assert "| 83.3 ± 16.7 | 100.0 (1/3) | 0.38 ± 0.37 | 0.57 ± 0.23 |" in md


def test_a_lucky_first_episode_is_not_solved(tmp_path):
    run = F.load_run(write_run(tmp_path / "r", ["algo=sac", "seed=0"], [1, 0, 0, 0, 0, 0]))
    assert F.rolling_success(run.success, 4)[0] == 1.0   # the curve starts at 1 ...
    assert F.steps_to_threshold(run, 4, 0.9) is None     # ... but no full window reached 90%


def test_iqm_follows_rliable():
    from rliable import metrics

    assert F.iqm([0.1, 0.5, 0.6, 1.0]) == pytest.approx(0.55)       # mean of the middle two
    assert F.iqm(range(8)) == pytest.approx(3.5)                     # mean of 2, 3, 4, 5
    assert F.iqm([0.0, 0.2, 0.9]) == pytest.approx(1.1 / 3)          # int(0.75) = 0 cut: plain mean
    rng = np.random.default_rng(0)
    for n in range(1, 13):
        x = rng.random(n)
        assert trimmed_iqm(x) == pytest.approx(float(metrics.aggregate_iqm(x.reshape(-1, 1))), abs=1e-12)
    point, lo, hi = F.iqm_ci([0.1, 0.5, 0.6, 1.0], reps=2000)
    assert point == pytest.approx(0.55)
    # the bounds are the bootstrap's 2.5% and 97.5% quantiles, up to Monte Carlo error
    exact = exact_bootstrap([0.1, 0.5, 0.6, 1.0], trimmed_iqm)
    assert is_quantile(lo, exact, 0.025, 2000) and is_quantile(hi, exact, 0.975, 2000)
    assert F.iqm_ci([0.7] * 4, reps=200) == pytest.approx((0.7, 0.7, 0.7))
    # the same seed gives the same CI whatever numpy's global generator holds (rliable draws from it)
    x = rng.random(5)
    np.random.seed(1)
    first = F.iqm_ci(x, reps=200, seed=3)
    after = np.random.random()
    np.random.seed(2)
    assert F.iqm_ci(x, reps=200, seed=3) == first
    np.random.seed(1)
    assert np.random.random() == after                  # the caller's global stream is left alone
    assert F.iqm_ci(x, reps=200, seed=4) != first       # and the seed does reach the bootstrap


def exact_bootstrap(values, stat) -> np.ndarray:
    """The statistic over every one of the n^n resamples of n values, each as likely: the
    distribution a bootstrap over seeds draws from, without Monte Carlo error."""
    v = np.asarray(values, dtype=float)
    return np.array([stat(v[list(i)]) for i in itertools.product(range(len(v)), repeat=len(v))])


def is_quantile(x: float, exact: np.ndarray, q: float, reps: int) -> bool:
    """x is a q-quantile of the exact distribution, within the error of ``reps`` draws (4 s.d.)."""
    tol = 4 * math.sqrt(q * (1 - q) / reps)
    return np.mean(exact < x - 1e-12) <= q + tol and np.mean(exact <= x + 1e-12) >= q - tol


def test_probability_of_improvement_and_its_ci_by_hand():
    x, y = [0.2, 0.4, 0.5, 0.9], [0.1, 0.3, 0.5, 0.6]
    # 16 pairs: x > y in 9 (0.2 > 0.1; 0.4 > 0.1, 0.3; 0.5 > 0.1, 0.3; 0.9 > all four), one tie (0.5, 0.5)
    point, lo, hi = probability_of_improvement(x, y, reps=1000, ci=0.8)
    assert point == pytest.approx(9.5 / 16)
    assert probability_of_improvement(y, x, reps=10)[0] == pytest.approx(6.5 / 16)  # the other way round

    # each set of runs resampled on its own: all 256 x 256 pairs of resamples
    ix = np.array(list(itertools.product(range(4), repeat=4)))
    xs, ys = np.asarray(x)[ix], np.asarray(y)[ix]
    gt = (xs[:, None, :, None] > ys[None, :, None, :]).mean((2, 3))
    eq = (xs[:, None, :, None] == ys[None, :, None, :]).mean((2, 3))
    exact = (gt + 0.5 * eq).ravel()
    assert is_quantile(lo, exact, 0.1, 1000) and is_quantile(hi, exact, 0.9, 1000)
    assert 0.25 < lo < point < hi < 1.0   # a real interval, not the degenerate one of constant data


def test_bootstrap_ci_is_the_stratified_bootstrap_of_the_statistic():
    """bootstrap_ci at two sizes of interval, against the exact bootstrap of a 4-seed IQM."""
    x = [0.2, 0.4, 0.5, 0.9]
    exact = exact_bootstrap(x, trimmed_iqm)
    for ci, (q_lo, q_hi) in ((0.8, (0.1, 0.9)), (0.95, (0.025, 0.975))):
        point, interval = bootstrap_ci({"x": np.reshape(x, (-1, 1))}, lambda s: np.array([trimmed_iqm(s)]),
                                                 reps=2000, ci=ci, seed=5)
        assert point["x"][0] == pytest.approx(0.45)
        lo, hi = interval["x"][:, 0]
        assert is_quantile(lo, exact, q_lo, 2000) and is_quantile(hi, exact, q_hi, 2000), (ci, lo, hi)


def test_auc_and_aggregate_table(abc):
    (v,) = variants_of(abc)
    a = v.runs[0]
    # A on [0, 400]: (0,0) (100,0) (200,0) (300,1/3) (400,1/2): area 100*(1/3)/2 + 100*(1/3+1/2)/2
    assert F.auc(a, 400, 4) == pytest.approx((50 / 3 + 250 / 6) / 400)
    assert F.auc(a, 350, 4) == pytest.approx((50 / 3 + 50 * (1 / 3 + 5 / 12) / 2) / 350)
    agg = F.aggregate_table([v], window=4, reps=500).iloc[0]
    assert agg.auc_horizon == 400                                    # the shortest run
    assert agg.final_success_iqm == pytest.approx(0.25)               # 3 values: int(0.75) = 0 cut
    # each CI is its own column's: the 2.5% and 97.5% quantiles of the bootstrap over the 3 seeds
    finals = [F.final_success(r, 4) for r in v.runs]
    aucs = [F.auc(r, 400, 4) for r in v.runs]
    assert finals == [0.75, 0.0, 0.0] and len(set(aucs)) == 3
    for values, low, high in ((finals, agg.final_success_ci_low, agg.final_success_ci_high),
                              (aucs, agg.auc_ci_low, agg.auc_ci_high)):
        exact = exact_bootstrap(values, np.mean)   # 3 values: the IQM is the mean
        assert is_quantile(low, exact, 0.025, 500) and is_quantile(high, exact, 0.975, 500)
        # and exactly the interval iqm_ci (checked above against the exact bootstrap) gives these values
        assert (low, high) == F.iqm_ci(values, reps=500, seed=0)[1:]
    assert agg.auc_iqm == pytest.approx(np.mean(aucs))
    assert agg.n_seeds == 3


# --- grouping ------------------------------------------------------------------------------

def test_seeds_group_into_labelled_variants(tmp_path):
    smoke = ["budget=smoke"]
    specs = {
        "a": (["algo=sac", "seed=0"], A), "b": (["algo=sac", "seed=1", "algo.compile=true"], B),  # compiled: same maths
        "c": (["algo=sac", "seed=2", "logger.rollout_every=7"], C),        # logging only: same variant
        "d": (["algo=sacr2", "seed=0"], A), "e": (["algo=sacr2", "seed=1"], B),
        "f": (["algo=sacr2", "seed=0", "algo.rewards.bonus=10"], A),
        "g": (["algo=sacr2", "seed=0", "algo.rewards.relabel=false"], A),
        "h": (["algo=sac_demo", "seed=3", "buffer=two"], A),
        "i": (["variant=sacr2_star_b5", "seed=0"], A),  # a named curve of conf/variant/: labelled by its name
    }
    for name, (ov, succ) in specs.items():
        write_run(tmp_path / "runs" / name, ov[:1] + smoke + ov[1:], succ)
    variants = variants_of(tmp_path / "runs")
    got = {v.label: sorted(v.seeds) for v in variants}
    assert got == {"sac": [0, 1, 2], "sacr2": [0, 1], "sacr2 b=10": [0], "sacr2 no relabel": [0],
                   "sac_demo buffer=two": [3], "sacr2_star_b5": [0]}
    assert F.common_overrides(variants) == ["budget=smoke"]
    by_algo = {v.label: len(v) for v in variants_of(tmp_path / "runs", group_by=["algo.name"])}
    assert by_algo == {"sac": 3, "sacr2": 4, "sac_demo": 1, "sacr2_star": 1}
    with pytest.raises(F.FiguresError, match="no run has config key algo.nope"):
        variants_of(tmp_path / "runs", group_by=["algo.nope"])
    # a different config under the same overrides (e.g. an edited preset) is not merged silently
    cfg = yaml.safe_load((tmp_path / "runs" / "e" / ".hydra" / "config.yaml").read_text())
    cfg["algo"]["gamma"] = 0.98
    (tmp_path / "runs" / "e" / ".hydra" / "config.yaml").write_text(yaml.safe_dump(cfg))
    labels = sorted(v.label for v in variants_of(tmp_path / "runs"))
    assert "sacr2 [algo.gamma=0.98]" in labels and "sacr2 [algo.gamma=0.99]" in labels


def test_paper_figures_select_variants_by_config(tmp_path):
    runs = {
        "sac_demo": ["algo=sac_demo"], "two": ["algo=sac_demo", "buffer=two"],
        "star": ["algo=sac_demo_star"], "r2star": ["algo=sacr2_star"],
        "r2star_b10": ["algo=sacr2_star", "algo.rewards.bonus=10"],
        "ln_bc": ["algo=sac_demo", "algo.nstep.enabled=true", "algo.bc.enabled=true"],
        "sac": ["algo=sac"], "r2_nodemo": ["algo=sacr2", "demo=none"], "sacr2": ["algo=sacr2"],
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    variants = variants_of(tmp_path)
    names = lambda fig, i=0: [n for n, _ in paper.select(variants, paper.FIGURES[fig].panels[i])]  # noqa: E731
    assert names("ablation", 0) == ["SAC+Demo", "SAC+Demo, two buffers"]
    assert names("ablation", 5) == ["SAC+Demo", "SACR2"]
    # a preset and its spelled-out overrides are one variant (the preset's name is a label), and
    # of one seed one run
    assert names("sota") == ["SAC+Demo*", "SACR2*, b = 10", "SACR2*, b = R/(N-1)"]
    assert [len(v) for _, v in paper.select(variants, paper.FIGURES["sota"].panels[0])] == [1, 1, 1]
    assert names("nodemo") == ["SAC", "SACR2"]
    assert names("ablation_star", 0) == ["SAC+Demo*"]
    notes = []
    assert paper.make_figure(variants_of(tmp_path / "sac"), "sota", tmp_path / "out", note=notes.append) is None
    assert "no runs for sota" in notes[0]


def test_paper_figures_leave_out_the_horizon_studys_runs(tmp_path):
    """Drawn from every record (the notebook's default), figs. 2-5 keep to the paper's setting:
    the default demos, N their mean length, N = 13 without demos, and fig. 3's bonuses."""
    runs = {
        "sac_demo": ["algo=sac_demo"], "sacr2": ["algo=sacr2"], "star": ["algo=sac_demo_star"],
        "b5": ["algo=sacr2_star", "algo.rewards.bonus=5"],
        "b10_nr": ["algo=sacr2_star", "algo.rewards.bonus=10", "algo.rewards.relabel=false"],
        "r2_nodemo": ["algo=sacr2", "demo=none"],
        # the horizon study's: other demos, another N, a bonus fig. 3 does not draw
        "sac_demo_fast": ["algo=sac_demo", "demo=planner_fast"], "sacr2_fast": ["algo=sacr2", "demo=planner_fast"],
        "star_fast": ["algo=sac_demo_star", "demo=planner_fast"],
        "b5_fast": ["algo=sacr2_star", "algo.rewards.bonus=5", "demo=planner_fast"],
        "b5_n9": ["algo=sacr2_star", "algo.rewards.bonus=5", "algo.rewards.horizon=9"],
        "b1": ["algo=sacr2_star", "algo.rewards.bonus=1"],
        "nodemo_n9": ["algo=sacr2", "demo=none", "algo.rewards.horizon_no_demo=9"],
        # the pick task's (its own figure)
        "sac_demo_pick": ["algo=sac_demo", "task=pick"], "star_pick": ["algo=sac_demo_star", "task=pick"],
        "b5_pick": ["algo=sacr2_star", "algo.rewards.bonus=5", "task=pick"],
        "r2_nodemo_pick": ["algo=sacr2", "demo=none", "task=pick"],
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    variants = variants_of(tmp_path)
    picked = lambda fig, i=0: {n: v.runs[0].path.name  # noqa: E731
                               for n, v in paper.select(variants, paper.FIGURES[fig].panels[i])}
    assert picked("ablation", 5) == {"SAC+Demo": "sac_demo", "SACR2": "sacr2"}
    assert picked("ablation", 4) == {"SAC+Demo": "sac_demo", "SAC+Demo +L_n +L_BC": "star"}
    assert picked("sota") == {"SAC+Demo*": "star", "SACR2*, b = 5": "b5", "SACR2*, b = 10, no relabel": "b10_nr"}
    assert picked("nodemo") == {"SACR2": "r2_nodemo"}
    assert picked("ablation_star", 0) == {"SAC+Demo*": "star"}


def test_paper_figures_draw_runs_at_any_budget_and_name_the_pretraining_counts(tmp_path):
    """budget=smoke shrinks the 200 initial demos to 20; the budget is free, so its SAC+Demo is still
    fig. 2's (the DVC pipeline's smoke run draws it), while 10000 updates on 800 demos is not."""
    for name, ov in {"smoke": ["algo=sac_demo", "budget=smoke"],
                     "pre10k": ["variant=sac_demo_pretrain_10k_800"]}.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    panel = paper.FIGURES["ablation"].panels[3]
    assert panel.title == "Pre-training"
    assert {n: v.runs[0].path.name for n, v in paper.select(variants_of(tmp_path), panel)} == {
        "SAC+Demo": "smoke", "SAC+Demo, 10000 updates on 800 demos": "pre10k"}


def test_pick_figure_draws_the_pick_studys_variants_only(tmp_path):
    runs = {
        "sac": ["algo=sac", "task=pick"], "sac_demo": ["algo=sac_demo", "task=pick"],
        "star": ["algo=sac_demo_star", "task=pick"],
        "r2_b1": ["algo=sacr2", "algo.rewards.bonus=1", "task=pick"],
        "r2star_b1": ["algo=sacr2_star", "algo.rewards.bonus=1", "task=pick"],
        "r2star_b05": ["algo=sacr2_star", "algo.rewards.bonus=0.5", "task=pick"],
        "ceiling": ["variant=sac_demo_ceiling", "task=pick"],
        "r2star_ceiling": ["variant=sacr2_star_b1_ceiling", "task=pick"],
        # not the study's: another bonus or ceiling, no relabelling, and the reach's runs
        "r2star_b5": ["algo=sacr2_star", "algo.rewards.bonus=5", "task=pick"],
        "ceiling_50": ["variant=sac_demo_ceiling", "algo.value_ceiling=50", "task=pick"],
        "r2star_b1_nr": ["algo=sacr2_star", "algo.rewards.bonus=1", "algo.rewards.relabel=false", "task=pick"],
        "star_reach": ["algo=sac_demo_star"], "sac_reach": ["algo=sac"],
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A, length=50)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["pick"]
    assert [p.kind for p in fig.panels] == ["success", "length"]
    for panel in fig.panels:
        assert {n: v.runs[0].path.name for n, v in paper.select(variants, panel)} == {
            "SAC": "sac", "SAC+Demo": "sac_demo", "SAC+Demo, Q targets <= 100": "ceiling",
            "SAC+Demo*": "star", "SACR2, b = 1": "r2_b1",
            "SACR2*, b = 1": "r2star_b1", "SACR2*, b = 0.5": "r2star_b05",
            "SACR2*, b = 1, Q targets <= 100": "r2star_ceiling"}
    assert "pick" not in paper.PAPER_FIGURES  # --paper draws the paper's own figures, on the reach


def test_rlpd_figure_draws_each_tasks_five_learners_only(tmp_path):
    runs = {
        "star": ["variant=sac_demo_star"], "star_floor": ["variant=sac_demo_star_floor"],
        "rlpd": ["variant=rlpd_walltime"], "rlpd_floor": ["variant=rlpd_walltime_floor"],
        "star_pick": ["variant=sac_demo_star", "task=pick"],
        "star_floor_pick": ["variant=sac_demo_star_floor", "task=pick"],
        "rlpd_pick": ["variant=rlpd_walltime", "task=pick"],
        "rlpd_floor_pick": ["variant=rlpd_walltime_floor", "task=pick"],
        "rlpd_cold": ["variant=rlpd_walltime", "algo.init_alpha=0.01"],
        "rlpd_cold_pick": ["variant=rlpd_walltime", "algo.init_alpha=0.01", "task=pick"],
        # not the study's: the floor without the entropy term in the target (docs/learners.md's
        # test), RLPD with ManiSkill's 10 critics, and the sample-efficient preset
        "floor_no_backup_pick": ["variant=sac_demo_star_floor", "algo.entropy_backup=false", "task=pick"],
        "rlpd_10": ["variant=rlpd_walltime", "algo.critics=10", "task=pick"],
        "rlpd_se": ["algo=rlpd", "task=pick"],
        "rlpd_warm_pick": ["variant=rlpd_walltime", "algo.init_alpha=0.1", "task=pick"],
        "rlpd_floor_cold_pick": ["variant=rlpd_walltime_floor", "algo.init_alpha=0.01", "task=pick"],
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A, length=50)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["rlpd"]
    for panel in fig.panels:
        where = "pick" if panel.title.endswith("pick") else "reach"
        suffix = "_pick" if where == "pick" else ""
        assert {n: v.runs[0].path.name for n, v in paper.select(variants, panel)} == {
            f"SAC+Demo*, {where}": f"star{suffix}", f"SAC+Demo*, value floor, {where}": f"star_floor{suffix}",
            f"RLPD (wall-time), {where}": f"rlpd{suffix}",
            f"RLPD (wall-time), value floor, {where}": f"rlpd_floor{suffix}",
            f"RLPD (wall-time), alpha from 0.01, {where}": f"rlpd_cold{suffix}"}


def test_tasks_figure_draws_each_tasks_four_learners_only(tmp_path):
    """Each task's panel picks its own task's SAC+Demo*, floor, RLPD from 0.01 and lead, and none
    of the runs one switch away: the screen's utd1 without pre-training, RLPD from 1.0, the floor
    on RLPD, or another task's lead."""
    learners = {"star": ["variant=sac_demo_star"], "floor": ["variant=sac_demo_star_floor"],
                "cold": ["variant=rlpd_walltime_low_alpha"], "lead": ["variant=rlpd_low_alpha_utd1_pretrain"],
                "utd1": ["variant=rlpd_low_alpha_utd1"], "warm": ["variant=rlpd_walltime"],
                "cold_floor": ["variant=rlpd_low_alpha_floor"]}
    tasks = {"reach": "reach", "grasp": "pick", "stack": "stack", "insertion": "peg"}
    for where, task in tasks.items():
        for name, ov in learners.items():
            write_run(tmp_path / f"{name}_{task}", ov + [f"task={task}", "seed=0"], A, length=50)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["tasks"]
    assert [p.title for p in fig.panels] == [f"Success, the {w}" for w in tasks]
    for panel, (where, task) in zip(fig.panels, tasks.items()):
        lead = f"the lead (RLPD from 0.01, 1 update per env step, pre-training), {where}"
        assert {n: v.runs[0].path.name for n, v in paper.select(variants, panel)} == {
            f"SAC+Demo*, {where}": f"star_{task}", f"SAC+Demo*, value floor, {where}": f"floor_{task}",
            f"RLPD, alpha from 0.01, {where}": f"cold_{task}", lead: f"lead_{task}"}


def test_default_output_is_an_ignored_folder_not_the_committed_results(abc, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert figures_main([str(abc), "--name", "sota", "--window", "4", "--reps", "50"]) == 0
    assert (tmp_path / "outputs" / "figures" / "sota.png").read_bytes()[:8] == PNG_MAGIC
    assert not (tmp_path / "docs").exists()
    ignored = subprocess.run(["git", "check-ignore", "-q", "outputs/figures/sota.png"], cwd=ROOT)
    assert ignored.returncode == 0  # git would not pick it up in the repository either


def test_horizon_figure_tells_the_demo_sets_and_bonuses_apart(tmp_path):
    runs = {
        "star": ["algo=sac_demo_star"], "star_fast": ["algo=sac_demo_star", "demo=planner_fast"],
        "b1": ["algo=sacr2_star", "algo.rewards.bonus=1"],
        "b1_fast": ["algo=sacr2_star", "algo.rewards.bonus=1", "demo=planner_fast"],
        "b5_n9": ["algo=sacr2_star", "algo.rewards.bonus=5", "algo.rewards.horizon=9"],
        "b5_pool": ["algo=sacr2_star", "algo.rewards.bonus=5", "demo=planner_fast", "demo.count=3400"],
        "nodemo_n9_b1": ["algo=sac", "algo.rewards.scheme=sacr2", "algo.rewards.horizon_no_demo=9",
                         "algo.rewards.bonus=1"],
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["horizon"]
    picked = lambda i: {n: v.runs[0].path.name for n, v in paper.select(variants, fig.panels[i])}  # noqa: E731
    assert picked(0) == {"SAC+Demo*": "star", "SACR2*, b = 1": "b1", "SACR2*, b = 5, N = 9": "b5_n9"}
    assert picked(2) == {"SAC+Demo*, fast demos": "star_fast", "SACR2*, b = 1, fast demos": "b1_fast",
                         "SACR2*, b = 5, 3400 demos, fast demos": "b5_pool"}
    assert picked(4) == {"SACR2, N = 9, b = 1": "nodemo_n9_b1"}
    assert [p.kind for p in fig.panels] == ["success", "length"] * 3
    res = paper.make_figure(variants, "horizon", tmp_path / "out", window=4, reps=100, note=lambda m: None)
    assert res.png.read_bytes()[:8] == PNG_MAGIC and "final success length" in res.markdown


def test_ablation_fast_figure_draws_only_the_fast_demos_runs(tmp_path):
    runs = {
        "sac_demo": ["algo=sac_demo"], "sacr2": ["algo=sacr2"],  # default demos: not in this figure
        "sac_demo_fast": ["algo=sac_demo", "demo=planner_fast"],
        "nstep_fast": ["algo=sac_demo", "algo.nstep.enabled=true", "demo=planner_fast"],
        "bc_fast": ["algo=sac_demo", "algo.bc.enabled=true", "demo=planner_fast"],
        "star_fast": ["algo=sac_demo_star", "demo=planner_fast"],
        "sacr2_fast": ["algo=sacr2", "demo=planner_fast"],
        "r2star_fast": ["algo=sacr2_star", "demo=planner_fast"],  # SACR2*: not fig. 2's SACR2
    }
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["ablation_fast"]
    picked = lambda i: {n: v.runs[0].path.name for n, v in paper.select(variants, fig.panels[i])}  # noqa: E731
    losses = {"SAC+Demo": "sac_demo_fast", "SAC+Demo +L_n": "nstep_fast", "SAC+Demo +L_BC": "bc_fast",
              "SAC+Demo +L_n +L_BC": "star_fast"}
    assert picked(0) == picked(1) == losses
    assert picked(2) == picked(3) == {"SAC+Demo": "sac_demo_fast", "SACR2": "sacr2_fast"}
    assert [p.kind for p in fig.panels] == ["success", "length"] * 2
    # fig. 2 itself, from the default demos' folders alone, draws the same panels as before
    default = variants_of(tmp_path / "sac_demo") + variants_of(tmp_path / "sacr2")
    assert {n: v.runs[0].path.name for n, v in paper.select(default, paper.FIGURES["ablation"].panels[5])} == \
        {"SAC+Demo": "sac_demo", "SACR2": "sacr2"}


def test_pretrain_ceiling_figure_sets_the_capped_runs_beside_fig_2s_pre_training_and_only_there(tmp_path):
    runs = {"sac_demo": ["algo=sac_demo"], "no_pretrain": ["algo=sac_demo", "algo.pretrain_updates=0"],
            "capped": ["algo=sac_demo", "algo.value_ceiling=100"],
            "capped_50": ["algo=sac_demo", "algo.value_ceiling=50"]}  # another cap: no member's
    for name, ov in runs.items():
        write_run(tmp_path / name, ov + ["seed=0"], A)
    variants = variants_of(tmp_path)
    fig = paper.FIGURES["pretrain_ceiling"]
    assert [p.kind for p in fig.panels] == ["success", "length"]
    assert {n: v.runs[0].path.name for n, v in paper.select(variants, fig.panels[0])} == {
        "SAC+Demo, no pre-training": "no_pretrain", "SAC+Demo": "sac_demo", "SAC+Demo, Q targets <= 100": "capped"}
    # fig. 2 drawn from every record leaves the capped runs out: its SAC+Demo is the uncapped one
    assert {n: v.runs[0].path.name for n, v in paper.select(variants, paper.FIGURES["ablation"].panels[0])} == \
        {"SAC+Demo": "sac_demo"}


# --- CLI -----------------------------------------------------------------------------------

def test_cli_writes_png_and_tables(abc, tmp_path, capsys):
    write_run(abc / "x" / "0_sacr2_s0", ["algo=sacr2", "budget=smoke", "seed=0"], [1, 1, 1, 1, 1, 1])
    out = tmp_path / "out"
    rc = figures_main([str(abc), "--out", str(out), "--name", "exp", "--window", "4", "--reps", "300"])
    assert rc == 0, capsys.readouterr().err
    png = (out / "exp.png").read_bytes()
    assert png[:8] == PNG_MAGIC and len(png) > 1000
    import matplotlib.image

    assert matplotlib.image.imread(out / "exp.png").shape[2] in (3, 4)
    import pandas as pd

    summary = pd.read_csv(out / "exp_summary.csv").set_index("variant")
    assert summary.loc["sac", "n_solved"] == 2 and summary.loc["sac", "steps_to_90_mean"] == 400
    assert summary.loc["sacr2", "n_solved"] == 1 and summary.loc["sacr2", "steps_to_90_mean"] == 400
    assert math.isnan(summary.loc["sacr2", "final_success_se"])
    md = (out / "exp_summary.md").read_text()
    assert md.startswith("## budget=smoke") and "| sacr2 | 1 | 1/1 | 400 (1/1) | 1.000 |" in md
    agg = pd.read_csv(out / "exp_aggregate.csv").set_index("variant")
    assert agg.loc["sacr2", "final_success_iqm"] == 1.0 and agg.loc["sacr2", "auc_horizon"] == 400
    # sacr2's curve (0,0) (100,1) ... on [0, 400]: area 50 + 300 = 350
    assert agg.loc["sacr2", "auc_iqm"] == pytest.approx(350 / 400)
    assert "sac: 3 seed(s) (0, 1, 2)" in capsys.readouterr().out
    (abc / "x" / "0_sacr2_s0" / "run.rrd").write_bytes(b"")
    assert figures_main([str(abc), "--out", str(out), "--name", "exp", "--reps", "50", "--rerun"]) == 0
    rerun_line = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("rerun: ")]
    assert rerun_line[0].endswith(f"{abc / 'x' / '0_sacr2_s0' / 'run.rrd'} {out / 'exp.rbl'}")
    assert (out / "exp.rbl").stat().st_size > 0


def test_result_records_redraw_the_same_tables_and_merge_with_new_seeds(abc, tmp_path, capsys):
    import lzma

    import pandas as pd

    rec, out1, out2, out3 = (tmp_path / n for n in ("records", "out1", "out2", "out3"))
    common = ["--name", "exp", "--window", "4", "--reps", "50"]
    assert figures_main([str(abc), "--out", str(out1), "--archive", str(rec)] + common) == 0
    seed_a = rec / "0_sac_s0"
    assert sorted(p.name for p in seed_a.iterdir()) == [".hydra", "metrics.csv.xz"]
    table = pd.read_csv(seed_a / "metrics.csv.xz")
    assert list(table.columns) == ["episode", "env_step", "success", "length"]
    assert table["success"].tolist() == A and table["env_step"].tolist() == [100 * (i + 1) for i in range(8)]
    first = (seed_a / "metrics.csv.xz").read_bytes()
    assert lzma.decompress(first).startswith(b"episode,env_step,success,length\n1,100,0,100\n")

    assert figures_main([str(rec), "--out", str(out2), "--archive", str(rec)] + common) == 0
    assert (seed_a / "metrics.csv.xz").read_bytes() == first          # archiving again: same bytes
    assert (out2 / "exp_summary.csv").read_text() == (out1 / "exp_summary.csv").read_text()

    # the records beside the live folders they came from, plus a fourth seed run elsewhere
    write_run(tmp_path / "later" / "sac_s3", ["algo=sac", "budget=smoke", "seed=3"], [1, 1, 1, 1])
    capsys.readouterr()
    assert figures_main([str(rec), str(abc), str(tmp_path / "later"), "--out", str(out3)] + common) == 0
    err, outtext = capsys.readouterr()[::-1]
    assert err.count("are the same run (config and seed); counted once") == 3
    assert "sac: 4 seed(s) (0, 1, 2, 3)" in outtext
    summary = pd.read_csv(out3 / "exp_summary.csv").set_index("variant")
    assert summary.loc["sac", "n_seeds"] == 4 and summary.loc["sac", "n_solved"] == 3

    # another run under a record's name is refused before anything is written
    other = write_run(tmp_path / "elsewhere" / "0_sac_s0", ["algo=sac", "budget=smoke", "seed=7"], [1, 1])
    assert figures_main([str(other), "--out", str(out3), "--archive", str(rec)] + common) == 2
    assert "holds another run" in capsys.readouterr().err
    assert (seed_a / "metrics.csv.xz").read_bytes() == first
    assert figures_main([str(abc), str(other), "--out", str(out3), "--archive", str(tmp_path / "new")] + common) == 2
    assert "would both be" in capsys.readouterr().err and not (tmp_path / "new").exists()


def test_paper_load_reads_whichever_of_its_paths_exist(abc, tmp_path):
    notes = []
    both = os.pathsep.join([str(abc), str(tmp_path / "not_yet")])
    (v,) = paper.load(both, missing_ok=True, warn=notes.append)
    assert v.seeds == [0, 1, 2] and any("not_yet: no such folder; left out" in n for n in notes)
    assert paper.load(str(tmp_path / "not_yet"), missing_ok=True, warn=notes.append) == []
    with pytest.raises(F.FiguresError, match="no such file or directory"):
        paper.load(both)                   # without missing_ok a wrong path is the user's error


def test_cli_paper_figures(tmp_path, capsys):
    for seed in (0, 1):
        write_run(tmp_path / "runs" / f"sac_s{seed}", ["algo=sac", f"seed={seed}"], A)
        write_run(tmp_path / "runs" / f"r2_s{seed}", ["algo=sacr2", "demo=none", f"seed={seed}"], B)
    rc = figures_main([str(tmp_path / "runs"), "--out", str(tmp_path / "out"), "--paper", "--window", "4",
                       "--reps", "200"])
    assert rc == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "nodemo.png", "nodemo_aggregate.csv", "nodemo_summary.csv", "nodemo_summary.md"]
    assert "| SACR2 | 2 | 2/2 | 400 ± 0 (2/2) |" in (tmp_path / "out" / "nodemo_summary.md").read_text()
    assert "no runs for ablation" in capsys.readouterr().err


def test_cli_figure_draws_only_the_named_paper_figures(tmp_path, capsys):
    # SAC+Demo +L_n +L_BC of the ablation is also SAC+Demo* of the sota figure: drawing the
    # ablation's runs must not overwrite sota.png with a one-curve figure
    for name, ov in {"demo": ["algo=sac_demo"], "ln_bc": ["algo=sac_demo", "algo.nstep.enabled=true",
                                                          "algo.bc.enabled=true"]}.items():
        write_run(tmp_path / "runs" / name, ov + ["seed=0"], A)
    args = [str(tmp_path / "runs"), "--out", str(tmp_path / "out"), "--window", "4", "--reps", "200"]
    assert figures_main(args + ["--figure", "ablation"]) == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "ablation.png", "ablation_aggregate.csv", "ablation_summary.csv", "ablation_summary.md"]
    assert "SAC+Demo +L_n +L_BC" in (tmp_path / "out" / "ablation_summary.md").read_text()
    capsys.readouterr()
    # a figure asked for by name that none of the runs belongs to is an error, not a silent skip
    assert figures_main(args + ["--figure", "ablation", "--figure", "pick", "--out", str(tmp_path / "out2")]) == 2
    assert (tmp_path / "out2" / "ablation.png").is_file()
    assert "error: --figure pick: no run under" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        figures_main(args + ["--figure", "fig2"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert ("--figure 'fig2' is not a figure; one of: ablation, sota, nodemo, ablation_star, horizon, ablation_fast, "
            "pretrain_ceiling") in err


def bad(tmp_path, name, text):
    run = write_run(tmp_path / name, ["algo=sac", "seed=0"], A)
    (run / "metrics.csv").write_text(text)
    return run


@pytest.mark.parametrize("name, text, why", [
    ("nocol", "episode,env_step\n1,100\n", "missing column success"),
    ("nan", "episode,env_step,success\n1,100,0\n2,abc,1\n", "line 3: env_step='abc' is not a number"),
    ("notbool", "episode,env_step,success\n1,100,2\n", "success must be 0 or 1"),
    ("back", "episode,env_step,success\n1,100,0\n2,50,1\n", "env_step decreases"),
    ("empty", "", "malformed metrics.csv"),
])
def test_malformed_metrics_is_one_line_naming_the_file(tmp_path, capsys, name, text, why):
    run = bad(tmp_path, name, text)
    assert figures_main([str(run), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and err.startswith("error: ") and str(run / "metrics.csv") in err and why in err
    assert not (tmp_path / "out").exists()


def test_no_run_is_exit_2_in_a_real_process(tmp_path):
    (tmp_path / "empty").mkdir()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for path in (tmp_path / "empty", tmp_path / "missing"):
        proc = subprocess.run([sys.executable, "-m", "sacr2.figures", str(path), "--out", str(tmp_path / "o")],
                              capture_output=True, text=True, env=env, timeout=120)
        assert proc.returncode == 2
        assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("error: ") and str(path) in proc.stderr


def test_header_only_run_is_left_out_with_a_note(tmp_path, capsys):
    write_run(tmp_path / "runs" / "a", ["algo=sac", "seed=0"], A)
    write_run(tmp_path / "runs" / "b", ["algo=sac", "seed=1"], [])
    (v,) = F.group_runs(F.load_runs([tmp_path / "runs"]))
    assert v.seeds == [0] and "has no episode yet" in capsys.readouterr().out


# --- Rerun ---------------------------------------------------------------------------------

def test_rerun_blueprint_and_command(abc, tmp_path, capsys):
    dirs = F.find_run_dirs([abc])
    for d in dirs[:2]:
        (d / "run.rrd").write_bytes(b"")
    bp = compare.write_blueprint(tmp_path / "bp" / "compare.rbl")
    assert bp.stat().st_size > 0
    cmd = compare.rerun_command(dirs, bp)
    assert Path(cmd[0]).name == "rerun" and cmd[1:] == [str(dirs[0] / "run.rrd"), str(dirs[1] / "run.rrd"), str(bp)]
    assert compare.main([str(abc), "--out", str(tmp_path / "cmp"), "--overlay", "--window", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith(f"{dirs[1] / 'run.rrd'} {tmp_path / 'cmp' / 'compare.rbl'}")
    assert lines[1].endswith(str(tmp_path / "cmp" / "compare.rrd"))
    # the recording and the blueprint load in Rerun's own reader (its CLI ships with rerun-sdk, a
    # dependency of the project)
    assert compare.RERUN.exists(), f"no Rerun CLI at {compare.RERUN}"
    proc = subprocess.run([str(compare.RERUN), "rrd", "print", str(tmp_path / "cmp" / "compare.rrd")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert all(f"/compare/sac/s{seed} - data columns: [Scalars:scalars]" in proc.stdout for seed in (0, 1, 2))
    proc = subprocess.run([str(compare.RERUN), "rrd", "print", str(bp)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert '"sacr2"' in proc.stdout and "Blueprint" in proc.stdout and proc.stdout.count("/view/") >= 4


# --- notebook ------------------------------------------------------------------------------

def test_notebook_runs_on_synthetic_runs(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    for seed in (0, 1):
        write_run(tmp_path / "runs" / f"star_s{seed}", ["algo=sac_demo_star", f"seed={seed}"], A)
        write_run(tmp_path / "runs" / f"r2star_s{seed}", ["algo=sacr2_star", f"seed={seed}"], B)
    monkeypatch.setenv("SACR2_RUNS", str(tmp_path / "runs"))
    monkeypatch.setenv("SACR2_FIGURES_OUT", str(tmp_path / "out"))
    monkeypatch.setenv("SACR2_REPS", "200")
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    nb = nbformat.read(ROOT / "notebooks" / "figures.ipynb", as_version=4)
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3",
                            resources={"metadata": {"path": str(ROOT / "notebooks")}}).execute()
    outputs = {}
    for cell in nb.cells:
        if cell.cell_type == "code":
            outputs[cell.source] = cell.outputs
            assert not [o for o in cell.outputs if o.output_type == "error"], cell.source
    sota = outputs['figure("sota")']
    assert any("image/png" in o.get("data", {}) for o in sota)
    assert any("SACR2*" in o.get("data", {}).get("text/markdown", "") for o in sota)
    text = lambda src: "".join(o.get("text", "") for o in outputs[src])  # noqa: E731
    assert "no runs for nodemo" in text('figure("nodemo")')
    assert "no runs for pick" in text('figure("pick")')              # reach runs never join it
    rlpd = "".join(o.get("data", {}).get("text/markdown", "") for o in outputs['figure("rlpd")'])
    assert "### Success, reach" in rlpd and "### Success, pick" not in rlpd  # a table per task that was run
    assert (tmp_path / "out" / "sota.png").read_bytes()[:8] == PNG_MAGIC
    assert (tmp_path / "out" / "ablation_star.png").exists()          # SAC+Demo* alone is its baseline
    assert not (tmp_path / "out" / "nodemo.png").exists()


def test_a_figures_series_never_share_a_look_up_to_30():
    lines = [series_style(i)[:2] for i in range(30)]
    markers = [(series_style(i)[0], series_style(i)[2]) for i in range(30)]
    assert len(set(lines)) == 30 and len(set(markers)) == 30
    assert series_style(0) == ("C0", "-", "o") and series_style(13) == ("C3", "--", "s")
