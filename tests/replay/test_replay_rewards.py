"""Reward assignment: SACR2's demo bonus and relabelling positions (Algorithm 1), SQIL labels."""
from __future__ import annotations

import pytest
import torch

from sacr2.replay.rewards import RewardAssigner, default_bonus, mean_demo_length, sacr2_rewards, sqil_rewards

R = 100.0


def test_sacr2_demo_gets_bonus_except_the_final_transition(make_episode):
    ep = make_episode(5, terminated=True, is_demo=True, reward=[0, 0, 0, 0, R])
    torch.testing.assert_close(sacr2_rewards(ep, 5.0, 3), torch.tensor([5.0, 5.0, 5.0, 5.0, R]))


def test_sacr2_relabels_last_n_minus_one_non_final_transitions_of_a_success(make_episode):
    T, N, b = 10, 4, 7.0
    ep = make_episode(T, terminated=True, reward=[0.0] * (T - 1) + [R])
    expected = [0.0] * T
    for t in (6, 7, 8):  # the N-1 = 3 transitions before the final one (t = 9)
        expected[t] = b
    expected[9] = R
    torch.testing.assert_close(sacr2_rewards(ep, b, N), torch.tensor(expected))


def test_sacr2_leaves_failed_episodes_unchanged(make_episode):
    ep = make_episode(10, truncated=True, success=False, reward=[0.0] * 9 + [1.5])
    torch.testing.assert_close(sacr2_rewards(ep, 7.0, 4), ep.reward)


def test_sacr2_episode_shorter_than_n_relabels_all_non_final(make_episode):
    ep = make_episode(3, terminated=True, reward=[0.0, 0.0, R])
    torch.testing.assert_close(sacr2_rewards(ep, 2.0, 10), torch.tensor([2.0, 2.0, R]))
    one = make_episode(1, terminated=True, reward=[R])  # no non-final transition at all
    torch.testing.assert_close(sacr2_rewards(one, 2.0, 10), torch.tensor([R]))


def test_sacr2_without_relabelling_keeps_agent_rewards_but_not_demo_ones(make_episode):
    agent = make_episode(6, terminated=True, reward=[0.0] * 5 + [R])
    demo = make_episode(6, terminated=True, is_demo=True, reward=[0.0] * 5 + [R])
    torch.testing.assert_close(sacr2_rewards(agent, 5.0, 3, relabel=False), agent.reward)
    torch.testing.assert_close(sacr2_rewards(demo, 5.0, 3, relabel=False), torch.tensor([5.0] * 5 + [R]))


def test_sacr2_does_not_modify_the_episode(make_episode):
    ep = make_episode(4, terminated=True, is_demo=True, reward=[0, 0, 0, R])
    sacr2_rewards(ep, 5.0, 3)
    torch.testing.assert_close(ep.reward, torch.tensor([0, 0, 0, R]))


def test_sqil_labels(make_episode):
    demo = make_episode(4, terminated=True, is_demo=True, reward=[0, 0, 0, R])
    agent = make_episode(4, terminated=True, reward=[0, 0, 0, R])
    torch.testing.assert_close(sqil_rewards(demo), torch.ones(4))
    torch.testing.assert_close(sqil_rewards(agent), torch.zeros(4))


def test_default_bonus_and_horizon(make_episode):
    assert default_bonus(100.0, 21) == pytest.approx(5.0)
    assert mean_demo_length([make_episode(20), make_episode(23)]) == 22  # 21.5 rounds to even
    with pytest.raises(ValueError):
        default_bonus(100.0, 1)


def test_assigner_from_config(make_episode):
    demos = [make_episode(11, terminated=True, is_demo=True), make_episode(11, terminated=True, is_demo=True)]
    cfg = {"scheme": "sacr2", "bonus": "auto", "relabel": True, "horizon": "auto", "horizon_no_demo": 21}
    a = RewardAssigner.from_config(cfg, demos, R)
    assert (a.horizon, a.bonus) == (11, pytest.approx(10.0))
    b = RewardAssigner.from_config(cfg, [], R)  # no demos: the configured fallback N
    assert (b.horizon, b.bonus) == (21, pytest.approx(5.0))
    c = RewardAssigner.from_config({**cfg, "bonus": 2.5, "horizon": 6, "relabel": False}, demos, R)
    assert (c.horizon, c.bonus, c.relabel) == (6, 2.5, False)
    ep = make_episode(8, terminated=True, reward=[0.0] * 7 + [R])
    torch.testing.assert_close(RewardAssigner.from_config({"scheme": "env"}, [], R)(ep), ep.reward)
    torch.testing.assert_close(RewardAssigner.from_config({"scheme": "sqil"}, demos, R)(ep), torch.zeros(8))
    with pytest.raises(ValueError):
        RewardAssigner(scheme="her")


def _discounted(rewards, gamma: float = 0.99) -> float:
    return sum(gamma**t * float(r) for t, r in enumerate(rewards))


def test_a_relabelled_success_pays_more_the_slower_it_is_iff_b_exceeds_r_times_1_minus_gamma(make_episode):
    """The horizon study's incentive (docs/horizon.md, 'What the rewards say'): the discounted return
    of a relabelled success of L steps, G(L) = R + (b - R(1-gamma)) (1 - gamma^(L-1)) / (1 - gamma)
    for L <= N, is flat in L at b = R(1-gamma) = 1, grows with L up to N above it, falls below it."""
    N = 9

    def returns(b):
        return [_discounted(sacr2_rewards(make_episode(L, terminated=True, reward=[0.0] * (L - 1) + [R]), b, N))
                for L in range(1, 16)]

    flat, slow, fast = returns(1.0), returns(5.0), returns(0.5)
    assert flat[:N] == pytest.approx([100.0] * N)  # 1 * (1 - 0.99^(L-1)) / 0.01 + 0.99^(L-1) * 100 = 100
    # b = 5, by hand: 5 * (1 - 0.99^8) / 0.01 + 0.99^8 * 100 = 38.628 + 92.274 at L = N = 9
    assert slow[N - 1] == pytest.approx(130.902, abs=1e-3)
    assert max(range(15), key=slow.__getitem__) == N - 1  # the best success takes exactly N steps
    assert slow[N] == pytest.approx(0.99 * slow[N - 1])  # past N only the last N-1 are relabelled
    assert max(range(15), key=fast.__getitem__) == 0  # b < 1: the quickest success pays most
