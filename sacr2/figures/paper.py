"""The paper's figures (sections 6 and the appendix), as selections of variants by config.

A member of a panel is a set of config values (``algo.rewards.scheme: sacr2``, ...): every
variant whose config has them is drawn, so the figures follow what was run, not preset names
(``algo=sac_demo algo.nstep.enabled=true algo.bc.enabled=true`` *is* SAC+Demo*). Keys a member
does not name are free (budget, L2, ...); when several variants match one member, the overrides
that tell them apart are added to its name.

The appendix figure's four panels are not named in the paper's text; we take the ablations that
section 6 says were repeated on SAC+Demo* (buffers, prioritised replay, reset to demonstrations,
and the more drastic pre-training: 20000 updates on 2000 demonstrations).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import pandas as pd

from .curves import plot_panels, variant_curve, variant_eval_curve, variant_updates_curve
from .learners import learners_markdown, learners_table, plot_cost
from .lengths import variant_length_curve
from .runs import FiguresError, Run, Variant, group_runs, label_variants, load_runs, matches
from .summary import aggregate_table, summary_markdown, summary_table

REPO_ROOT = Path(__file__).resolve().parents[2]


def _demos(v) -> bool:
    return v not in (None, "none")


def _positive(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0


def _unset_or_false(v) -> bool:
    return v is None or v is False


# The paper's task, the reach (tasks/reach.py); the pick (task=pick) has a figure of its own.
# The paper's setting (an episode ends at its success): every record made before the key reads so.
REACH = {"task.id": "ReachTarget-v1", "task.end_on_success": True}
PICK = {"task.id": "PickCube-v1", "task.end_on_success": True}
STACK = {"task.id": "StackCube-v1", "task.end_on_success": True}
PEG = {"task.id": "PegInsertionSide-v1", "task.end_on_success": True}
# SAC+Demo (paper sec. 5): demos in one buffer, PER, 3000 pre-training updates on 200 demos. The
# 200 is not matched: budget=smoke shrinks it (to 20), and the budget is free; the pre-training
# ablations, which set other counts, name theirs.
SAC_DEMO = {**REACH, "demo.source": _demos, "algo.rewards.scheme": "env", "buffer.kind": "one", "buffer.per.enabled": True,
            "buffer.per.sacfd": False, "algo.pretrain_updates": 3000, "algo.reset_to_demo": 0.0,
            "algo.nstep.enabled": False, "algo.bc.enabled": False,
            # Without the extension's value floor and the fig. 2 intervention's ceiling (docs/results.md),
            # with the entropy term in the target (eq. 3; docs/learners.md's test turns it off): a
            # record made before those keys reads as these values (sacr2.keys, ``older``).
            "algo.value_floor": False, "algo.value_ceiling": None, "algo.entropy_backup": True,
            "algo.layer_norm": False}
SAC_DEMO_STAR = {**SAC_DEMO, "algo.nstep.enabled": True, "algo.bc.enabled": True}
SACR2 = {**SAC_DEMO, "algo.rewards.scheme": "sacr2"}
SACR2_STAR = {**SAC_DEMO_STAR, "algo.rewards.scheme": "sacr2"}
# demo=planner_fast: the SACR2 horizon study's demos timed like the agent (docs/horizon.md)
FAST_DEMOS = {"demo.planner.goal_depth": _positive}
DEFAULT_DEMOS = {"demo.planner.goal_depth": None}  # demo=planner's; a config without demo.planner reads as None too
# The paper's own figures draw the default demos with N their mean length (paper sec. 4), so that
# drawn from every record (the notebook's default) they leave out the horizon study's runs.
PAPER_DEMOS = {**DEFAULT_DEMOS, "algo.rewards.horizon": "auto"}
# The interventions' cap on the critic's targets: the success reward, the most a return can pay
# (conf/variant/*_ceiling.yaml); not in the paper.
CAPPED = {"algo.value_ceiling": 100.0}
NO_DEMO = {**REACH, "demo.source": "none", "algo.nstep.enabled": False, "algo.bc.enabled": False,
           "algo.value_floor": False, "algo.value_ceiling": None}
# RLPD's wall-time config (variant=rlpd_walltime): symmetric sampling, a LayerNorm ensemble with the
# actor on the members' mean, 16 updates per 32 env steps; not the paper's, beside its learners.
RLPD_WALLTIME = {"demo.source": _demos, "buffer.kind": "two", "buffer.demo_fraction": 0.5, "buffer.per.enabled": False,
                 "algo.critics": 2, "algo.layer_norm": True, "algo.actor_q": "mean", "algo.entropy_backup": False,
                 "algo.env_steps_per_update": 32, "algo.updates_per_round": 16, "algo.nstep.enabled": False,
                 "algo.bc.enabled": False, "algo.value_ceiling": None, **DEFAULT_DEMOS}
NO_DEMO_N = 13  # conf/algo/sac.yaml's horizon_no_demo: N without demos, the default demos' mean length
PAPER_NO_DEMO = {**NO_DEMO, "algo.rewards.horizon_no_demo": NO_DEMO_N}


@dataclass(frozen=True)
class Member:
    name: str
    match: dict


@dataclass(frozen=True)
class Panel:
    title: str
    members: tuple[Member, ...]
    # "success" against env steps; "length": the median length of the successes (.lengths);
    # "updates": success against gradient updates (sacr2.schedule); "eval": the evaluations'
    # success_once against env steps (eval.csv), as ManiSkill draws its curves
    kind: str = "success"
    # a member's name: the panel then gets a learners table (.learners), each member against this one
    reference: str | None = None


@dataclass(frozen=True)
class PaperFigure:
    name: str
    title: str
    panels: tuple[Panel, ...]
    ncols: int | None = None   # panels per row (default: 2)


def _ablations(base: dict, star: str, pretrain: tuple[int, int]) -> list[Panel]:
    b = Member(f"SAC+Demo{star}", base)
    return [
        Panel("One vs two buffers", (b, Member(f"SAC+Demo{star}, two buffers", {**base, "buffer.kind": "two"}))),
        Panel("Prioritised replay", (b, Member(f"SAC+Demo{star}, SACfD PER", {**base, "buffer.per.sacfd": True}),
                                     Member(f"SAC+Demo{star}, uniform replay", {**base, "buffer.per.enabled": False}))),
        Panel("Reset to demonstrations", (b, Member(f"SAC+Demo{star}, reset to demos",
                                                    {**base, "algo.reset_to_demo": _positive}))),
        Panel("Pre-training", (Member(f"SAC+Demo{star}, no pre-training", {**base, "algo.pretrain_updates": 0}), b,
                               Member(f"SAC+Demo{star}, {pretrain[0]} updates on {pretrain[1]} demos",
                                      {**base, "algo.pretrain_updates": pretrain[0], "demo.initial": pretrain[1]}))),
    ]


def _horizon_panels() -> list[Panel]:
    """Each demo set's SAC+Demo* and SACR2* bonuses: success rate, then the length of the successes."""
    panels = []
    # the fast demos' members say so in their names, so that the summary table's rows tell them apart
    for demos, which, tag in (("default demos (mean 12.6 steps)", DEFAULT_DEMOS, ""),
                              ("demos timed like the agent (mean 8.6 steps)", FAST_DEMOS, ", fast demos")):
        star = {**SAC_DEMO_STAR, **which}
        r2 = {**SACR2_STAR, **which, "algo.rewards.relabel": True, "algo.rewards.horizon": "auto"}
        members = (Member(f"SAC+Demo*{tag}", star),
                   *(Member(f"SACR2*, b = {b:g}{tag}", {**r2, "algo.rewards.bonus": b, "demo.count": 1000})
                     for b in (1.0, 5.0, 10.0)),
                   Member(f"SACR2*, b = R/(N-1){tag}", {**r2, "algo.rewards.bonus": "auto", "demo.count": 1000}),
                   Member(f"SACR2*, b = 5, 3400 demos{tag}", {**r2, "algo.rewards.bonus": 5.0, "demo.count": 3400}),
                   Member(f"SACR2*, b = 5, N = 9{tag}", {**r2, "algo.rewards.bonus": 5.0, "algo.rewards.horizon": 9}),
                   Member(f"SAC+Demo*, value floor (extension){tag}", {**star, "algo.value_floor": True}))
        panels += [Panel(f"Success, {demos}", members), Panel(f"Success length, {demos}", members, "length")]
    r2 = {**NO_DEMO, "algo.rewards.scheme": "sacr2", "algo.rewards.relabel": True}
    members = (Member("SAC", {**NO_DEMO, "algo.rewards.scheme": "env"}),
               Member(f"SACR2, N = {NO_DEMO_N}, b = R/(N-1)", {**r2, **PAPER_NO_DEMO, "algo.rewards.bonus": "auto"}),
               Member("SACR2, N = 9, b = R/(N-1)", {**r2, "algo.rewards.horizon_no_demo": 9, "algo.rewards.bonus": "auto"}),
               Member("SACR2, N = 9, b = 1", {**r2, "algo.rewards.horizon_no_demo": 9, "algo.rewards.bonus": 1.0}))
    return panels + [Panel("Success, no demos", members), Panel("Success length, no demos", members, "length")]


