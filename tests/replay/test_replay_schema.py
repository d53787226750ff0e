"""The transition schema is what the n-step builder, the storage and the checkpoint upgrade follow."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import torch

from sacr2.log.checkpoint import load_checkpoint, save_atomic
from sacr2.replay import build_replay, episode_transitions
from sacr2.replay.storage import TensorStorage, transition_specs
from sacr2.transition import TRANSITION_FIELDS, Field, as_transitions, default_of, field_names

OBS, ACT = 5, 2
WITH_DEFAULT = [name for name, f in TRANSITION_FIELDS.items() if f.default is not None]


def replay_config(kind: str, capacity: int = 32) -> dict:
    return {"kind": kind, "capacity": capacity, "demo_fraction": 0.5, "per": {"enabled": True}}


def buffers(replay) -> list:
    return [replay.buffer] if replay.kind == "one" else [replay.agent, replay.demo]


def schema_specs(obs_dim: int, act_dim: int) -> dict:
    return {name: (f.size(obs_dim, act_dim), f.dtype) for name, f in TRANSITION_FIELDS.items()}


def test_the_schema_resolves_its_dims():
    sizes = {name: f.size(OBS, ACT) for name, f in TRANSITION_FIELDS.items()}
    assert sizes["obs"] == sizes["next_obs"] == sizes["nstep_obs"] == (OBS,)
    assert sizes["action"] == (ACT,)
    assert all(sizes[n] == () for n in ("reward", "discount", "nstep_return", "nstep_discount", "is_demo", "mc_return"))
    assert field_names() == tuple(TRANSITION_FIELDS)
    with pytest.raises(ValueError, match="unknown dims"):
        Field("x", ("O",), torch.float32, "a misspelt dim")


@pytest.mark.parametrize("kind", ["one", "two"])
def test_the_storage_specs_are_exactly_the_schemas(kind, make_episode):
    assert list(transition_specs(OBS, ACT).items()) == list(schema_specs(OBS, ACT).items())  # order included
    replay = build_replay(replay_config(kind), OBS, ACT, "cpu", 10)
    for buf in buffers(replay):
        assert buf.storage.state_dict()["specs"] == schema_specs(OBS, ACT)
    ep = make_episode(6, terminated=True, is_demo=kind == "two", obs_dim=OBS, act_dim=ACT)
    replay.add(episode_transitions(ep, ep.reward, 0.9, 3))
    batch = replay.sample(4, torch.Generator().manual_seed(0))
    for name, f in TRANSITION_FIELDS.items():
        assert (batch[name].shape, batch[name].dtype) == ((4, *f.size(OBS, ACT)), f.dtype), name


def test_the_nstep_builder_produces_the_schema(make_episode):
    ep = make_episode(4, truncated=True, obs_dim=OBS, act_dim=ACT)
    tr = episode_transitions(ep, ep.reward, 0.9, 3)
    assert list(tr) == list(field_names())
    for name, f in TRANSITION_FIELDS.items():
        assert (tr[name].shape, tr[name].dtype) == ((4, *f.size(OBS, ACT)), f.dtype), name


def test_as_transitions_orders_casts_and_refuses_other_fields():
    values = {n: torch.zeros(3, *f.size(OBS, ACT), dtype=torch.float32) for n, f in reversed(TRANSITION_FIELDS.items())}
    tr = as_transitions(values)
    assert list(tr) == list(field_names())
    assert tr["is_demo"].dtype == torch.bool and tr["obs"] is values["obs"]  # passed through, not copied
    with pytest.raises(KeyError, match="reward"):
        as_transitions({n: v for n, v in values.items() if n != "reward"})
    with pytest.raises(KeyError, match="weight"):
        as_transitions({**values, "weight": torch.ones(3)})


@pytest.mark.parametrize("kind", ["one", "two"])
@pytest.mark.parametrize("name", WITH_DEFAULT)
def test_a_checkpoint_missing_a_newer_field_gets_its_declared_default(name, kind, make_episode, tmp_path):
    """A replay checkpointed before ``name`` existed: through the checkpoint files, into today's
    replay, its transitions keep every saved value and hold the schema's default for ``name``."""
    old_specs = {n: s for n, s in transition_specs(OBS, ACT).items() if n != name}
    old = build_replay(replay_config(kind), OBS, ACT, "cpu", 10)
    for buf in buffers(old):  # as the code of that time built them
        buf.storage = TensorStorage(buf.storage.capacity, "cpu", old_specs)
    episodes = [make_episode(5, terminated=True, is_demo=d, reward=[0, 0, 0, 0, 100.0], obs_dim=OBS, act_dim=ACT,
                             seed=s) for s, d in enumerate([True, False, True])]
    for ep in episodes:
        old.add({n: v for n, v in episode_transitions(ep, ep.reward, 0.9, 3).items() if n != name})
    save_atomic({"replay": old.state_dict()}, tmp_path / "checkpoint.pt")

    new = build_replay(replay_config(kind), OBS, ACT, "cpu", 10)
    new.load_state_dict(load_checkpoint(tmp_path / "checkpoint.pt")["replay"])
    declared = TRANSITION_FIELDS[name].default
    assert default_of(name) == declared
    for was, now in zip(buffers(old), buffers(new)):
        assert len(now) == len(was) > 0
        got, saved = now.storage.get(torch.arange(len(now))), was.storage.get(torch.arange(len(was)))
        assert torch.equal(got[name], torch.full_like(got[name], declared))
        for n in old_specs:
            assert torch.equal(got[n], saved[n]), n
    assert new.sample(4, torch.Generator().manual_seed(0))[name].dtype == TRANSITION_FIELDS[name].dtype


def test_the_schema_imports_nothing_of_the_project():
    """It sits below the replay and the agent, so that both can read it."""
    code = "import sys, sacr2.transition; print(sorted(m for m in sys.modules if m.startswith('sacr2')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[2]).stdout
    assert out.strip() == "['sacr2', 'sacr2.transition']"
