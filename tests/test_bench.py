"""The benchmark (python -m sacr2.bench) end to end in a tiny mode, and the exactness of the fast
paths it measures: the fused update equals a plain-autograd SAC update step for step.

Speed targets live in the benchmark's printed figures, never here.
"""
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from sacr2.bench.report import paper_run
from sacr2.bench.timing import Replicas, interleaved, paired_costs

ROOT = Path(__file__).resolve().parents[1]


# -- the benchmark CLI ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def bench_json(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "bench.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HYDRA_FULL_ERROR": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "sacr2.bench", "quick=true", "repeats=1", "updates=4", "env_steps=20", "demos=0",
         "replay_fill=1000", "threads=[1]", "compile=false", f"out={out}"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "updates/s" in proc.stdout and "floor" in proc.stdout
    return json.loads(out.read_text())


def _positive(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def test_bench_json_has_the_figures(bench_json):
    r = bench_json
    for key in ("updates_per_s", "ratio_vs_sb3", "floor_updates_per_s", "loop_overhead", "env_steps_per_s",
                "machine", "paper_run"):
        assert key in r, key
    rates = r["updates_per_s"]
    assert _positive(rates["sacr2"])
    # one entry per mechanism of conf/bench.yaml, measured or n/a (None) with a note saying why
    for name in ("sacr2_compiled", "replay", "nstep", "bc", "per", "per_sacfd", "per_nstep", "two_buffers", "paper",
                 "sacr2_star"):
        assert name in rates
        assert rates[name] is None or _positive(rates[name])
        if rates[name] is None:
            assert any(n.startswith(f"{name}:") for n in r["notes"])
    assert _positive(r["floor_updates_per_s"])
    assert _positive(r["env_steps_per_s"]["raw"]) and _positive(r["env_steps_per_s"]["loop"])
    assert isinstance(r["loop_overhead"], float) and math.isfinite(r["loop_overhead"])
    env = r["env_steps_per_s"]
    assert r["loop_overhead_env"] == pytest.approx(env["raw"] / env["loop"] - 1)
    # the whole-iteration overhead: a real loop iteration against its parts (raw steps + bare update)
    assert r["loop_overhead"] == pytest.approx(env["parts"] / env["iteration"] - 1)
    assert r["loop_overhead_acting"] == pytest.approx(env["acting"] / env["iteration"] - 1)
    for name in ("parts", "acting", "iteration"):  # algo=sac: 2 env steps per update
        assert r["loop_updates_per_s"][name] == pytest.approx(env[name] / 2)
    # the pick task's env, timed the same way, and a paper-budget run extrapolated from its loop rate
    pick = r["env_by_task"]["pick"]["env_steps_per_s"]
    assert _positive(pick["raw"]) and _positive(pick["loop"])
    extrapolated = r["paper_run"]["tasks"]["pick"]
    assert extrapolated["env_s"] == pytest.approx(extrapolated["env_steps"] / pick["loop"])
    assert extrapolated["total_s"] == pytest.approx(extrapolated["env_s"] + extrapolated["update_s"])
    m = r["machine"]
    assert m["cpu"] and m["cores"] >= 1 and m["torch"] == torch.__version__
    assert r["by_threads"]["1"]["updates_per_s"] == rates
    # quick: every eager row is two instances sharing its rounds, and reports how far apart they ran
    assert r["settings"]["replicas"] == 2
    assert r["replica_spread"]["replay"] >= 0 and "sacr2_compiled" not in r["replica_spread"]
    costs = r["by_threads"]["1"]["cost_over_replay"]
    rounds = r["by_threads"]["1"]["rounds"]
    assert costs["per_nstep"] == pytest.approx(rounds["replay"][0] / rounds["per_nstep"][0] - 1)  # one round
    run = r["paper_run"]["sacr2"]
    assert run["updates"] == 133000 and run["env_steps"] == 261000 and _positive(run["total_s"])


def test_bench_ratio_is_the_ratio_of_the_rates(bench_json):
    pytest.importorskip("stable_baselines3")
    rates = bench_json["updates_per_s"]
    assert _positive(rates["sb3"]) and _positive(bench_json["ratio_vs_sb3"])
    assert bench_json["ratio_vs_sb3"] == pytest.approx(rates["sacr2"] / rates["sb3"], rel=1e-12)
    assert _positive(bench_json["paper_run"]["sb3"]["total_s"])


def _bench_cli(tmp_path, *overrides: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "sacr2.bench", *overrides], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=60)