def _losses_and_sacr2(demos: dict) -> list[Panel]:
    """Paper fig. 2's bottom row, on the demos that ``demos`` selects."""
    base, sacr2 = {**SAC_DEMO, **demos}, {**SACR2, **demos, "algo.rewards.bonus": "auto"}
    return [
        Panel("Loss functions", (Member("SAC+Demo", base),
                                 Member("SAC+Demo +L_n", {**base, "algo.nstep.enabled": True}),
                                 Member("SAC+Demo +L_BC", {**base, "algo.bc.enabled": True}),
                                 Member("SAC+Demo +L_n +L_BC", {**SAC_DEMO_STAR, **demos}))),
        Panel("SACR2", (Member("SAC+Demo", base),
                        Member("SACR2", {**sacr2, "algo.rewards.relabel": True}),
                        Member("SACR2 no relabel", {**sacr2, "algo.rewards.relabel": False}))),
    ]


def _sacr2_star(name: str, bonus: float | str, relabel: bool = True) -> Member:
    """SACR2* on the paper's demos, with bonus b (``"auto"``: R/(N-1), paper sec. 4)."""
    return Member(name, {**SACR2_STAR, **PAPER_DEMOS, "algo.rewards.bonus": bonus, "algo.rewards.relabel": relabel})


def _learner_panels(task: dict, where: str) -> list[Panel]:
    """Which learner to use with demos, on one task: SAC+Demo* (the reference), its value floor, and
    RLPD's wall-time config without and with the floor (+experiment=rlpd, pick_rlpd), and without
    the floor with its temperature starting at 0.01 instead of ManiSkill's 1.0 (docs/learners.md, why
    RLPD starts late). Success against env steps, the length of the successes, and success against
    gradient updates."""
    star = {**SAC_DEMO_STAR, **PAPER_DEMOS, **task}
    rlpd = {**RLPD_WALLTIME, **task, "algo.init_alpha": 1.0}
    members = (Member(f"SAC+Demo*, {where}", {**star, "algo.value_floor": False}),
               Member(f"SAC+Demo*, value floor, {where}", {**star, "algo.value_floor": True}),
               Member(f"RLPD (wall-time), {where}", {**rlpd, "algo.value_floor": False}),
               Member(f"RLPD (wall-time), value floor, {where}", {**rlpd, "algo.value_floor": True}),
               Member(f"RLPD (wall-time), alpha from 0.01, {where}",
                      {**rlpd, "algo.value_floor": False, "algo.init_alpha": 0.01}))
    return [Panel(f"Success, {where}", members, reference=members[0].name),
            Panel(f"Success length, {where}", members, "length"),
            Panel(f"Success against updates, {where}", members, "updates")]


