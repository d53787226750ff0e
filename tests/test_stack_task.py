"""task=stack: ManiSkill's own StackCube-v1 as registered, its motion-planned demos (a few, in the
real simulator, replayed by ManiSkill's tool), and the demo pipeline's bad input on it."""
from __future__ import annotations

import logging

import pytest

import sacr2.demos.request as request_module
from sacr2.demos import DemoFileError, obtain_demos
from task_suite import at_least, check_registered_values, compose_task, planned_demos, replayed
from tasks.stack_demo import StackScript

N_DEMOS = 3


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    return planned_demos(tmp_path_factory, "stack", N_DEMOS)


def test_stack_config_states_maniskills_registration():
    check_registered_values(compose_task("stack").task, horizon=50, robot="panda")


def test_planned_stack_demos_replay_to_success_in_maniskills_tool(demo_file):
    assert replayed(demo_file) >= at_least(0.95, N_DEMOS)


def test_obtaining_planned_demos_resolves_the_task_once(demo_file, monkeypatch):
    """One way through: the demo script is looked up once, and a file that matches its key is
    loaded without planning."""
    cfg = compose_task("stack", f"demo.count={N_DEMOS}", f"demo.path={demo_file}")
    calls = []
    real = request_module.demo_script
    monkeypatch.setattr(request_module, "demo_script", lambda env_id: calls.append(env_id) or real(env_id))
    monkeypatch.setattr("sacr2.demos.generate.record", lambda *a, **k: pytest.fail("planned again"))
    demos = obtain_demos(cfg.demo, cfg.task)
    assert len(demos) == N_DEMOS and all(d.success for d in demos)
    assert calls == ["StackCube-v1"]


def test_a_stack_file_given_for_the_peg_names_both_env_ids_in_one_line(demo_file, monkeypatch):
    peg = compose_task("peg", "demo=file", f"demo.path={demo_file}")
    # refused from the file's json, before any env is built for it
    monkeypatch.setattr("sacr2.envs.make_env", lambda *a, **k: pytest.fail("an env was built"))
    with pytest.raises(DemoFileError) as err:
        obtain_demos(peg.demo, peg.task)
    msg = str(err.value)
    assert "\n" not in msg and "StackCube-v1" in msg and "PegInsertionSide-v1" in msg and str(demo_file) in msg


def test_planner_failures_are_counted_and_a_short_file_says_how_many_it_got(tmp_path, monkeypatch, caplog):
    failed = []
    real = StackScript.plan

    def plan_every_other(self, base, q):
        failed.append(len(failed) % 2 == 0)
        return None if failed[-1] else real(self, base, q)

    monkeypatch.setattr(StackScript, "plan", plan_every_other)
    cfg = compose_task("stack", "demo.count=2", "demo.max_attempts=2", f"demo.path={tmp_path / 'short.h5'}")
    with caplog.at_level(logging.WARNING, logger="sacr2.demos"):
        demos = obtain_demos(cfg.demo, cfg.task)
    assert len(demos) == 1
    assert any("made 1 of the demo.count=2" in r.getMessage() and "1 plan failures" in r.getMessage()
               for r in caplog.records), [r.getMessage() for r in caplog.records]
