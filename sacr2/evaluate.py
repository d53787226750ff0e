"""python -m sacr2.evaluate RUN_DIR [episodes=100] [seed=0] [record=true] [values=false]
[policy=deterministic] [noise=false] [device=cpu]: measure a run's checkpoint.

The agent of ``RUN_DIR/checkpoint.pt`` acts deterministically (the mean action, tanh of the
actor's mean; ``policy=stochastic``: as in training, tanh(mu + sigma eps)) for ``episodes``
episodes of the run's own task. Prints the success rate with a 95%
Wilson confidence interval and the mean length of the successful episodes; writes
``RUN_DIR/eval/eval.json`` and, with ``record=true``, ``RUN_DIR/eval/eval.rrd`` (camera frames,
TCP path and target of every episode, on an ``eval_episode`` timeline). With ``values=true`` each
episode also gets the critic's value of every step it took, and the summary their mean by steps
before the success (``sacr2.values``: does being farther from the success cost value?). With
``noise=true`` the summary adds the policy's noise per action dimension (``sacr2.policy_noise``) on
the episodes' states and on the checkpoint's demo transitions.

Reset seeds: episode i resets with ``EVAL_SEED_BASE + derive_seed(seed, "eval", i)``, a number in
[2**31, 2**32). Training episodes and logged rollouts reset with ``derive_seed(...)`` < 2**31, and
the planner's demos with seeds in [1_000_000, 2**31 - 1), so no evaluation episode starts from a
seed (a target) that training or a planned demonstration used (a ``demo=file`` set keeps whatever
seeds its file has). ``seed`` picks another set of episodes.
"""
from __future__ import annotations

import difflib
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from sacr2.config import ConfigError
from sacr2.rollout import Rollout, rollout
from sacr2.rules import BOOL, NON_NEGATIVE_INT, POSITIVE_INT
from sacr2.seeding import EVAL_SEED_BASE
from sacr2.seeding import eval_reset_seed as reset_seed

Z_95 = 1.959963984540054  # the standard normal's 97.5% quantile

DEFAULTS: dict[str, Any] = {"episodes": 100, "seed": 0, "record": True, "values": False,
                            "policy": "deterministic", "noise": False, "device": "cpu"}
POLICIES = ("deterministic", "stochastic")
RULES: dict[str, tuple[Callable[[Any], bool], str]] = {
    "episodes": POSITIVE_INT,
    "seed": NON_NEGATIVE_INT,
    "record": BOOL,
    "values": BOOL,
    "policy": (lambda v: v in POLICIES, " or ".join(POLICIES)),
    "noise": BOOL,
    "device": (lambda v: v == "cpu" or v == "cuda" or str(v).startswith("cuda:"), "cpu, cuda or cuda:N"),
}
USAGE = ("usage: python -m sacr2.evaluate RUN_DIR [episodes=100] [seed=0] [record=true] [values=false] "
         "[policy=deterministic] [noise=false] [device=cpu]")


# -- command line ------------------------------------------------------------------------------
def parse_args(argv: Sequence[str]) -> tuple[Path, dict[str, Any]]:
    """(RUN_DIR, options) from ``RUN_DIR key=value ...``; a bad key or value is a ConfigError."""
    paths = [a for a in argv if "=" not in a]
    if len(paths) != 1:
        raise ConfigError(f"expected one RUN_DIR, got {len(paths)} ({USAGE})")
    try:
        given = OmegaConf.to_container(OmegaConf.from_dotlist([a for a in argv if "=" in a]))
    except Exception as err:  # noqa: BLE001 - an unparsable key=value: one line, no traceback
        raise ConfigError(f"cannot read the options {[a for a in argv if '=' in a]}: {err}") from None
    options = dict(DEFAULTS)
    for key, value in given.items():
        if key not in DEFAULTS:
            raise ConfigError(_unknown_key(key))
        options[key] = value
    for key, (ok, allowed) in RULES.items():
        if not ok(options[key]):
            raise ConfigError(f"{key}={options[key]!r} is invalid: expected {allowed}")
    return Path(paths[0]), options


def _unknown_key(key: str) -> str:
    near = difflib.get_close_matches(key, list(DEFAULTS), n=1)
    return f"{key} is not an option of sacr2.evaluate" + (f"; the nearest is {near[0]}" if near else "")


