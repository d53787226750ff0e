"""Every experiment composes, and each of its variants is the paper's curve it names."""
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import sacr2.schedule  # noqa: F401  (registers sacr2.updates_for, which budget=env_steps reads)

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = sorted(p.stem for p in (ROOT / "conf" / "experiment").glob("*.yaml"))


def _compose(*overrides):
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=True)


def _algo_but(cfg, *keys):
    """cfg.algo as a plain dict with the dotted ``keys`` blanked: what two variants share apart from them."""
    algo = OmegaConf.create(OmegaConf.to_container(cfg.algo))    # a copy out of the composed config's struct mode
    for key in keys:
        OmegaConf.update(algo, key, None)
    return OmegaConf.to_container(algo)


def _end(run):
    """The env step a run's budget ends at: its random steps, then its updates at their pace."""
    return run.algo.random_steps + run.budget.updates * run.algo.env_steps_per_update // run.algo.updates_per_round


PAPER = {"ablation", "sota", "no_demos", "ablation_star"}
HORIZON_STUDY = {"sota_fast", "sota_b1", "horizon_control", "no_demos_fast", "ablation_fast",  # docs/horizon.md
                 "value_floor", "value_floor_fast"}
SECOND_TASK = {"pick", "pick_floor"}
INTERVENTIONS = {"pretrain_ceiling"}  # docs/results.md, fig. 2
LEARNERS = {"rlpd", "pick_rlpd", "pick_rlpd_ms", "pick_rlpd_ms_hold"}  # which learner to use with demos: RLPD beside SAC+Demo* (tests/test_rlpd.py)
SCREENS = {"screen"}  # the lead-learner screen: seeds 0 and 1 of each change (docs/learners.md)
LEADS = {"lead", "pick_lead"}  # the screen's lead learner at 4 seeds on the reach and the grasp
CHECKS = {"portable"}  # numerics=portable across CPU kinds (docs/numerics.md)
PILOTS = {"stack_pilot", "peg_pilot"}  # seed 0 of each learner on a new task, to set its budget (docs/tasks.md)
TASK_STUDIES = {"stack"}  # the learners at 4 seeds on a new task, at the budget its pilot set (docs/tasks.md)


def test_the_four_paper_figures_the_horizon_study_and_the_second_task_have_an_experiment():
    assert set(EXPERIMENTS) == (PAPER | HORIZON_STUDY | SECOND_TASK | INTERVENTIONS | LEARNERS | SCREENS | LEADS
                                | CHECKS | PILOTS | TASK_STUDIES)


def test_portable_is_sota_b1s_first_20k_env_steps_in_portable_mode():
    portable = _compose("+experiment=portable", "variant=sacr2_star_b1")
    b1 = _compose("+experiment=sota_b1", "variant=sacr2_star_b1")
    assert portable.hydra.sweeper.params.seed == "0"
    assert portable.numerics == "portable" and b1.numerics == "native"
    assert portable.budget.updates * portable.algo.env_steps_per_update == 20000
    assert portable.algo.compile is True
    assert _algo_but(portable, "compile") == _algo_but(b1, "compile")
    assert portable.task == b1.task and portable.demo == b1.demo and portable.buffer == b1.buffer


def test_pick_runs_the_five_agents_on_pick_cube_with_the_horizon_studys_bonus():
    variants = _compose("+experiment=pick").hydra.sweeper.params.variant.split(",")
    runs = {v: _compose("+experiment=pick", f"variant={v}") for v in variants}
    assert {r.task.id for r in runs.values()} == {"PickCube-v1"}
    # twice the paper's budget (SAC+Demo* solves the pick only past it), and smoke still wins
    assert {r.budget.updates for r in runs.values()} == {2 * _v("sac").budget.updates}
    assert _compose("+experiment=pick", "variant=sac", "budget=smoke").budget.updates == 300
    assert runs["sac"].demo.source == "none"
    assert all(runs[v].demo.source == "planner" for v in ("sac_demo", "sac_demo_star", "sacr2_b1", "sacr2_star_b1"))
    for v in ("sacr2_b1", "sacr2_star_b1"):
        assert runs[v].algo.rewards.scheme == "sacr2"
        assert (runs[v].algo.rewards.bonus, runs[v].algo.rewards.horizon) == (1.0, "auto")
    assert not runs["sacr2_b1"].algo.bc.enabled and runs["sacr2_star_b1"].algo.bc.enabled
    # SACR2 at b = 1 differs from the paper's SACR2 only in the bonus
    assert _algo_but(runs["sacr2_b1"], "rewards.bonus") == _algo_but(_v("sacr2"), "rewards.bonus")