def test_bench_bad_override_is_one_line(tmp_path):
    proc = _bench_cli(tmp_path, "no_such_key=1")
    assert proc.returncode == 2
    assert proc.stderr.startswith("error:") and "no_such_key" in proc.stderr


def test_bench_mechanism_named_like_a_builtin_row_is_one_line(tmp_path):
    # a mechanism called "floor" used to overwrite the matmul floor's row without a word
    proc = _bench_cli(tmp_path, '+mechanisms.floor=["algo=sac_demo_star"]')
    assert proc.returncode == 2
    assert proc.stderr.startswith("error: mechanisms.floor is invalid") and len(proc.stderr.splitlines()) == 1


def test_interleaved_and_paper_run_arithmetic():
    calls = []
    res = interleaved({"a": lambda n: calls.append(("a", n)), "b": lambda n: calls.append(("b", n))}, 3, 2, warmup=1)
    assert calls == [("a", 1), ("b", 1), ("a", 3), ("b", 3), ("a", 3), ("b", 3)]
    assert len(res["a"]["rounds"]) == 2 and res["a"]["rate"] > 0
    run = paper_run(1000, 2000, update_rate=100.0, env_rate=400.0, demos=10, demo_rate=2.0)
    assert (run["update_s"], run["env_s"], run["total_s"], run["demo_s"]) == (10.0, 5.0, 15.0, 5.0)
    assert paper_run(10, 10, None, 1.0)["total_s"] is None


def test_replicas_share_the_units_fairly_and_measure_their_spread():
    done = [[], [], []]
    slow = {0: 0.002}  # the first replica takes 2 ms a unit longer

    def replica(i):
        def run(n):
            done[i].append(n)
            if i in slow:
                time.sleep(slow[i] * n)
        return run

    r = Replicas([replica(i) for i in range(3)])
    r(7)  # 3 + 2 + 2, the odd unit to the first
    r(2)  # then the turn goes on: the second and the third
    r(1)  # and back to the first
    assert done == [[3, 1], [2, 1], [2, 1]]
    assert sum(map(sum, done)) == 10 and r.units == [4, 3, 3]
    # each replica's time is its own: the sleeper's at least its 4 units' sleep
    assert r.seconds[0] >= 4 * slow[0] and r.seconds[0] > max(r.seconds[1:])
    # the spread by hand, from the times and units measured: slowest time per unit over fastest, minus one
    per_unit = [r.seconds[i] / r.units[i] for i in range(3)]
    assert r.spread() == pytest.approx(max(per_unit) / min(per_unit) - 1, rel=1e-12)
    # a spread of the totals would read 4/3 of it: the slowest replica ran 4 units, the fastest 3
    assert max(per_unit) / min(per_unit) == pytest.approx(0.75 * max(r.seconds) / min(r.seconds), rel=1e-12)
    assert Replicas([replica(0)]).spread() is None


def test_paired_costs_are_medians_of_round_ratios():
    # round 2 is a burst of load that halves both; a ratio of medians would read 100/60 - 1
    rounds = {"replay": [100.0, 50.0, 100.0], "per": [80.0, 40.0, 50.0], "same": [100.0, 50.0, 100.0]}
    costs = paired_costs(rounds, "replay")
    assert costs["per"] == pytest.approx(0.25)  # ratios 1.25, 1.25, 2.0: the median drops the outlier
    assert costs["same"] == pytest.approx(0.0)
    assert "replay" not in costs