def _screen_panels() -> list[Panel]:
    """The lead-learner screen on the grasp (+experiment=screen; docs/learners.md): RLPD with its
    temperature from 0.01, each change alone and the best two combined, the probes of L_n and
    L_BC, SAC+Demo* with RLPD's critics, and SAC+Demo* itself. The reference is the screen's base.
    Success against env steps, and against updates."""
    base = {**RLPD_WALLTIME, **PICK, "algo.init_alpha": 0.01, "algo.value_floor": False, "algo.random_steps": 5000,
            "algo.pretrain_updates": 0}
    star = {**SAC_DEMO_STAR, **PAPER_DEMOS, **PICK}
    nstep = {"algo.nstep.enabled": True, "algo.nstep.n": 5, "algo.nstep.demos_only": False}  # the paper's L_n
    bc = {"algo.bc.enabled": True, "algo.bc.weight": 2.0}  # the paper's L_BC
    members = (Member("RLPD, alpha from 0.01 (the base)", base),
               Member("+ value floor", {**base, "algo.value_floor": True}),
               Member("+ L_n", {**base, **nstep}),
               Member("+ L_n on the demos only", {**base, **nstep, "algo.nstep.demos_only": True}),
               Member("+ L_n, n = 2", {**base, **nstep, "algo.nstep.n": 2}),
               Member("+ L_BC", {**base, **bc}),
               Member("+ L_BC, lambda_BC = 0.02", {**base, **bc, "algo.bc.weight": 0.02}),
               Member("+ 1000 random steps", {**base, "algo.random_steps": 1000}),
               Member("+ 3000 pre-training updates", {**base, "algo.pretrain_updates": 3000}),
               Member("+ 1 update per env step", {**base, "algo.updates_per_round": 32}),
               Member("+ 1 update per env step + pre-training",
                      {**base, "algo.updates_per_round": 32, "algo.pretrain_updates": 3000}),
               Member("SAC+Demo*", star),
               Member("SAC+Demo*, RLPD's LayerNorm critics", {**star, "algo.layer_norm": True}))
    return [Panel("Success, the grasp", members, reference=members[0].name),
            Panel("Success against updates, the grasp", members, "updates")]