def test_pick_floor_is_the_picks_sac_demo_star_with_the_value_floor_and_nothing_else():
    floor = _compose("+experiment=pick_floor", "variant=sac_demo_star_floor")
    star = _compose("+experiment=pick", "variant=sac_demo_star")
    assert floor.algo.value_floor is True and star.algo.value_floor is False
    assert _algo_but(floor, "value_floor") == _algo_but(star, "value_floor")
    for group in ("task", "budget", "demo", "buffer"):
        assert floor[group] == star[group], group
    assert floor.hydra.sweep.dir == "multirun/pick_floor"


def test_sota_fast_runs_on_demos_timed_like_the_agent_and_sota_b1_on_the_default_ones():
    fast = _compose("+experiment=sota_fast", "variant=sacr2_star_b1")
    assert fast.demo.planner.goal_depth == 0.03 and fast.algo.rewards.bonus == 1.0
    assert _compose("+experiment=sota_fast", "variant=sacr2_star_b5_3400").demo.count == 3400
    assert _compose("+experiment=sota_fast", "variant=sacr2_star_bauto").algo.rewards.bonus == "auto"
    b1 = _compose("+experiment=sota_b1", "variant=sacr2_star_b1")
    assert b1.demo.planner.goal_depth is None and b1.algo.rewards.bonus == 1.0
    # the only differences from sota's b = 5 are the bonus and where the runs go
    b5 = _compose("+experiment=sota", "variant=sacr2_star_b5")
    assert OmegaConf.to_container(b1.demo) == OmegaConf.to_container(b5.demo)
    assert _algo_but(b1, "rewards.bonus") == _algo_but(b5, "rewards.bonus")


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_experiment_variants_compose_over_four_seeds(name):
    cfg = _compose(f"+experiment={name}")
    params = cfg.hydra.sweeper.params
    # a check is one run, compared across machines; a screen two seeds of each change
    assert params.seed == ("0" if name in CHECKS | PILOTS else "0,1" if name in SCREENS else "0,1,2,3")
    for variant in params.variant.split(","):
        run = _compose(f"+experiment={name}", f"variant={variant}")
        assert run.hydra.runtime.choices.variant == variant


def _v(variant):
    return _compose(f"variant={variant}")


def test_the_pick_studys_test_of_b_1_is_sacr2_star_with_only_a_smaller_bonus():
    low = _compose("+experiment=pick", "variant=sacr2_star_b05")
    ref = _compose("+experiment=pick", "variant=sacr2_star_b1")
    neutral = ref.task.success_reward * (1 - ref.algo.gamma)     # docs/horizon.md: R (1 - gamma)
    assert ref.algo.rewards.bonus == pytest.approx(neutral) and low.algo.rewards.bonus == 0.5 < neutral
    assert _algo_but(low, "rewards.bonus") == _algo_but(ref, "rewards.bonus")
    assert OmegaConf.to_container(low.demo) == OmegaConf.to_container(ref.demo)
    assert low.hydra.sweep.dir == "multirun/pick"


