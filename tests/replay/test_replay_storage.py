"""Ring storage and the single buffer: wrap-around, field layout, demo counts, state round trip."""
from __future__ import annotations

import io

import pytest
import torch

from sacr2.transition import TRANSITION_FIELDS
from sacr2.replay.buffer import ReplayBuffer
from sacr2.replay.nstep import episode_transitions
from sacr2.replay.prioritized import PrioritizedSampler
from sacr2.replay.storage import TensorStorage, transition_specs


def rows(start: int, n: int, demo: bool = False) -> dict[str, torch.Tensor]:
    """n transitions whose values encode their number (start, start+1, ...)."""
    k = torch.arange(start, start + n, dtype=torch.float32)
    return {"obs": k[:, None].repeat(1, 3), "action": -k[:, None].repeat(1, 2), "reward": k,
            "is_demo": torch.full((n,), demo)}


def test_transition_specs_follow_the_contract():
    specs = transition_specs(obs_dim=5, act_dim=2)
    assert list(specs) == list(TRANSITION_FIELDS)
    assert specs["obs"] == ((5,), torch.float32) and specs["nstep_obs"] == ((5,), torch.float32)
    assert specs["action"] == ((2,), torch.float32)
    assert specs["reward"] == ((), torch.float32) and specs["is_demo"] == ((), torch.bool)


def test_ring_wrap_around():
    st = TensorStorage(5)
    assert st.add(rows(0, 3)).tolist() == [0, 1, 2]
    assert st.add(rows(3, 4)).tolist() == [3, 4, 0, 1]  # overwrites the two oldest
    assert (len(st), st.ptr) == (5, 2)
    got = st.get(torch.arange(5))
    assert got["reward"].tolist() == [5.0, 6.0, 2.0, 3.0, 4.0]
    assert torch.equal(got["obs"], got["reward"][:, None].repeat(1, 3))
    assert torch.equal(got["action"], -got["reward"][:, None].repeat(1, 2))
    assert got["is_demo"].dtype == torch.bool
    with pytest.raises(ValueError):
        st.add(rows(0, 6))  # larger than the ring


def test_fields_round_trip_with_given_dims(make_episode):
    ep = make_episode(6, terminated=True, is_demo=True, reward=[0, 0, 0, 0, 0, 100.0], obs_dim=4, act_dim=3)
    tr = episode_transitions(ep, ep.reward, 0.9, 3)
    st = TensorStorage(10, specs=transition_specs(4, 3))
    idx = st.add(tr)
    got = st.get(idx.flip(0))
    assert set(got) == set(TRANSITION_FIELDS)
    for k, v in tr.items():
        assert got[k].dtype == v.dtype and torch.equal(got[k], v.flip(0)), k
    with pytest.raises(KeyError):
        st.add({k: v for k, v in tr.items() if k != "reward"})


def test_buffer_counts_demos_across_overwrites():
    buf = ReplayBuffer(TensorStorage(6), PrioritizedSampler(6, 10))
    buf.add(rows(0, 4, demo=True))
    buf.add(rows(4, 3))  # overwrites one demo
    assert (len(buf), buf.demo_count, buf.agent_count) == (6, 3, 3)
    buf.add(rows(7, 5))  # overwrites the 3 remaining demos and 2 agent rows
    assert (buf.demo_count, buf.agent_count) == (0, 6)
    buf.add(rows(12, 2, demo=True))
    stored = buf.storage.get(torch.arange(6))["is_demo"]
    assert buf.demo_count == int(stored.sum()) == 2


def test_storage_and_buffer_state_round_trip():
    g = torch.Generator().manual_seed(0)
    buf = ReplayBuffer(TensorStorage(7), PrioritizedSampler(7, 10))
    buf.add(rows(0, 5, demo=True))
    buf.add(rows(5, 4))
    b = buf.sample(4, g)
    buf.update_priorities(b["index"], torch.rand(4, generator=g))
    blob = io.BytesIO()
    torch.save(buf.state_dict(), blob)
    blob.seek(0)
    other = ReplayBuffer(TensorStorage(7), PrioritizedSampler(7, 10))
    other.load_state_dict(torch.load(blob, weights_only=True))
    assert (len(other), other.demo_count, other.storage.ptr) == (7, 3, 2)
    state = g.get_state()
    a = buf.sample(5, g)
    g.set_state(state)
    c = other.sample(5, g)
    for k in a:
        assert torch.equal(a[k], c[k]), k


def test_a_replay_saved_before_a_field_existed_loads_with_its_default(make_episode):
    """A checkpoint's replay from before ``mc_return`` existed: its transitions keep every saved value,
    get -inf (no value floor) for the new field, and the ring goes on where it stood."""
    specs = transition_specs(4, 3)
    old_specs = {k: v for k, v in specs.items() if k != "mc_return"}
    ep = make_episode(5, terminated=True, reward=[0, 0, 0, 0, 100.0], obs_dim=4, act_dim=3)
    tr = episode_transitions(ep, ep.reward, 0.9, 3)
    old = TensorStorage(8, specs=old_specs)
    old.add({k: v for k, v in tr.items() if k != "mc_return"})
    new = TensorStorage(8, specs=specs)
    new.load_state_dict(old.state_dict())
    assert (len(new), new.ptr) == (5, 5)
    got = new.get(torch.arange(5))
    for k in old_specs:
        assert torch.equal(got[k], tr[k]), k
    assert torch.isneginf(got["mc_return"]).all()
    assert (got["mc_return"] == TRANSITION_FIELDS["mc_return"].default).all()  # the schema's declared default
    assert new.add(tr).tolist() == [5, 6, 7, 0, 1]  # and it takes today's transitions after them
    assert torch.equal(new.get(torch.tensor([5]))["mc_return"], tr["mc_return"][:1])
    with pytest.raises(KeyError, match="nstep_obs"):
        TensorStorage(8, specs=specs).load_state_dict(
            TensorStorage(8, specs={k: v for k, v in specs.items() if k != "nstep_obs"}).state_dict())


def test_rejects_fields_that_would_lose_precision():
    with pytest.raises(TypeError):
        TensorStorage(4, specs={"x": ((2,), torch.float64)})