@pytest.mark.parametrize("target, flops", [(None, 12200), (2, 10280)])
def test_floor_does_the_updates_matrix_products_and_no_more(target, flops):
    """The floor's arithmetic, counted by torch's FlopCounterMode, against a count by hand for a tiny
    shape (obs 3, act 2, one hidden layer of 4, batch 5, 10 critics): actor at 2B rows 560; target
    critics 240 per member; critics forward 2400 (twice); critic backward to the weights 2800; to the
    action 1200; actor backward 440."""
    from torch.utils.flop_counter import FlopCounterMode

    from sacr2.bench.updates import Shape, floor_runner

    run = floor_runner(Shape(3, 2, (4,), 5, 10, target))
    with FlopCounterMode(display=False) as counter:
        run(1)
    assert counter.get_total_flops() == flops


# -- python -m sacr2.bench.against: its worker processes ------------------------------------------
def test_against_workers_tell_equal_updates_from_unequal_ones():
    """Two workers of one setup in one checkout make the same updates on the same batches, so their
    digests agree; one update more on one side and they differ. This is how ``bench.against`` says
    "same parameters" of a change meant to be faster only. A worker that cannot build its setup (a
    commit from before it) refuses to start, which drops that row."""
    from sacr2.bench.against import Worker

    a, b = Worker(ROOT, "sac", False), Worker(ROOT, "sac", False)
    try:
        a(3)
        b(3)
        assert a.digest() == b.digest()
        b(1)
        assert a.digest() != b.digest()
        a(1)
        assert a.digest() == b.digest()
    finally:
        a.close()
        b.close()
    with pytest.raises(RuntimeError, match="did not start"):
        Worker(ROOT, "no_such_setup", False)


# -- sacr2.bench.jax_update: the JAX reference times the same update ------------------------------
def test_jax_reference_makes_this_projects_rlpd_update():
    """From the same parameters, batches and noise, two RLPD updates in JAX (LayerNorm critics, the
    target's min over 2 of 4 critics, the actor on their mean, no entropy backup, Adam) land where
    ``SACAgent.update`` does: the speed row compares the same arithmetic. An update of another kind
    (here: the entropy term in the backup) lands elsewhere."""
    pytest.importorskip("jax")
    import jax.numpy as jnp

    from sacr2.agent import SACAgent, SACConfig
    from sacr2.bench import jax_update as J
    from sacr2.bench.worker import batches

    obs, act, n = 6, 2, 32
    cfg = SACConfig(actor_hidden=[16, 16], critic_hidden=[16, 16], critics=4, target_subset=2, layer_norm=True,
                    actor_q="mean", entropy_backup=False, init_alpha=0.5)

    def both(cfg: SACConfig):
        torch.manual_seed(0)
        agent = SACAgent(obs, act, cfg)
        start = [p.detach().clone() for p in agent.parameters()]
        state = J.initial_state(agent)
        update = J.make_update(cfg.tau, cfg.lr_critic, agent.target_entropy)
        for seed, batch in enumerate(batches(obs, act, n, count=2)):
            torch.manual_seed(seed)  # the draws SACAgent.update makes: the noise, then the target's critics
            eps, subset = torch.randn(2 * n, act), torch.randperm(cfg.critics)[:2]
            torch.manual_seed(seed)
            agent.update(batch)
            state = update(state, {k: jnp.asarray(v.numpy()) for k, v in batch.items() if v.dtype == torch.float32},
                           jnp.asarray(eps.numpy()), jnp.asarray(subset.numpy()))
        cp, tp, ap, la = state[:4]
        ours = [*agent.critic.params(), *agent.critic_target.params(), *agent.actor.params(), agent.log_alpha]
        return start, [p.detach().numpy() for p in ours], [np.asarray(x) for x in [*cp, *tp, *ap, la]], agent

    start, ours, theirs, agent = both(cfg)
    moved = max(float((p.detach() - s).abs().max()) for p, s in zip(agent.parameters(), start))
    assert moved > 1e-4  # two Adam steps of lr 3e-4
    for a, b in zip(ours, theirs):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6)
    _, ours, theirs, _ = both(SACConfig(**{**vars(cfg), "entropy_backup": True}))
    assert max(float(np.abs(a - b).max()) for a, b in zip(ours, theirs)) > 1e-5
