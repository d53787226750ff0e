"""The training loop: the one place that knows the environment, the replay, the agent and the logs.

    warm-up   algo.random_steps random interactions, then algo.pretrain_updates updates on the
              replay before any collection (paper sec. 5)
    online    budget.updates iterations of: algo.env_steps_per_update env steps, one SAC update

Every finished episode goes environment -> reward assignment (SACR2 / SQIL) -> n-step
transitions -> replay; demos enter the same way through the DemoFeeder.
"""
from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from sacr2.agent import SACAgent, SACConfig
from sacr2.agent.compile_choice import choose_compile
from sacr2.allocator import keep_freed_memory
from sacr2.collect import EpisodeCollector
from sacr2.demos import DemoFileError, obtain_demos
from sacr2.envs import make_env, obs_act_dims
from sacr2.episode import Episode, as_continuing
from sacr2.evaluation import COLUMNS as EVAL_COLUMNS
from sacr2.evaluation import Evaluator
from sacr2.keys import AGENT_FIELDS, KEYS
from sacr2.log.checkpoint import save_atomic
from sacr2.log.metrics import MetricsCSV, RollingRate
from sacr2.log.progress import progress_bar
from sacr2.log.recording import Recording
from sacr2.replay import DemoFeeder, RewardAssigner, build_replay, episode_transitions
from sacr2.rollout import rollout
from sacr2.schedule import scaled, updates_due
from sacr2.seeding import derive_seed, seed_everything

log = logging.getLogger("sacr2")

CHECKPOINT = "checkpoint.pt"
EVAL_CSV = "eval.csv"


class Preempted(Exception):
    """A requested stop reached the end of a loop iteration and its checkpoint is written."""


class DivergedError(RuntimeError):
    """A loss became NaN or infinite; the message names the loss and the checkpoint kept."""


def agent_config(algo: DictConfig, actor_term: bool, updates: int = 0) -> SACConfig:
    """The agent's settings from ``algo`` (a config of today's keys: ``sacr2.config_upgrade``
    reads older ones): each key that ``sacr2.keys`` declares with a SACConfig field sets it;
    ``updates`` (the run's) decides ``algo.compile=auto``; ``actor_term``: SACfD's priorities
    (``buffer.per.sacfd``) need the actor term."""
    # Plain values: the agent's settings are compared and hashed, which OmegaConf nodes are not.
    plain = {"algo": OmegaConf.to_container(algo, resolve=True)}
    fields = {}
    for key, field in AGENT_FIELDS.items():
        value = plain
        for part in key.split("."):
            value = value[part]
        convert = KEYS[key].convert
        fields[field] = convert(value, updates) if convert is not None else value
    return SACConfig(actor_term=actor_term, **fields)


@dataclass
class Counters:
    """Where a run stands. With the RNG states, the replay and the collector's state (episodes in
    flight) these are all a continuation needs: the phase and the next action follow."""

    env_steps: int = 0  # steps of finished episodes
    updates: int = 0  # all updates, pre-training included
    pretrain_updates: int = 0
    online_updates: int = 0
    online_steps: int = 0  # env steps (all sub-envs) after the warm-up: an update follows every k of them
    episodes: int = 0
    demos_loaded: bool = False
    finished: bool = False
    owed_updates: int = 0  # updates due by the last env step that the budget cut off (an extension does them first)
    evaluations: int = 0  # rows of eval.csv
    eval_due: int = 0  # multiples of eval.every env steps evaluated so far
    eval_step: int = -1  # env steps at the last evaluation