# -- statistics --------------------------------------------------------------------------------
def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion: unlike the normal approximation it stays
    inside [0, 1] and is not empty at 0 or n successes, which a good agent's evaluation often has."""
    if n <= 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def summarise(rollouts: Sequence[Rollout], seed: int, policy: str = "deterministic") -> dict[str, Any]:
    n = len(rollouts)
    wins = [r for r in rollouts if r.success]
    low, high = wilson_interval(len(wins), n)
    return {
        "episodes": n, "successes": len(wins), "success_rate": len(wins) / n,
        "ci_low": low, "ci_high": high, "confidence": 0.95, "interval": "wilson",
        "mean_success_length": float(np.mean([r.length for r in wins])) if wins else None,
        "seed": seed, "policy": "deterministic (mean action)" if policy == "deterministic" else
        "stochastic (tanh(mu + sigma eps), as in training)",
        "reset_seeds": f"episode i: {EVAL_SEED_BASE} + derive_seed({seed}, 'eval', i), in [2**31, 2**32)",
        "outcomes": [{"episode": i, "reset_seed": r.reset_seed, "success": r.success, "length": r.length}
                     for i, r in enumerate(rollouts)],
    }


# -- the agent and its episodes ------------------------------------------------------------------
def load_run(run_dir: Path) -> tuple[dict[str, Any], DictConfig]:
    """(checkpoint, the run's config) of ``run_dir``: the checkpoint holds the agent and the
    resolved config it was trained with, so .hydra/ is not needed."""
    from sacr2.log.checkpoint import CheckpointError, load_checkpoint
    from sacr2.train import CHECKPOINT

    path = Path(run_dir) / CHECKPOINT
    if not path.is_file():
        raise CheckpointError(f"{run_dir}: no checkpoint there (expected {CHECKPOINT}); nothing to evaluate")
    state = load_checkpoint(path)
    from sacr2.config_upgrade import upgrade

    return state, OmegaConf.create(upgrade(state["config"]))  # a checkpoint made before some keys existed


def build_agent(state: dict[str, Any], cfg: DictConfig, env, device: str):
    """The checkpoint's agent, for the dimensions of ``env`` (the run's task)."""
    from sacr2.agent import SACAgent
    from sacr2.envs import obs_act_dims
    from sacr2.train import agent_config

    obs_dim, act_dim = obs_act_dims(env)
    agent = SACAgent(obs_dim, act_dim, agent_config(cfg.algo, bool(cfg.buffer.per.sacfd)), device)
    agent.load_state_dict(state["agent"])
    return agent.eval()


