"""task.end_on_success=false, ManiSkill's setting: episodes run to their time limit, reward at every
solved step, nothing terminal. Each mechanism that reads an episode's success or length, against a
value computed here by other means: the reach's geometry for the simulator's episodes, loops for
the targets."""
import math
from pathlib import Path

import pytest
import torch

from sacr2.collect import EpisodeCollector
from sacr2.demos import reset_to_demo
from sacr2.episode import Episode, as_continuing, mean_length
from sacr2.figures.lengths import final_success_length
from sacr2.replay.nstep import episode_transitions
from sacr2.replay.rewards import sacr2_rewards
from tasks.reach import OBS_TCP_POS
from test_collect import FAR, LIMIT, SWEEP, TASK, env1, sweep_path  # noqa: F401  (the reach with a 25-step limit, its sweep)

R, RADIUS = float(TASK.success_reward), float(TASK.target_radius)
CENTRE_STEP = 8  # the target's centre: the sweep's TCP after this many steps


def target_hook(target: torch.Tensor):
    def hook(env, k, env_idx):
        obs, _ = env.reset(seed=0, options={"target_pos": target[None]})
        return obs
    return hook


def collect(env, hook, policy, end_on_success: bool) -> Episode:
    """Step ``policy(t, obs)`` until the collector hands back the first episode."""
    c = EpisodeCollector(env, lambda k: k, hook, end_on_success=end_on_success)
    for t in range(LIMIT):
        done = c.step(policy(t, c.current_obs())[None])
        if done:
            return done[0]
    raise AssertionError("no episode ended within the time limit")


def test_an_episode_that_sweeps_through_the_ball_runs_to_its_limit(env1, sweep_path):
    target = sweep_path[CENTRE_STEP]
    inside = [(p - target).norm().item() <= RADIUS for p in sweep_path]  # after each step t: inside[t + 1]
    first = inside.index(True) - 1
    assert 0 < first < CENTRE_STEP and not inside[-1]  # the sweep enters the ball and leaves it

    ep = collect(env1, target_hook(target), lambda t, obs: SWEEP, end_on_success=False)
    assert len(ep) == LIMIT and not ep.terminated and ep.truncated
    assert ep.success and ep.first_success == first and not ep.success_at_end
    assert ep.reward.tolist() == [R * inside[t + 1] for t in range(LIMIT)]

    paper = collect(env1, target_hook(target), lambda t, obs: SWEEP, end_on_success=True)
    assert len(paper) == first + 1 and paper.terminated and paper.success and paper.success_at_end
    assert paper.first_success == first and paper.reward.tolist() == [0.0] * first + [R]


def test_an_episode_that_holds_its_success_is_solved_at_its_end(env1, sweep_path):
    target = sweep_path[CENTRE_STEP]
    first = [(p - target).norm().item() <= RADIUS for p in sweep_path].index(True) - 1
    # sweep until inside (the observation's TCP within the ball), then hold still
    hold = lambda t, obs: SWEEP if (obs[0, OBS_TCP_POS] - target).norm() > RADIUS else torch.zeros(7)  # noqa: E731
    ep = collect(env1, target_hook(target), hold, end_on_success=False)
    assert len(ep) == LIMIT and ep.success and ep.success_at_end and ep.first_success == first
    assert ep.reward.tolist() == [0.0] * first + [R] * (LIMIT - first)


def test_reset_to_a_demo_state_gets_the_whole_time_limit(env1, sweep_path):
    """Reset to demos: an episode started from a demo's state runs the full limit from there."""
    obs, _ = env1.reset(seed=3, options={"target_pos": FAR[None]})
    base = env1.unwrapped
    states = [base.get_state_dict()]
    for _ in range(6):
        env1.step(SWEEP[None])
        states.append(base.get_state_dict())
    env_states = {g: {n: torch.cat([s[g][n] for s in states]) for n in states[0][g]} for g in states[0]}
    demo = Episode(obs=torch.zeros(6, obs.shape[1]), action=SWEEP.repeat(6, 1), reward=torch.zeros(6),
                   next_obs=torch.zeros(6, obs.shape[1]), terminated=False, truncated=False, success=False,
                   is_demo=True, seed=3, env_states=env_states)
    ep = collect(env1, lambda e, k, i: reset_to_demo(e, demo, 4), lambda t, obs: SWEEP, end_on_success=False)
    assert len(ep) == LIMIT and ep.truncated and not ep.success and ep.first_success is None
    torch.testing.assert_close(ep.obs[0, OBS_TCP_POS], sweep_path[4], atol=1e-4, rtol=0)  # it did start at the demo's step 4