class Trainer:
    def __init__(self, cfg: DictConfig, run_dir: Path, checkpoint: dict | None = None) -> None:
        """``checkpoint``: a loaded checkpoint of this run to continue from (see ``state_dict``)."""
        resume = checkpoint is not None
        self.cfg = cfg
        self.run_dir = Path(run_dir)
        torch.set_num_threads(cfg.torch_threads)
        # Adam's moments of parameters whose gradient stays zero (dead ReLUs) decay into the
        # denormal range, where x86 arithmetic is ~100x slower: without this a paper run's updates
        # slow down ~4x after the first thousands. Values under 1e-38 become zero (they are noise).
        torch.set_flush_denormal(bool(cfg.flush_denormal))
        # Each update's activations are allocated anew: kept by malloc, they cost no page faults.
        keep_freed_memory()
        self.device = torch.device(cfg.device)
        self.generator = seed_everything(cfg.seed)
        algo = cfg.algo
        scale = cfg.budget.warmup_scale
        self.random_steps = scaled(algo.random_steps, scale)
        self.pretrain_updates = scaled(algo.pretrain_updates, scale)
        # Read on every step or update: OmegaConf attribute access costs ~75 us, plain values nothing.
        self.online_updates = int(cfg.budget.updates)
        self.batch_size = int(algo.batch_size)
        self.log_every, self.checkpoint_every = int(cfg.train.log_every), int(cfg.train.checkpoint_every)
        self.rollout_every = int(cfg.logger.rollout_every or 0)
        self.gamma, self.nstep_n = float(algo.gamma), int(algo.nstep.n)

        self.demos: list[Episode] = obtain_demos(cfg.demo, cfg.task)
        self.end_on_success = bool(cfg.task.end_on_success)
        if not self.end_on_success:  # ManiSkill's setting: no step is terminal, the demos' last neither
            self.demos = [as_continuing(d) for d in self.demos]
        self.env = make_env(cfg.task)
        self.obs_dim, self.act_dim = obs_act_dims(self.env)
        self._check_demos()
        space = self.env.unwrapped.single_action_space
        self.act_low = torch.as_tensor(space.low, dtype=torch.float32)
        self.act_high = torch.as_tensor(space.high, dtype=torch.float32)

        self.rewards = RewardAssigner.from_config(algo.rewards, self.demos, float(cfg.task.success_reward))
        # The budget the run's schedules were set for (PER's beta reaches 1 at its end, and
        # algo.compile=auto decides by it): a run's own, kept when resume= extends the budget.
        self.schedule_updates = schedule_updates(checkpoint) if resume else int(cfg.budget.updates)
        total = self.pretrain_updates + self.schedule_updates
        self.agent = SACAgent(self.obs_dim, self.act_dim, agent_config(algo, cfg.buffer.per.sacfd, total), self.device)
        log.info("update: %s (%s)", "compiled" if self.agent.cfg.compile else "eager",
                 choose_compile(algo.compile, total)[1])
        self.replay = build_replay(cfg.buffer, self.obs_dim, self.act_dim, self.device, total)
        self.feeder = DemoFeeder(self.demos, cfg.demo.initial, cfg.demo.ratio)
        self.collector = EpisodeCollector(
            self.env, lambda k: derive_seed(cfg.seed, "episode", k),
            self._start_from_demo if (self.demos and algo.reset_to_demo > 0) else None,
            end_on_success=self.end_on_success,
        )
        self.count = Counters()
        self.success_rate = RollingRate(cfg.train.success_window)
        self._checkpoint_due = False
        self._bar_postfix = 0.0
        self.stop_requested = False  # set by a signal handler: stop after this loop iteration
        if resume:
            self.load_state_dict(checkpoint)
            # said in train.log, so that a run's log tells a continuation from an uninterrupted run
            log.info("resumed from the checkpoint at %d updates, %d env steps (%d episodes)",
                     self.count.updates, self.count.env_steps, self.count.episodes)
        # Rows after the checkpoint are dropped, as are all rows of an earlier attempt that left no
        # checkpoint (a fresh start keeps 0): the run writes them again.
        self.metrics = MetricsCSV(self.run_dir / "metrics.csv", keep_rows=self.count.episodes)
        self.eval_every = int(cfg.eval.every)
        self.evaluator = Evaluator(cfg.task, cfg.eval.episodes, cfg.seed, cfg.device) if self.eval_every else None
        self.eval_csv = (MetricsCSV(self.run_dir / EVAL_CSV, keep_rows=self.count.evaluations,
                                    columns=EVAL_COLUMNS) if self.eval_every else None)
        self.rec = Recording(self.run_dir / "run.rrd", self.run_dir.name, spawn=cfg.logger.spawn, append=resume)
        self.rec.stream.log("config", _config_doc(cfg), static=True)
        self._eval_env = None
        self._last_update_metrics: dict[str, torch.Tensor] = {}
        self._nonfinite: torch.Tensor | None = None  # per loss: ever NaN/inf since the last check
        self._clock = (time.perf_counter(), 0, 0)

    # -- data into the replay ------------------------------------------------------------------
    def _check_demos(self) -> None:
        for ep in self.demos[:1]:
            if (ep.obs_dim, ep.act_dim) != (self.obs_dim, self.act_dim):
                raise DemoFileError(f"demo.path={self.cfg.demo.path}: demos have obs/action dims "
                                    f"{(ep.obs_dim, ep.act_dim)}, the task has {(self.obs_dim, self.act_dim)}")

    def _store(self, episode: Episode) -> int:
        rewards = self.rewards(episode)
        relabelled = int((rewards != episode.reward).sum())
        tr = episode_transitions(episode, rewards, self.gamma, self.nstep_n)
        self.replay.add({k: v.to(self.device) for k, v in tr.items()})
        return relabelled

    def _top_up_demos(self) -> None:
        for demo in self.feeder.due(self.replay.agent_count, self.replay.demo_count):
            self._store(demo)

    def _start_from_demo(self, env, k: int, env_idx: int) -> torch.Tensor | None:
        """SACBC's reset to demonstrations: a fraction of episodes start from a random state of a
        random demo, with that demo's target (paper sec. 6)."""
        from sacr2.demos import reset_to_demo

        rng = np.random.default_rng(derive_seed(self.cfg.seed, "reset_to_demo", k))
        if rng.random() >= self.cfg.algo.reset_to_demo:
            return None
        demo = self.demos[int(rng.integers(len(self.demos)))]
        batched = env.unwrapped.num_envs > 1  # then reset only sub-env env_idx
        # a state before the demo's success: all but its last, unless it holds the success (demo.hold)
        return reset_to_demo(env, demo, int(rng.integers(demo.steps_to_success)),
                             env_idx=torch.tensor([env_idx]) if batched else None)

    # -- one env step, one update ----------------------------------------------------------------
    def _act(self, random: bool) -> torch.Tensor:
        n = self.collector.num_envs
        if random:
            u = torch.rand(n, self.act_dim, generator=self.generator)
            return self.act_low + (self.act_high - self.act_low) * u
        action = self.agent.act(self.collector.current_obs().to(self.device)).cpu()
        if not math.isfinite(float(action.sum())):  # a diverged policy (NaN/inf anywhere makes the sum so)
            self._check_finite()
            raise DivergedError(f"the policy's action became NaN or infinite by update {self.count.updates}")
        return action

    def _env_step(self, random: bool) -> None:
        for episode in self.collector.step(self._act(random)):
            self.count.env_steps += len(episode)
            relabelled = self._store(episode)
            self._top_up_demos()
            self._log_episode(episode, relabelled)
        if self.eval_every and self.env_steps // self.eval_every > self.count.eval_due:
            self.count.eval_due = self.env_steps // self.eval_every
            self.evaluate()

    def evaluate(self) -> None:
        """One evaluation (sacr2.evaluation): a row of eval.csv, eval/* scalars, its cost in train.log."""
        result = self.evaluator(self.agent)
        self.count.evaluations += 1
        self.count.eval_step = self.env_steps
        self.eval_csv.write(result.row(self.env_steps, self.count.updates))
        self.rec.scalars(result.scalars(), self.env_steps, self.count.updates)
        log.info("evaluation at %d env steps: success_once %.2f, success_at_end %.2f over %d episodes (%.1f s)",
                 self.env_steps, result.success_once, result.success_at_end, result.episodes, result.seconds)

    def _maybe_checkpoint(self) -> None:
        """Checkpoints are taken between loop iterations: the loop's position follows from the
        counters, and the collector's state holds the episodes in flight."""
        if self._checkpoint_due:
            self.save_checkpoint()
            if self.stop_requested:
                raise Preempted

    @property
    def env_steps(self) -> int:
        return self.count.env_steps + self.collector.steps_in_episode

    def _update(self) -> bool:
        if len(self.replay) < self.batch_size:
            return False
        batch = self.replay.sample(self.batch_size, self.generator)
        result = self.agent.update(batch)
        self.replay.update_priorities(batch["index"], result.td_error, result.actor_term)
        self.count.updates += 1
        self._last_update_metrics = result.metrics
        # Non-finite losses are remembered on the device and looked at when the host syncs anyway.
        losses = torch.stack([v for k, v in result.metrics.items() if k.startswith("loss/")])
        self._nonfinite = ~torch.isfinite(losses) if self._nonfinite is None else self._nonfinite | ~torch.isfinite(losses)
        if self.count.updates % self.log_every == 0:
            self._log_update()
        if self.count.updates % self.checkpoint_every == 0:
            self._checkpoint_due = True
        return True

    # -- logging ---------------------------------------------------------------------------------
    def _log_episode(self, episode: Episode, relabelled: int) -> None:
        self.count.episodes += 1
        rate = self.success_rate.add(float(episode.success))
        row = {
            "episode": self.count.episodes, "env_step": self.count.env_steps, "update": self.count.updates,
            "success": episode.success, "return": float(episode.reward.sum()), "length": len(episode),
            "success_rate": rate, "demo_transitions": self.replay.demo_count, "relabelled": relabelled,
            "success_at_end": episode.success_at_end,
            "success_step": episode.first_success + 1 if episode.success else None,
        }
        self.metrics.write(row)
        self.rec.scalars({"train/success_rate": rate, "train/success": float(episode.success),
                          "train/return": row["return"], "train/length": len(episode),
                          "replay/demo_transitions": self.replay.demo_count,
                          "replay/relabelled": relabelled}, self.count.env_steps, self.count.updates)
        self._bar_postfix = rate
        every = self.rollout_every
        if every and self.count.episodes % every == 0:
            self.log_rollout()

    def _check_finite(self) -> None:
        if self._nonfinite is None or not bool(self._nonfinite.any()):
            return
        names = [k for k in self._last_update_metrics if k.startswith("loss/")]
        bad = [n for n, flag in zip(names, self._nonfinite.tolist()) if flag]
        kept = self.run_dir / CHECKPOINT
        where = f"the last good checkpoint is kept: {kept}" if kept.exists() else "no checkpoint was written"
        raise DivergedError(f"{', '.join(bad)} became NaN or infinite by update {self.count.updates}; "
                            f"training stopped ({where})")

    def _log_update(self) -> None:
        self._check_finite()
        values = {k: float(v) for k, v in self._last_update_metrics.items()}  # one host sync per log
        values.update({f"replay/{k}": v for k, v in self.replay.stats().items()})
        now, steps0, upd0 = self._clock
        t = time.perf_counter()
        if t > now:
            values["throughput/updates_per_s"] = (self.count.updates - upd0) / (t - now)
            values["throughput/env_steps_per_s"] = (self.env_steps - steps0) / (t - now)
        self._clock = (t, self.env_steps, self.count.updates)
        self.rec.scalars(values, self.env_steps, self.count.updates)

    def log_rollout(self) -> None:
        """One deterministic evaluation episode in a separate rendering env (training state untouched)."""
        if self._eval_env is None:
            self._eval_env = make_env(self.cfg.task, render=True, num_envs=1)
        env = self._eval_env
        ep = rollout(env, self.agent, derive_seed(self.cfg.seed, "rollout", self.count.episodes),
                     int(self.cfg.task.max_episode_steps), self.device, render=True,
                     end_on_success=self.end_on_success)
        self.rec.rollout(ep.frames, ep.tcp, ep.points, ep.qpos, ep.success, self.env_steps, self.count.updates)

    # -- checkpoints -----------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {
            "counters": vars(self.count).copy(),
            "agent": self.agent.state_dict(),
            "optimizers": {name: getattr(self.agent, name).state_dict()
                           for name in ("actor_opt", "critic_opt", "alpha_opt")},
            "replay": self.replay.state_dict(),
            "feeder": self.feeder.state_dict(),
            "collector": self.collector.state_dict(),
            "success_rate": self.success_rate.state_dict(),
            "rng": {"torch": torch.get_rng_state(), "replay": self.generator.get_state()},
            "config": OmegaConf.to_container(self.cfg, resolve=True),
            "schedule_updates": self.schedule_updates,
        }

    def load_state_dict(self, state: dict) -> None:
        self.count = Counters(**state["counters"])
        self.collector.load_state_dict(state["collector"])  # first: it steps the env, not the RNGs
        self.agent.load_state_dict(state["agent"])
        for name, opt_state in state["optimizers"].items():
            getattr(self.agent, name).load_state_dict(opt_state)
        self.replay.load_state_dict(state["replay"])
        self.feeder.load_state_dict(state["feeder"])
        self.success_rate.load_state_dict(state["success_rate"])
        torch.set_rng_state(state["rng"]["torch"])
        self.generator.set_state(state["rng"]["replay"])

    def save_checkpoint(self) -> None:
        self._check_finite()  # never overwrite a good checkpoint with a diverged agent
        self._checkpoint_due = False
        save_atomic(self.state_dict(), self.run_dir / CHECKPOINT)
        self.rec.flush()

    # -- the run ---------------------------------------------------------------------------------
    def request_stop(self) -> None:
        """Checkpoint at the end of this loop iteration, then stop (a preempted Slurm job, Ctrl-C)."""
        self.stop_requested = True
        self._checkpoint_due = True

    def run(self) -> Counters:
        cfg, count = self.cfg, self.count
        bar = progress_bar(self.pretrain_updates + cfg.budget.updates, f"{cfg.algo.name} s{cfg.seed}",
                           cfg.logger.progress, status=lambda: (self.env_steps, self._bar_postfix),
                           every_s=float(cfg.logger.progress_every_s),
                           initial=count.pretrain_updates + count.online_updates)
        try:
            self._run_phases(bar)
            count.finished = True
            if self.eval_every and self.env_steps != count.eval_step:
                self.evaluate()  # the final policy, as ManiSkill evaluates at the end too
            self.save_checkpoint()
            if cfg.logger.rollout_every:
                self.log_rollout()
        except Preempted:
            pass
        finally:
            bar.close()
            self.close()
        return count

    def _run_phases(self, bar) -> None:
        cfg, count = self.cfg, self.count
        # a round: k env steps, then u updates (update-to-data ratio u / k; paper sec. 5: k = 2, u = 1)
        k, u = cfg.algo.env_steps_per_update, cfg.algo.updates_per_round
        if not count.demos_loaded:
            for demo in self.feeder.initial():
                self._store(demo)
            count.demos_loaded = True
        while self.env_steps < self.random_steps:  # paper sec. 5: random interactions
            self._env_step(random=True)
            self._maybe_checkpoint()
        while count.pretrain_updates < self.pretrain_updates:  # paper sec. 5: pre-training
            if not self._update():
                break  # nothing to pre-train on (no demos, no random steps)
            count.pretrain_updates += 1
            bar.update(1)
            self._maybe_checkpoint()
        n = self.collector.num_envs  # one collector step is n env steps
        if count.online_updates < self.online_updates:
            self._online_updates(bar, count.owed_updates)  # an extended budget: what the old one cut off
        while count.online_updates < self.online_updates:
            self._env_step(random=False)
            due = updates_due(count.online_steps, n, k, u)
            count.online_steps += n
            self._online_updates(bar, due)
            self._maybe_checkpoint()

    def _online_updates(self, bar, due: int) -> None:
        count = self.count
        count.owed_updates = 0
        for i in range(due):
            if count.online_updates >= self.online_updates:
                count.owed_updates = due - i
                break
            if not self._update():
                break
            count.online_updates += 1
            bar.update(1)
            if count.online_updates % 50 == 0:
                bar.set_postfix(success=f"{self._bar_postfix:.2f}", steps=self.env_steps, refresh=False)

    def close(self) -> None:
        self.metrics.close()
        if self.eval_csv is not None:
            self.eval_csv.close()
        if self.evaluator is not None:
            self.evaluator.close()
        self.rec.close()
        self.env.close()
        if self._eval_env is not None:
            self._eval_env.close()


def schedule_updates(checkpoint: dict) -> int:
    """The budget (``budget.updates``) a checkpointed run's schedules were set for."""
    return int(checkpoint.get("schedule_updates", checkpoint["config"]["budget"]["updates"]))


def _config_doc(cfg: DictConfig):
    import rerun as rr

    return rr.TextDocument(OmegaConf.to_yaml(cfg), media_type=rr.MediaType.MARKDOWN)