def _task_panels() -> list[Panel]:
    """Which learner on each of the four tasks (docs/tasks.md, docs/learners.md): SAC+Demo* (the
    paper's best, the reference), its value floor (the reach's fastest before the lead), RLPD with
    its temperature from 0.01 (variant=rlpd_walltime_low_alpha) and the screen's lead, the same at
    1 update per env step with 3000 pre-training updates (variant=rlpd_low_alpha_utd1_pretrain).
    One panel per task, success against env steps; each panel gets its learners table."""
    rlpd = {**RLPD_WALLTIME, "algo.init_alpha": 0.01, "algo.value_floor": False, "algo.random_steps": 5000}
    panels = []
    for task, where in ((REACH, "reach"), (PICK, "grasp"), (STACK, "stack"), (PEG, "insertion")):
        star = {**SAC_DEMO_STAR, **PAPER_DEMOS, **task}
        members = (Member(f"SAC+Demo*, {where}", {**star, "algo.value_floor": False}),
                   Member(f"SAC+Demo*, value floor, {where}", {**star, "algo.value_floor": True}),
                   Member(f"RLPD, alpha from 0.01, {where}", {**rlpd, **task, "algo.updates_per_round": 16,
                                                              "algo.pretrain_updates": 0}),
                   Member(f"the lead (RLPD from 0.01, 1 update per env step, pre-training), {where}",
                          {**rlpd, **task, "algo.updates_per_round": 32, "algo.pretrain_updates": 3000}))
        panels.append(Panel(f"Success, the {where}", members, reference=members[0].name))
    return panels


def _maniskill_panels() -> list[Panel]:
    """RLPD on the grasp in the paper's setting and in ManiSkill's (+experiment=pick_rlpd_ms and
    pick_rlpd_ms_hold beside pick_rlpd and its alpha-from-0.01 runs; docs/learners.md, ManiSkill's
    setting): one switch at a time from the reference, the wall-time config as written in ManiSkill's
    setting. Training success for all; the evaluations' success_once for the runs that logged them."""
    rlpd = {**RLPD_WALLTIME, **PICK, "algo.value_floor": False, "algo.pretrain_updates": 0,
            "algo.random_steps": 5000}
    ms = {**rlpd, "task.end_on_success": False, "demo.hold": _unset_or_false}
    cold = {"algo.init_alpha": 0.01}
    members = (Member("RLPD (wall-time), ManiSkill's setting", {**ms, "algo.init_alpha": 1.0}),
               Member("RLPD (wall-time), alpha from 0.01, ManiSkill's setting", {**ms, **cold}),
               Member("RLPD (wall-time), 10 critics (train_ms3.py's), ManiSkill's setting",
                      {**ms, "algo.init_alpha": 1.0, "algo.critics": 10, "algo.target_subset": 2}),
               Member("RLPD (wall-time), alpha from 0.01, held demos, ManiSkill's setting",
                      {**ms, **cold, "demo.hold": True}),
               Member("RLPD (wall-time), the paper's setting", {**rlpd, "algo.init_alpha": 1.0}),
               Member("RLPD (wall-time), alpha from 0.01, the paper's setting", {**rlpd, **cold}))
    return [Panel("Training success, the grasp", members, reference=members[0].name),
            Panel("Evaluation, the grasp", members[:4], "eval")]