def test_variants_change_only_what_they_name():
    base = OmegaConf.to_container(_v("sac_demo"), resolve=False)
    two = OmegaConf.to_container(_v("sac_demo_two_buffers"), resolve=False)
    assert two["buffer"]["kind"] == "two" and two["buffer"]["demo_fraction"] == 0.1
    assert two["algo"] == base["algo"]
    nstep_bc = _v("sac_demo_nstep_bc")
    assert nstep_bc.algo.nstep.enabled and nstep_bc.algo.bc.enabled
    assert OmegaConf.to_container(nstep_bc.algo.rewards) == OmegaConf.to_container(_v("sac_demo").algo.rewards)
    pre = _v("sac_demo_pretrain_10k_800")
    assert (pre.algo.pretrain_updates, pre.demo.initial) == (10000, 800)
    assert _v("sac_demo_no_pretrain").algo.pretrain_updates == 0
    assert _v("sac_demo_reset").algo.reset_to_demo == 0.1
    assert _v("sac_demo_sacfd_per").buffer.per.sacfd
    r = _v("sacr2_no_relabel").algo.rewards
    assert r.scheme == "sacr2" and r.relabel is False
    star = _v("sacr2_star_b10")
    assert star.algo.rewards.bonus == 10.0 and star.algo.nstep.enabled and star.algo.bc.enabled
    nodemo = _v("sacr2_no_demo")
    sac = _v("sac")
    assert nodemo.demo.source == sac.demo.source == "none"
    assert nodemo.algo.rewards.scheme == "sacr2" and sac.algo.rewards.scheme == "env"
    # SACR2 without demos is SAC plus relabelling, nothing else
    assert _algo_but(nodemo, "rewards.scheme", "name") == _algo_but(sac, "rewards.scheme", "name")
    assert nodemo.buffer == sac.buffer


def test_the_lead_is_the_screens_combination_at_the_papers_env_steps_with_evaluation():
    screen = _compose("+experiment=screen", "variant=rlpd_low_alpha_utd1_pretrain", "budget.updates=125000")
    base = _compose("+experiment=screen", "variant=rlpd_walltime_low_alpha")
    for name, task in (("lead", "ReachTarget-v1"), ("pick_lead", "PickCube-v1")):
        run = _compose(f"+experiment={name}", f"variant={run_variant(name)}")
        assert run.task.id == task and (run.eval.every, run.eval.episodes) == (10000, 50)
        # 5000 random steps, then 1 update per env step to the paper's 261k
        assert _end(run) == 261000
        assert _algo_but(run) == _algo_but(screen)
    # the combination: the base at 1 update per env step, with 3000 pre-training updates
    assert (screen.algo.updates_per_round, screen.algo.pretrain_updates) == (32, 3000)
    assert _algo_but(screen, "updates_per_round", "pretrain_updates") == _algo_but(base, "updates_per_round",
                                                                                    "pretrain_updates")


def test_the_held_demo_runs_are_maniskills_setting_with_only_the_demos_held():
    held = _compose("+experiment=pick_rlpd_ms_hold", "variant=rlpd_walltime_low_alpha")
    ref = _compose("+experiment=pick_rlpd_ms", "variant=rlpd_walltime_low_alpha")
    assert held.demo.hold is True and ref.demo.hold is False and held.task.end_on_success is False
    for node in ("algo", "task", "eval", "budget", "buffer"):
        assert OmegaConf.to_container(held[node]) == OmegaConf.to_container(ref[node]), node
    assert {**OmegaConf.to_container(held.demo), "hold": False} == OmegaConf.to_container(ref.demo)
    assert held.hydra.sweep.dir != ref.hydra.sweep.dir  # its runs never share a folder with the reference's


def test_each_pilot_runs_sac_demo_star_and_rlpd_from_001_on_its_task_to_its_budget_with_evaluation():
    # the insertion's pilot stops at the grasp's 261k: its 500k would outlast a machine (its config)
    for name, task, rlpd_end in (("stack_pilot", "StackCube-v1", 500000), ("peg_pilot", "PegInsertionSide-v1", 261000)):
        for variant in ("sac_demo_star", "rlpd_walltime_low_alpha"):
            run = _compose(f"+experiment={name}", f"variant={variant}")
            ref = _compose("+experiment=pick", f"variant={variant}") if variant == "sac_demo_star" else \
                _compose("+experiment=pick_rlpd", f"variant={variant}")
            assert run.task.id == task and run.demo.source == "planner" and run.demo.count == 1000
            assert (run.eval.every, run.eval.episodes) == (10000, 50)
            assert _algo_but(run) == _algo_but(ref)  # the learner as the grasp's study runs it
            assert _end(run) == (rlpd_end if variant != "sac_demo_star" else rlpd_end - 4000)  # its 1000 random steps


