"""sacr2.values: the critic's values along episodes, profiled by steps before the success."""
import numpy as np
import pytest
import torch

from sacr2.agent import SACAgent
from sacr2.agent.sac import SACConfig
from sacr2.values import critic_values, profile_by_steps_to_go, slope


def test_profile_averages_each_step_counted_back_from_the_end():
    # two successes, of 3 and 5 steps: k = 1 is the final step of each
    short, long = np.array([7.0, 8.0, 9.0]), np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    rows = profile_by_steps_to_go([short, long])
    assert [(r["steps_to_go"], r["mean"], r["episodes"]) for r in rows] == [
        (1, 7.0, 2), (2, 6.0, 2), (3, 5.0, 2), (4, 2.0, 1), (5, 1.0, 1)]
    assert [r["steps_to_go"] for r in profile_by_steps_to_go([short, long], min_episodes=2)] == [1, 2, 3]
    assert profile_by_steps_to_go([]) == []


def test_slope_is_the_change_per_step_farther_from_the_end():
    # SAC's terminal reward alone: V(k) = 100 gamma^(k-1), -1 from k = 1 to 2; over k = 1..20 about
    # its derivative at the middle, -100 ln(1/0.99) 0.99^9.5 = -0.914
    rows = [{"steps_to_go": k, "mean": 100 * 0.99 ** (k - 1), "episodes": 4} for k in range(1, 21)]
    assert slope(rows, 1, 2) == pytest.approx(-1.0)
    assert slope(rows, 1, 20) == pytest.approx(-0.914, abs=0.002)
    flat = [{"steps_to_go": k, "mean": 114.0, "episodes": 4} for k in range(1, 30)]
    assert slope(flat, 9, 25) == pytest.approx(0.0, abs=1e-9)
    assert slope(rows, 5, 5) is None


def test_critic_values_are_the_smaller_of_the_twin_critics_at_the_actions_taken():
    torch.manual_seed(0)
    agent = SACAgent(4, 2, SACConfig(actor_hidden=[8, 8], critic_hidden=[8, 8]))
    obs, action = np.random.default_rng(0).normal(size=(6, 4)).astype(np.float32), np.zeros((6, 2), np.float32)
    with torch.no_grad():
        each = agent.critic(torch.from_numpy(obs), torch.from_numpy(action))  # plain forward: [2, 6]
    assert each.shape == (2, 6) and not torch.equal(each[0], each[1])
    np.testing.assert_allclose(critic_values(agent, obs, action), torch.minimum(each[0], each[1]).numpy(), rtol=1e-6)