def _pick_members() -> tuple[Member, ...]:
    """conf/experiment/pick.yaml's variants (SACR2's b = 1, as the horizon study concludes);
    SACR2* at b = 0.5, below that neutral bonus: the test of why b = 1 keeps the demos' pace;
    SAC+Demo and SACR2* (b = 1) with their critic targets capped at the pick's success reward: the
    tests of whether a runaway critic is why they do not learn the grasp, or learn it late (docs/pick.md);
    and SAC+Demo* with the value floor (+experiment=pick_floor), whether the extension transfers.
    RLPD is drawn beside these in the figure ``rlpd``."""
    sacr2 = {**PAPER_DEMOS, **PICK, "algo.rewards.relabel": True}
    return (Member("SAC", {**NO_DEMO, **PICK, "algo.rewards.scheme": "env"}),
            Member("SAC+Demo", {**SAC_DEMO, **PAPER_DEMOS, **PICK}),
            Member("SAC+Demo, Q targets <= 100", {**SAC_DEMO, **PAPER_DEMOS, **PICK, **CAPPED}),
            Member("SAC+Demo*", {**SAC_DEMO_STAR, **PAPER_DEMOS, **PICK}),
            Member("SAC+Demo*, value floor (extension)",
                   {**SAC_DEMO_STAR, **PAPER_DEMOS, **PICK, "algo.value_floor": True}),
            Member("SACR2, b = 1", {**SACR2, **sacr2, "algo.rewards.bonus": 1.0}),
            *(Member(f"SACR2*, b = {b:g}", {**SACR2_STAR, **sacr2, "algo.rewards.bonus": b}) for b in (1.0, 0.5)),
            Member("SACR2*, b = 1, Q targets <= 100",
                   {**SACR2_STAR, **sacr2, "algo.rewards.bonus": 1.0, **CAPPED}))


def _with_lengths(panels: list[Panel], where: str) -> list[Panel]:
    """Each panel twice: its success rate, then the length of its successes (where SACR2 dawdles)."""
    return [q for p in panels for q in (Panel(f"{p.title}, {where}", p.members),
                                        Panel(f"Success length, {p.title}", p.members, "length"))]