def test_the_stacks_study_runs_rlpd_and_the_lead_to_261k_and_reuses_the_pilots_seeds_where_its_budget_changes_nothing():
    for variant in ("rlpd_walltime_low_alpha", "rlpd_low_alpha_utd1_pretrain"):
        run = _compose("+experiment=stack", f"variant={variant}")
        assert run.task.id == "StackCube-v1" and (run.eval.every, run.eval.episodes) == (10000, 50)
        assert _end(run) == 261000
    study = _compose("+experiment=stack", "variant=rlpd_walltime_low_alpha")
    pilot = _compose("+experiment=stack_pilot", "variant=rlpd_walltime_low_alpha")
    # the pilot's seed 0 stands as the study's only because no schedule reads RLPD's budget (PER's beta would)
    assert _algo_but(study) == _algo_but(pilot) and study.buffer.per.enabled is False
    assert (study.task, study.demo, study.buffer) == (pilot.task, pilot.demo, pilot.buffer)
    assert _compose("+experiment=stack_pilot", "variant=sac_demo_star").buffer.per.enabled is True


def run_variant(name: str) -> str:
    return _compose(f"+experiment={name}").hydra.sweeper.params.variant


def test_the_value_floor_extension_is_sac_demo_star_with_the_floor_on_both_demo_sets():
    for exp, fast in (("value_floor", False), ("value_floor_fast", True)):
        run = _compose(f"+experiment={exp}", "variant=sac_demo_star_floor")
        star = _compose(f"+experiment={'sota_fast' if fast else 'sota'}", "variant=sac_demo_star")
        assert run.algo.value_floor is True and star.algo.value_floor is False
        assert (run.demo.planner.goal_depth is not None) == fast
        assert OmegaConf.to_container(run.demo) == OmegaConf.to_container(star.demo)
        assert _algo_but(run, "value_floor") == _algo_but(star, "value_floor")
        assert run.algo.rewards.scheme == "env"  # no bonus: the rewards stay the task's


def test_the_ceiling_intervention_is_fig_2s_sac_demo_with_targets_capped_at_the_success_reward():
    run = _compose("+experiment=pretrain_ceiling", "variant=sac_demo_ceiling")
    ref = _compose("+experiment=ablation", "variant=sac_demo")
    assert run.algo.value_ceiling == run.task.success_reward == 100 and ref.algo.value_ceiling is None
    assert run.algo.pretrain_updates == 3000    # pre-training kept: the cap is the only change
    assert _algo_but(run, "value_ceiling") == _algo_but(ref, "value_ceiling")
    assert OmegaConf.to_container(run.demo) == OmegaConf.to_container(ref.demo)
    assert run.buffer == ref.buffer
    assert run.hydra.sweep.dir == "multirun/pretrain_ceiling"


@pytest.mark.parametrize("capped, ref", [("sac_demo_ceiling", "sac_demo"), ("sacr2_star_b1_ceiling", "sacr2_star_b1")])
def test_the_pick_studys_ceilings_cap_its_variants_at_the_picks_success_reward_and_change_nothing_else(capped, ref):
    run, base = (_compose("+experiment=pick", f"variant={v}") for v in (capped, ref))
    assert run.algo.value_ceiling == run.task.success_reward == 100 and base.algo.value_ceiling is None
    assert _algo_but(run, "value_ceiling") == _algo_but(base, "value_ceiling")
    assert (run.task, run.demo, run.buffer, run.budget) == (base.task, base.demo, base.buffer, base.budget)


def test_smoke_budget_shrinks_a_variants_demo_set():
    cfg = _compose("variant=sac_demo_pretrain_20k_2000", "budget=smoke")
    assert (cfg.demo.count, cfg.demo.initial) == (60, 20)
