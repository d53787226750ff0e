"""n-step targets against hand-computed values and a plain-Python loop reference."""
from __future__ import annotations

import pytest
import torch

from sacr2.transition import TRANSITION_FIELDS
from sacr2.replay.nstep import episode_transitions


def loop_reference(episode, rewards, gamma, n):
    """The definitions, one transition at a time."""
    T = len(episode)
    out = {"nstep_return": [], "nstep_obs": [], "nstep_discount": [], "discount": [], "mc_return": []}
    for t in range(T):
        whole = sum(gamma ** k * float(rewards[t + k]) for k in range(T - t))
        out["mc_return"].append(whole if episode.terminated else float("-inf"))
        terminal_t = episode.terminated and t == T - 1
        out["discount"].append(gamma * (0.0 if terminal_t else 1.0))
        ret, disc, k = 0.0, 1.0, 0
        while k < n and t + k < T:
            ret += disc * float(rewards[t + k])
            disc *= gamma
            k += 1
        hit_terminal = episode.terminated and t + k == T
        out["nstep_return"].append(ret)
        out["nstep_obs"].append(episode.next_obs[t + k - 1])
        out["nstep_discount"].append(0.0 if hit_terminal else disc)
    return out


def check_against_loop(episode, rewards, gamma, n):
    tr = episode_transitions(episode, rewards, gamma, n)
    ref = loop_reference(episode, rewards, gamma, n)
    assert set(tr) == set(TRANSITION_FIELDS)
    torch.testing.assert_close(tr["discount"], torch.tensor(ref["discount"]))
    torch.testing.assert_close(tr["nstep_return"], torch.tensor(ref["nstep_return"]))
    torch.testing.assert_close(tr["nstep_discount"], torch.tensor(ref["nstep_discount"]))
    torch.testing.assert_close(tr["nstep_obs"], torch.stack(ref["nstep_obs"]))
    torch.testing.assert_close(tr["mc_return"], torch.tensor(ref["mc_return"]))
    return tr


def test_terminal_episode_by_hand(make_episode):
    # T = 4, n = 3, gamma = 0.5, terminal at the last step, rewards 1 2 3 4
    ep = make_episode(4, terminated=True, reward=[1.0, 2.0, 3.0, 4.0])
    tr = check_against_loop(ep, ep.reward, 0.5, 3)
    torch.testing.assert_close(tr["nstep_return"], torch.tensor([1 + 1 + 0.75, 2 + 1.5 + 1, 3 + 2, 4.0]))
    # t=0 bootstraps 3 steps ahead; t>=1 reach the terminal step: no bootstrap
    torch.testing.assert_close(tr["nstep_discount"], torch.tensor([0.125, 0.0, 0.0, 0.0]))
    torch.testing.assert_close(tr["discount"], torch.tensor([0.5, 0.5, 0.5, 0.0]))
    torch.testing.assert_close(tr["nstep_obs"], ep.next_obs[[2, 3, 3, 3]])
    assert tr["is_demo"].dtype == torch.bool and not tr["is_demo"].any()
    # the whole return to go: 1 + 0.5*2 + 0.25*3 + 0.125*4 = 3.25, then 2 + 1.5 + 1 = 4.5, 3 + 2 = 5, 4
    torch.testing.assert_close(tr["mc_return"], torch.tensor([3.25, 4.5, 5.0, 4.0]))


def test_truncated_episode_bootstraps_through_the_time_limit(make_episode):
    ep = make_episode(4, truncated=True, reward=[1.0, 2.0, 3.0, 4.0])
    tr = check_against_loop(ep, ep.reward, 0.5, 3)
    torch.testing.assert_close(tr["discount"], torch.full((4,), 0.5))
    # windows shorten at the end (m = 3, 3, 2, 1) but always bootstrap
    torch.testing.assert_close(tr["nstep_discount"], torch.tensor([0.125, 0.125, 0.25, 0.5]))
    torch.testing.assert_close(tr["nstep_return"], torch.tensor([2.75, 4.5, 5.0, 4.0]))
    # its return past the time limit was never seen: no value floor anywhere
    assert torch.isneginf(tr["mc_return"]).all()


def test_value_floor_of_a_success_is_lower_the_slower_it_is(make_episode):
    """The extension's floor (sac_demo_star_floor) pays no bonus: from the first state, a success of L
    steps is worth gamma^(L-1) R, so one step slower is worth a factor gamma less (SACR2's b = 5
    instead makes the 9-step success worth more than the 5-step one; tests/replay/test_replay_rewards.py)."""
    floors = []
    for length in (5, 9, 13):
        ep = make_episode(length, terminated=True, reward=[0.0] * (length - 1) + [100.0])
        floors.append(float(episode_transitions(ep, ep.reward, 0.99, 5)["mc_return"][0]))
    assert floors == pytest.approx([100 * 0.99 ** 4, 100 * 0.99 ** 8, 100 * 0.99 ** 12], rel=1e-6)
    assert floors[0] > floors[1] > floors[2]


@pytest.mark.parametrize("terminated", [True, False])
def test_episode_shorter_than_n(make_episode, terminated):
    ep = make_episode(2, terminated=terminated, truncated=not terminated, reward=[0.0, 100.0])
    tr = check_against_loop(ep, ep.reward, 0.9, 5)
    torch.testing.assert_close(tr["nstep_return"], torch.tensor([90.0, 100.0]))
    expected = [0.0, 0.0] if terminated else [0.81, 0.9]
    torch.testing.assert_close(tr["nstep_discount"], torch.tensor(expected))
    torch.testing.assert_close(tr["nstep_obs"], ep.next_obs[[1, 1]])


def test_random_episodes_against_loop(make_episode):
    g = torch.Generator().manual_seed(1)
    for seed in range(20):
        T = int(torch.randint(1, 12, (1,), generator=g))
        n = int(torch.randint(1, 7, (1,), generator=g))
        term = bool(torch.rand(1, generator=g) < 0.5)
        ep = make_episode(T, terminated=term, truncated=not term, seed=seed,
                          reward=torch.randn(T, generator=g).tolist())
        rewards = torch.randn(T, generator=g)  # after reward assignment: any values
        check_against_loop(ep, rewards, 0.97, n)


def test_one_step_is_the_one_step_target(make_episode):
    ep = make_episode(5, terminated=True, reward=[0, 0, 0, 0, 100.0])
    tr = episode_transitions(ep, ep.reward, 0.99, 1)
    torch.testing.assert_close(tr["nstep_return"], tr["reward"])
    torch.testing.assert_close(tr["nstep_discount"], tr["discount"])
    torch.testing.assert_close(tr["nstep_obs"], tr["next_obs"])


def test_rejects_mismatched_rewards(make_episode):
    with pytest.raises(ValueError):
        episode_transitions(make_episode(3), torch.zeros(4), 0.9, 2)