FIGURES: dict[str, PaperFigure] = {f.name: f for f in [
    PaperFigure("ablation", "Ablations on SAC+Demo (paper fig. 2)",
                tuple(_ablations({**SAC_DEMO, **PAPER_DEMOS}, "", (10000, 800)) + _losses_and_sacr2(PAPER_DEMOS))),
    PaperFigure("sota", "SAC+Demo* vs SACR2* (paper fig. 3)", (
        Panel("Best configurations", (Member("SAC+Demo*", {**SAC_DEMO_STAR, **PAPER_DEMOS}),
                                       _sacr2_star("SACR2*, b = 5", 5.0), _sacr2_star("SACR2*, b = 10", 10.0),
                                       _sacr2_star("SACR2*, b = 5, no relabel", 5.0, relabel=False),
                                       _sacr2_star("SACR2*, b = 10, no relabel", 10.0, relabel=False),
                                       _sacr2_star("SACR2*, b = R/(N-1)", "auto"))),)),
    PaperFigure("nodemo", "Learning without demonstrations: SAC vs SACR2 (paper fig. 4)", (
        Panel("No demonstrations", (Member("SAC", {**NO_DEMO, "algo.rewards.scheme": "env"}),
                                    Member("SACR2", {**PAPER_NO_DEMO, "algo.rewards.scheme": "sacr2",
                                                     "algo.rewards.bonus": "auto"}))),)),
    PaperFigure("ablation_star", "Ablations on SAC+Demo* (paper appendix, fig. 5)",
                tuple(_ablations({**SAC_DEMO_STAR, **PAPER_DEMOS}, "*", (20000, 2000)))),
    # Not paper figures: the SACR2 horizon study (docs/horizon.md).
    PaperFigure("horizon", "SACR2's bonus and horizon against the demos' speed (docs/horizon.md)",
                tuple(_horizon_panels())),
    PaperFigure("ablation_fast", "Loss functions and SACR2 on demos timed like the agent (paper fig. 2; "
                "docs/horizon.md)", tuple(_with_lengths(_losses_and_sacr2(FAST_DEMOS), "demos timed like the agent"))),
    # Not a paper figure: the intervention that tests why pre-training slows fig. 2's SAC+Demo
    # (docs/results.md): its critic targets capped at the reach's success reward, 100.
    PaperFigure("pretrain_ceiling", "Pre-training with the critic targets capped at the success reward "
                "(docs/results.md, fig. 2)", tuple(_with_lengths([Panel("Pre-training", (
                    Member("SAC+Demo, no pre-training", {**SAC_DEMO, **PAPER_DEMOS, "algo.pretrain_updates": 0}),
                    Member("SAC+Demo", {**SAC_DEMO, **PAPER_DEMOS}),
                    Member("SAC+Demo, Q targets <= 100",
                           {**SAC_DEMO, **PAPER_DEMOS, **CAPPED})))], "default demos"))),
    # Not a paper figure: the paper's question on a second task (+experiment=pick, README).
    # Not a paper figure: which learner to use with demos, on both tasks (+experiment=rlpd, pick_rlpd;
    # README, which learner). A row per task.
    PaperFigure("rlpd", "Which learner with demos: SAC+Demo*, the value floor and RLPD (README, which learner)",
                tuple(_learner_panels(REACH, "reach") + _learner_panels(PICK, "pick")), ncols=3),
    # Not a paper figure: which of the paper's mechanisms and RLPD's settings close the gap between
    # the two tasks' best learners (+experiment=screen; docs/learners.md, the lead-learner screen).
    PaperFigure("screen", "The lead-learner screen on the grasp: RLPD from alpha 0.01, one change at a time",
                tuple(_screen_panels())),
    # Not a paper figure: which learner on each task (docs/tasks.md; README, which learner).
    PaperFigure("tasks", "Which learner on each task: SAC+Demo*, its value floor, RLPD from alpha 0.01 "
                "and the lead",
                tuple(_task_panels())),
    # Not a paper figure: RLPD in ManiSkill's own setting against the paper's (+experiment=pick_rlpd_ms;
    # docs/learners.md, ManiSkill's setting).
    PaperFigure("pick_rlpd_ms", "RLPD on the grasp in ManiSkill's setting (episodes run on, deterministic "
                "evaluation) and in the paper's", tuple(_maniskill_panels())),
    PaperFigure("pick", "SAC, SAC+Demo(*) and SACR2(*) on ManiSkill's PickCube-v1 (README, the pick task)",
                tuple(_with_lengths([Panel("Pick", _pick_members())], "PickCube-v1"))),
]}

# What --paper draws: the paper's own figures (--figure NAME draws any of FIGURES).
PAPER_FIGURES = ("ablation", "sota", "nodemo", "ablation_star")


@dataclass
class FigureResult:
    name: str
    title: str
    png: Path
    variants: list[Variant]                         # every variant drawn, labelled with its display name
    panels: list[tuple[str, list[Variant]]]
    summary: pd.DataFrame
    markdown: str
    aggregate: pd.DataFrame
    files: dict[str, Path] = field(default_factory=dict)


def resolve(path: str | Path) -> Path:
    """A relative path that does not exist from here is taken from the repository root (the
    notebook runs in notebooks/)."""
    p = Path(path).expanduser()
    if p.is_absolute() or p.exists():
        return p
    return REPO_ROOT / p


def load(paths: str | Path | Sequence[str | Path], group_by: Sequence[str] | None = None, warn=print,
         missing_ok: bool = False) -> list[Variant]:
    """Variants of every run under ``paths`` (a path, an ``os.pathsep``-separated string, or a list).
    ``missing_ok``: a path that does not exist, or no runs at all, is a printed note, not an error
    (the notebook's default reads the committed records and ``multirun``, whichever are there)."""
    if isinstance(paths, (str, Path)):
        paths = [p for p in str(paths).split(os.pathsep) if p]
    paths = [resolve(p) for p in paths]
    if missing_ok:
        for p in (p for p in paths if not p.exists()):
            warn(f"note: {p}: no such folder; left out")
        paths = [p for p in paths if p.exists()] or paths[:1]
    try:
        variants = group_runs(load_runs(paths, warn=warn), group_by)
    except FiguresError as e:
        if not missing_ok or "malformed" in str(e):
            raise
        warn(f"note: {e}")
        return []
    for v in variants:
        warn(f"{v.label}: {len(v)} seed(s) ({', '.join(map(str, v.seeds))})")
    return variants