# -- the mechanisms on hand-made episodes ---------------------------------------------------------
def episode(rewards, *, success, first_success=None, terminated=False, is_demo=False, success_at_end=None):
    t = len(rewards)
    return Episode(obs=torch.arange(t, dtype=torch.float32)[:, None], action=torch.zeros(t, 1),
                   reward=torch.tensor(rewards, dtype=torch.float32),
                   next_obs=torch.arange(1, t + 1, dtype=torch.float32)[:, None], terminated=terminated,
                   truncated=not terminated, success=success, first_success=first_success, is_demo=is_demo,
                   success_at_end=success_at_end)


def test_sacr2_relabels_the_steps_before_the_first_success_not_before_the_time_limit():
    # solved after transitions 4 and 5, lost, solved again after 7: the first success is after 4
    ep = episode([0, 0, 0, 0, R, R, 0, R], success=True, first_success=4)
    b, n = 5.0, 3
    assert sacr2_rewards(ep, b, n).tolist() == [0, 0, b, b, R, R, 0, R]
    # the paper's setting: the success ends the episode, and the same rule relabels before its end
    assert sacr2_rewards(episode([0, 0, 0, 0, R], success=True, terminated=True), b, n).tolist() == [0, 0, b, b, R]
    # a demo that ends at its success: every non-final transition, as before
    demo = as_continuing(episode([0, 0, 0, R], success=True, terminated=True, is_demo=True))
    assert sacr2_rewards(demo, b, n).tolist() == [b, b, b, R]
    assert sacr2_rewards(episode([0, 0, 0], success=False), b, n).tolist() == [0, 0, 0]
    # a demo that holds its success to the time limit (demo.hold): b before the success only
    held = episode([0, 0, R, R, R], success=True, first_success=2, is_demo=True)
    assert sacr2_rewards(held, b, n).tolist() == [b, b, R, R, R]
    # SACR2's N, and the states reset to demos draws from, count the steps to the success
    assert (held.steps_to_success, demo.steps_to_success) == (3, 4) and mean_length([held, demo]) == (3 + 4) / 2


def test_targets_run_across_the_success_and_the_floor_is_a_lower_bound():
    gamma, n = 0.9, 3
    r = [0.0, 0.0, 1.0, 1.0, 0.0, 1.0]
    tr = episode_transitions(episode(r, success=True, first_success=2), torch.tensor(r), gamma, n)
    T = len(r)
    for t in range(T):
        m = min(n, T - t)
        assert tr["nstep_return"][t].item() == pytest.approx(sum(gamma ** k * r[t + k] for k in range(m)))
        assert tr["nstep_discount"][t].item() == pytest.approx(gamma ** m)  # nothing terminal: it bootstraps
        assert tr["discount"][t].item() == pytest.approx(gamma)
        # the observed return to go of a success the time limit cut: what the value floor takes
        assert tr["mc_return"][t].item() == pytest.approx(sum(gamma ** k * r[t + k] for k in range(T - t)))
    failed = episode_transitions(episode([0.0] * 4, success=False), torch.zeros(4), gamma, n)
    assert torch.isinf(failed["mc_return"]).all() and (failed["mc_return"] < 0).all()  # no floor from a failure


def test_a_demo_in_this_setting_bootstraps_at_its_last_step():
    demo = as_continuing(episode([0.0, 0.0, 1.0], success=True, terminated=True, is_demo=True))
    assert not demo.terminated and demo.truncated and demo.success and demo.first_success == 2
    tr = episode_transitions(demo, demo.reward, 0.9, 1)
    assert tr["discount"][-1].item() == pytest.approx(0.9)
    assert tr["mc_return"].tolist() == pytest.approx([0.81, 0.9, 1.0])


def test_the_success_length_panel_measures_to_the_first_success():
    import pandas as pd

    from sacr2.figures.runs import Run

    metrics = pd.DataFrame({"episode": [1, 2, 3, 4], "env_step": [50, 100, 150, 200], "success": [1, 0, 1, 1],
                            "length": [50] * 4, "success_step": [12, math.nan, 20, 9]})
    run = Run(path=Path("x"), overrides=(), config={}, metrics=metrics)
    assert final_success_length(run) == 12.0  # the median of 12, 20, 9; not the limit of 50
    old = Run(path=Path("y"), overrides=(), config={}, metrics=metrics.drop(columns="success_step"))
    assert final_success_length(old) == 50.0  # an old record: its length is its success step
