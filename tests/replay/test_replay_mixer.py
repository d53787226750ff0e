"""Demos in the replay: the feeder's ratio and exhaustion, one vs two buffers, routing of
priority updates, state round trips, and the factory from the project's config files."""
from __future__ import annotations

import io
import logging
from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from sacr2.replay import DemoFeeder, OneBuffer, TwoBuffers, build_replay, episode_transitions

CONF = Path(__file__).resolve().parents[2] / "conf" / "buffer" / "one.yaml"
OBS, ACT = 3, 2


def config(kind: str, per: bool = True, capacity: int = 10_000, **extra) -> dict:
    return {"buffer": {"kind": kind, "capacity": capacity, "demo_fraction": 0.25 if kind == "two" else None,
                       "per": {"enabled": per, "alpha": 0.6, "beta0": 0.4, "eps": 1e-6, "sacfd": True,
                               "lambda3": 1.0, "eps_demo": 1.0}, **extra}}


def store(replay, episode) -> None:
    replay.add(episode_transitions(episode, episode.reward, 0.99, 5))


def demo_pool(make_episode, n: int, seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    return [make_episode(int(torch.randint(15, 31, (1,), generator=g)), terminated=True, is_demo=True, seed=i)
            for i in range(n)]


@pytest.mark.parametrize("kind", ["one", "two"])
def test_demo_ratio_held_over_a_run_then_exhausted(make_episode, kind, caplog):
    demos = demo_pool(make_episode, 60)
    longest = max(len(d) for d in demos)
    feeder = DemoFeeder(demos, initial=5, ratio=0.1)
    replay = build_replay(config(kind, capacity=40_000), OBS, ACT, "cpu", 1000)  # nothing evicted
    for d in feeder.initial():
        store(replay, d)
    assert feeder.used == 5 and feeder.initial() == []
    agent = make_episode(100, truncated=True, success=False)
    shares = []
    with caplog.at_level(logging.WARNING, logger="sacr2.replay.mixer"):
        for _ in range(300):
            store(replay, agent)
            for d in feeder.due(replay.agent_count, replay.demo_count):
                store(replay, d)
            share = replay.demo_count / len(replay)
            if not feeder.exhausted:
                assert share >= 0.1  # held at the ratio ...
                if feeder.used > 5:  # ... and, once the initial demos are diluted, close to it:
                    shares.append(share)  # at most one demo episode too many
                    assert replay.demo_count - longest < 0.1 * len(replay)
    assert feeder.exhausted and feeder.used == len(demos)
    assert replay.demo_count == sum(len(d) for d in demos)
    assert share < 0.1  # after exhaustion the share decays
    assert len([r for r in caplog.records if "exhausted" in r.message]) == 1  # reported once
    assert len(shares) > 100


def test_no_demos_is_not_an_exhausted_pool(caplog):
    feeder = DemoFeeder([], initial=200, ratio=0.1)     # demo=none: the paper's SAC baseline
    with caplog.at_level(logging.WARNING, logger="sacr2.replay.mixer"):
        assert feeder.initial() == [] and feeder.due(1000, 0) == []
    assert not [r for r in caplog.records if "exhausted" in r.message]


def test_one_and_two_buffers_receive_the_same_demos(make_episode):
    counts = {}
    for kind in ("one", "two"):
        feeder = DemoFeeder(demo_pool(make_episode, 40), initial=3, ratio=0.1)
        replay = build_replay(config(kind), OBS, ACT, "cpu", 1000)
        for d in feeder.initial():
            store(replay, d)
        for t in range(50):
            store(replay, make_episode(60 + t % 7, truncated=True, success=False, seed=t))
            for d in feeder.due(replay.agent_count, replay.demo_count):
                store(replay, d)
        counts[kind] = (feeder.used, replay.demo_count, replay.agent_count)
    assert counts["one"] == counts["two"]


@pytest.mark.parametrize("per", [False, True])
def test_two_buffer_batch_composition(make_episode, per):
    g = torch.Generator().manual_seed(0)
    replay = build_replay(config("two", per=per), OBS, ACT, "cpu", 1000)
    assert isinstance(replay, TwoBuffers)
    store(replay, make_episode(30, truncated=True))  # agent buffer only: all rows from it
    b = replay.sample(64, g)
    assert not b["is_demo"].any() and (b["index"] < replay.agent.capacity).all()
    for s in range(3):
        store(replay, make_episode(20, terminated=True, is_demo=True, seed=s))
    for _ in range(5):
        b = replay.sample(64, g)
        assert int(b["is_demo"].sum()) == 16  # exactly round(0.25 * 64)
        assert b["is_demo"][:16].all() and not b["is_demo"][16:].any()
        assert (b["index"][:16] >= replay.agent.capacity).all() and (b["index"][16:] < replay.agent.capacity).all()
        assert b["weight"].shape == (64,)
    assert replay.stats()["demo_fraction_batch"] == 0.25

    only_demos = build_replay(config("two", per=per), OBS, ACT, "cpu", 1000)
    store(only_demos, make_episode(20, terminated=True, is_demo=True))
    assert only_demos.sample(64, g)["is_demo"].all()  # empty agent buffer: all rows from demos


@pytest.mark.parametrize("same_tensor", [True, False])
def test_two_buffer_priority_updates_reach_the_right_buffer(make_episode, same_tensor):
    g = torch.Generator().manual_seed(1)
    replay = build_replay(config("two"), OBS, ACT, "cpu", 1000)
    store(replay, make_episode(40, truncated=True))
    store(replay, make_episode(20, terminated=True, is_demo=True))
    agent_before = replay.agent.sampler.tree.leaves.clone()
    demo_before = replay.demo.sampler.tree.leaves.clone()
    b = replay.sample(8, g)
    index = b["index"] if same_tensor else b["index"].clone()  # the clone takes the masked path
    td = torch.arange(1.0, 9.0)
    actor = torch.full((8,), 0.5)
    replay.update_priorities(index, td, actor)
    cap = replay.agent.capacity
    agent_after, demo_after = replay.agent.sampler.tree.leaves, replay.demo.sampler.tree.leaves
    expected_agent, expected_demo = agent_before.clone(), demo_before.clone()
    for i, t in zip(b["index"].tolist(), td.tolist()):  # sequential reference, SACfD priority, alpha 0.6
        if i < cap:
            expected_agent[i] = (t ** 2 + 0.5 + 1e-6) ** 0.6
        else:
            expected_demo[i - cap] = (t ** 2 + 0.5 + 1e-6 + 1.0) ** 0.6
    torch.testing.assert_close(agent_after, expected_agent)
    torch.testing.assert_close(demo_after, expected_demo)


def test_one_buffer_mixes_by_share(make_episode):
    g = torch.Generator().manual_seed(2)
    replay = build_replay(config("one", per=False), OBS, ACT, "cpu", 1000)
    assert isinstance(replay, OneBuffer)
    store(replay, make_episode(90, truncated=True))
    store(replay, make_episode(10, terminated=True, is_demo=True))
    frac = torch.stack([replay.sample(64, g)["is_demo"].float().mean() for _ in range(300)]).mean()
    assert float(frac) == pytest.approx(0.1, abs=0.01)  # uniform: the buffer's demo share
    assert (replay.demo_count, replay.agent_count, len(replay)) == (10, 90, 100)


@pytest.mark.parametrize("kind", ["one", "two"])
def test_state_round_trip_samples_identically(make_episode, kind):
    g = torch.Generator().manual_seed(3)

    def run(replay, steps):
        out = []
        for _ in range(steps):
            b = replay.sample(16, g)
            replay.update_priorities(b["index"], torch.rand(16, generator=g), torch.rand(16, generator=g))
            out.append(b)
        return out

    replay = build_replay(config(kind, capacity=64), OBS, ACT, "cpu", 50)
    for s in range(4):  # 4 x 30 agent transitions in a ring of 64: wrapped around
        store(replay, make_episode(30, truncated=True, seed=s, reward=torch.rand(30).tolist()))
        store(replay, make_episode(12, terminated=True, is_demo=True, seed=10 + s))
    run(replay, 5)
    blob = io.BytesIO()
    torch.save(replay.state_dict(), blob)
    gen_state = g.get_state()
    continued = run(replay, 10)

    blob.seek(0)
    restored = build_replay(config(kind, capacity=64), OBS, ACT, "cpu", 50)
    restored.load_state_dict(torch.load(blob, weights_only=True))
    g.set_state(gen_state)
    again = run(restored, 10)
    for a, b in zip(continued, again):
        assert a.keys() == b.keys()
        for k in a:
            assert torch.equal(a[k], b[k]), k
    assert restored.stats() == replay.stats()
    other = build_replay(config("two" if kind == "one" else "one", capacity=64), OBS, ACT, "cpu", 50)
    with pytest.raises(ValueError):
        other.load_state_dict(replay.state_dict())


def test_build_replay_reads_the_project_config():
    buffer = OmegaConf.load(CONF)
    replay = build_replay(buffer, 24, 7, "cpu", 1000)  # the buffer node itself, as the trainer passes it
    assert isinstance(replay, OneBuffer) and replay.buffer.capacity == buffer.capacity
    assert not replay.buffer.sampler.prioritized
    buffer.per.enabled = True
    buffer.per.sacfd = True
    per = build_replay(OmegaConf.create({"buffer": buffer}), 24, 7, "cpu", 1000).buffer.sampler
    assert (per.alpha, per.beta0) == (buffer.per.alpha, buffer.per.beta0)
    assert per.priority_cfg.sacfd and per.priority_cfg.eps == buffer.per.eps
    with pytest.raises(ValueError):
        build_replay({"kind": "two", "capacity": 10}, 24, 7, "cpu", 1000)  # no demo_fraction
    with pytest.raises(ValueError):
        build_replay({"kind": "three"}, 24, 7, "cpu", 1000)


def test_symmetric_batches_hold_exactly_half_demos(make_episode):
    """RLPD's symmetric sampling (conf/algo/rlpd.yaml): half of every batch from the demos."""
    from hydra import compose, initialize_config_dir

    with initialize_config_dir(str(CONF.parents[1]), version_base="1.3"):
        cfg = compose("config", overrides=["algo=rlpd", "buffer.capacity=10000"])
    replay = build_replay(cfg, 3, 2, "cpu", 1000)
    for s in range(3):
        ep = make_episode(40, terminated=True, is_demo=True, seed=s)
        replay.add(episode_transitions(ep, ep.reward, 0.9, 1))
    for s in range(4):
        ep = make_episode(50, truncated=True, seed=10 + s)
        replay.add(episode_transitions(ep, ep.reward, 0.9, 1))
    g = torch.Generator().manual_seed(0)
    for _ in range(10):
        batch = replay.sample(256, g)
        assert int(batch["is_demo"].sum()) == 128
        assert torch.equal(batch["weight"], torch.ones(256))  # uniform: no importance weights