def select(variants: Sequence[Variant], panel: Panel) -> list[tuple[str, Variant]]:
    """(display name, variant) for each variant matching each member of the panel."""
    out: list[tuple[str, Variant]] = []
    for m in panel.members:
        hits = [v for v in variants if matches(v.flat, m.match)]
        if len(hits) > 1:
            copies = [Variant(v.key, v.runs) for v in hits]
            names = label_variants(copies, keep_algo=False)
            out += [(f"{m.name} ({n})", v) for n, v in zip(names, hits)]
        elif hits:
            out.append((m.name, hits[0]))
    seen: set[int] = set()
    return [(n, v) for n, v in out if not (id(v) in seen or seen.add(id(v)))]


def make_figure(variants: Sequence[Variant] | Sequence[Run], figure: str | PaperFigure, out: str | Path, *,
                window: int = 100, threshold: float = 0.9, points: int = 200, reps: int = 5000,
                write: bool = True, note=print) -> FigureResult | None:
    """Draw one paper figure from whichever of its variants were run (None, with a note, if none).
    Writes ``<name>.png``, ``<name>_summary.md/.csv`` and ``<name>_aggregate.csv`` into ``out``."""
    fig = FIGURES[figure] if isinstance(figure, str) else figure
    if variants and isinstance(variants[0], Run):
        variants = group_runs(variants)
    panels = [(p.title, select(variants, p)) for p in fig.panels]
    if not any(members for _, members in panels):
        wanted = list(dict.fromkeys(m.name for p in fig.panels for m in p.members))
        note(f"note: no runs for {fig.name} ({fig.title}); skipped. It draws {', '.join(wanted)}")
        return None
    drawn: dict[int, Variant] = {}
    for _, members in panels:
        for name, v in members:
            drawn.setdefault(id(v), Variant(v.key, v.runs, name))
    out = Path(out)

    def curve(kind: str, name: str, v: Variant):
        if kind == "length":
            return variant_length_curve(v, label=name)
        if kind == "updates":
            return variant_updates_curve(v, window, points, label=name)
        if kind == "eval":
            return variant_eval_curve(v, points, label=name)
        return variant_curve(v, window, points, label=name)

    curves = [(p.title, [curve(p.kind, name, v) for name, v in members]) for p, (_, members) in zip(fig.panels, panels)]
    png = plot_panels(curves, out / f"{fig.name}.png", window=window, title=fig.title,
                      kinds=[p.kind for p in fig.panels], ncols=fig.ncols)
    shown = list(drawn.values())
    table = summary_table(shown, window, threshold)
    md = summary_markdown(table, window, threshold, fig.title)
    agg = aggregate_table(shown, window, reps=reps)
    # a learners table for each panel that names a reference, when the reference was run
    tables = [(p.title, learners_table(members, p.reference, window, threshold, reps))
              for p, (_, members) in zip(fig.panels, panels)
              if p.reference is not None and p.reference in [n for n, _ in members]]
    learners = [learners_markdown(t, title, window, threshold) for title, t in tables]
    files = {"png": png}
    if learners:
        md = md + "\n" + "\n".join(learners)
        # sample efficiency against compute: env steps to the threshold against updates to it
        files["cost_png"] = plot_cost(tables, out / f"{fig.name}_cost.png", threshold)
    if write:
        files["summary_md"] = out / f"{fig.name}_summary.md"
        files["summary_md"].write_text(md)
        files["summary_csv"] = out / f"{fig.name}_summary.csv"
        table.to_csv(files["summary_csv"], index=False)
        files["aggregate_csv"] = out / f"{fig.name}_aggregate.csv"
        agg.to_csv(files["aggregate_csv"], index=False)
    empty = [title for title, members in panels if not members]
    if empty:
        note(f"note: {fig.name}: no runs for panel(s) {', '.join(empty)}")
    return FigureResult(fig.name, fig.title, png, shown, [(t, [v for _, v in m]) for t, m in panels],
                        table, md, agg, files)


def show(result: FigureResult | None) -> None:
    """Display a figure's PNG, summary and aggregate in a notebook (or print them elsewhere)."""
    if result is None:
        return
    try:
        from IPython.display import Image, Markdown, display
    except ImportError:  # pragma: no cover - outside IPython
        print(result.png)
        print(result.markdown)
        print(result.aggregate.to_string(index=False))
        return
    display(Image(filename=str(result.png)))
    display(Markdown(result.markdown))
    display(result.aggregate.round(3))