def evaluate(run_dir: Path, options: dict[str, Any]) -> dict[str, Any]:
    """Run the evaluation, write eval/eval.json (and eval/eval.rrd), return the summary."""
    from sacr2.envs import make_env
    from sacr2.log.recording import Recording

    run_dir = Path(run_dir)
    state, cfg = load_run(run_dir)  # first: a folder without a checkpoint is refused before any work
    counters = dict(state["counters"])
    out = run_dir / "eval"
    out.mkdir(exist_ok=True)
    rrd = out / "eval.rrd"
    rrd.unlink(missing_ok=True)  # eval/ holds the latest evaluation only: no recording of another
    env = make_env(cfg.task, render=options["record"], num_envs=1)
    agent = build_agent(state, cfg, env, options["device"])
    demo_obs = None
    if options["noise"]:
        from sacr2.policy_noise import demo_observations

        demo_obs = demo_observations(state.get("replay", {}))
    del state  # the replay in it can be hundreds of MB
    # Its own recording id: opened beside run.rrd, the evaluation's rollouts stay apart from training's.
    rec = Recording(rrd, f"{run_dir.name}/eval") if options["record"] else None
    rollouts = []
    torch.manual_seed(options["seed"])  # policy=stochastic's noise: the same episodes at each call
    try:
        for i in range(options["episodes"]):
            r = rollout(env, agent, reset_seed(options["seed"], i), int(cfg.task.max_episode_steps),
                        options["device"], render=rec is not None, end_on_success=bool(cfg.task.end_on_success),
                        deterministic=options["policy"] == "deterministic")
            if rec is not None:
                _record(rec, i, r, counters)
            r.frames.clear()  # recorded: 100 episodes of frames would be ~1 GB in memory
            rollouts.append(r)
    finally:
        env.close()
        if rec is not None:
            rec.close()
    summary = {"run_dir": str(run_dir), "checkpoint": _checkpoint_info(counters),
               **summarise(rollouts, options["seed"], options["policy"]),
               "recording": rrd.name if rec is not None else None}
    if options["values"]:
        summary |= _values(agent, rollouts, summary["outcomes"])
    if options["noise"]:
        summary |= _noise(agent, rollouts, demo_obs, options["device"])
    (out / "eval.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _record(rec, episode: int, r: Rollout, counters: dict[str, Any]) -> None:
    # Recording.rollout stamps an episode with the training time of the agent (the same for all
    # of them here); the eval_episode timeline tells the episodes apart. It clears the time after.
    rec.stream.set_time("eval_episode", sequence=episode)
    rec.rollout(r.frames, r.tcp, r.points, r.qpos, r.success, int(counters["env_steps"]), int(counters["updates"]))


def _values(agent, rollouts: Sequence[Rollout], outcomes: list[dict[str, Any]]) -> dict[str, Any]:
    from sacr2.values import critic_values, profile_by_steps_to_go, slopes

    values = [critic_values(agent, r.obs, r.action) for r in rollouts]
    for outcome, q in zip(outcomes, values):
        outcome["q"] = [round(float(v), 4) for v in q]
    wins = [q for q, r in zip(values, rollouts) if r.success]
    profile = profile_by_steps_to_go(wins)
    return {"alpha": float(agent.alpha), "values_by_steps_to_go": profile, "value_slopes": slopes(profile)}


def _noise(agent, rollouts: Sequence[Rollout], demo_obs, device: str) -> dict[str, Any]:
    from sacr2.policy_noise import action_noise

    own = torch.as_tensor(np.concatenate([r.obs for r in rollouts]), device=device)
    sets = {"episodes": action_noise(agent.actor, own)}
    if demo_obs is not None:
        sets["demos"] = action_noise(agent.actor, demo_obs.to(device))
    return {"noise": sets}


def _checkpoint_info(counters: dict[str, Any]) -> dict[str, Any]:
    return {k: counters[k] for k in ("updates", "env_steps", "episodes", "finished") if k in counters}


def report(summary: dict[str, Any]) -> str:
    length = summary["mean_success_length"]
    ckpt = summary["checkpoint"]
    lines = [
        f"{summary['run_dir']}: checkpoint at {ckpt.get('updates')} updates, {ckpt.get('env_steps')} env steps",
        f"success rate {summary['success_rate']:.3f} [{summary['ci_low']:.3f}, {summary['ci_high']:.3f}] "
        f"(95% Wilson interval), {summary['successes']}/{summary['episodes']} episodes, seed {summary['seed']}",
        "mean length of successful episodes: " + (f"{length:.1f} env steps" if length is not None else "- (none)"),
    ]
    if "values_by_steps_to_go" in summary:
        rows = [r for r in summary["values_by_steps_to_go"] if r["episodes"] >= 3]
        lines.append("critic's value k steps before the success (mean over successes): "
                     + (", ".join(f"k={r['steps_to_go']} {r['mean']:.1f}" for r in rows) or "- (fewer than 3)"))
        lines.append("its change per step farther from the success (least squares): " + ", ".join(
            f"k={k} {'-' if v is None else f'{v:+.2f}'}" for k, v in summary["value_slopes"].items()))
    for where, n in summary.get("noise", {}).items():
        lines.append(f"policy noise on the {where}' {n['states']} states, per action dimension "
                     f"(entropy {n['entropy']:.2f}):")
        for name in ("mean_abs", "spread", "entropy_share"):
            lines.append(f"  {name:<13} " + " ".join(f"{v:6.2f}" for v in n[name]))
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    from sacr2.envs import UnknownTaskError
    from sacr2.log.checkpoint import CheckpointError

    try:
        run_dir, options = parse_args(list(sys.argv[1:] if argv is None else argv))
        torch.set_num_threads(1)  # one observation at a time: more threads only wait on each other
        summary = evaluate(run_dir, options)
    except (ConfigError, CheckpointError, UnknownTaskError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(report(summary))
    written = [run_dir / "eval" / "eval.json"] + ([run_dir / "eval" / "eval.rrd"] if summary["recording"] else [])
    print("wrote " + ", ".join(map(str, written)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
