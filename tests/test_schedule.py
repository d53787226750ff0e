"""The schedule read backwards (sacr2.schedule.updates_at), on hand-worked cases; against a real
run's own update count in tests/test_cli.py."""
import numpy as np

from sacr2.schedule import schedule_of, updates_at


def test_paper_schedule_one_env():
    # paper sec. 5: 1000 random steps, 3000 pre-training updates, then 1 update per 2 env steps.
    kw = dict(random_steps=1000, pretrain_updates=3000, k=2, u=1, num_envs=1, budget=130000)
    t = [1, 1000, 1001, 1002, 1003, 1100, 1_000_000]
    # an episode ending at t was logged before that step's updates: 3000 + (t - 1 - 1000) // 2
    assert updates_at(t, **kw).tolist() == [0, 0, 3000, 3000, 3001, 3049, 133000]


def test_rlpd_walltime_schedule_eight_envs():
    # RLPD wall-time: 5000 random steps, then 16 updates per 32 env steps, in steps of 8 envs
    kw = dict(random_steps=5000, pretrain_updates=0, k=32, u=16, num_envs=8)
    assert updates_at([5000, 5008, 5032, 5040, 5072, 5136], **kw).tolist() == [0, 0, 0, 16, 32, 64]


def test_random_phase_ends_on_a_whole_collector_step():
    # 100 random steps with 8 envs take 13 steps: the online phase starts at 104
    kw = dict(random_steps=100, pretrain_updates=10, k=1, u=16, num_envs=8)
    assert updates_at([104, 112, 120], **kw).tolist() == [0, 10, 10 + 16 * 8]


def test_schedule_of_reads_a_config_and_scales_the_warm_up():
    flat = {"algo.random_steps": 1000, "algo.pretrain_updates": 3000, "algo.env_steps_per_update": 2,
            "algo.updates_per_round": 1, "budget.updates": 300, "budget.warmup_scale": 0.1}
    assert schedule_of(flat) == {"random_steps": 100, "pretrain_updates": 300, "k": 2, "u": 1,
                                 "num_envs": 1, "budget": 300}
    assert updates_at(np.array([100, 101, 10_000]), **schedule_of(flat)).tolist() == [0, 300, 600]
