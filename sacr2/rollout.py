"""One deterministic episode of a trained agent, with what a Rerun recording of it needs: the
logged rollouts of training (``Trainer.log_rollout``) and ``python -m sacr2.evaluate`` both run it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Rollout:
    """One episode, and what a recording of it needs."""

    reset_seed: int
    success: bool  # solved at any step (ManiSkill's success_once)
    length: int  # env steps
    frames: list[np.ndarray]  # camera images, one before the first step and one after each
    tcp: np.ndarray  # [length + 1, 3] TCP positions
    qpos: np.ndarray  # [length + 1, dof] joint positions
    points: dict[str, tuple[np.ndarray, float]]  # the task's objects (task_registry.scene_points): ([length + 1, 3], radius)
    obs: np.ndarray  # [length, O] the agent's observation before each action
    action: np.ndarray  # [length, A] the actions taken
    success_at_end: bool = False  # solved after the last step
    ret: float = 0.0  # the undiscounted sum of the env's rewards


def rollout(env, agent, seed: int, max_steps: int, device: str, render: bool,
            end_on_success: bool = True, deterministic: bool = True) -> Rollout:
    """One episode from a seeded reset, acting with the mean action (``deterministic``) or, as in
    training, a sample of the policy; frames only when ``render``. It ends at the
    env's termination (its success) or time limit; with ``end_on_success=False`` (ManiSkill's
    setting, ``task.end_on_success``) at the time limit only."""
    from sacr2.task_registry import scene_points

    base = env.unwrapped
    obs, _ = env.reset(seed=seed)
    frames = [base.render()[0].cpu().numpy()] if render else []
    tcp, qpos, points, seen, taken, success, length = [], [], [], [], [], False, 0
    solved, ret = False, 0.0

    def look() -> None:
        tcp.append(base.agent.tcp.pose.p[0].cpu().numpy())
        qpos.append(base.agent.robot.get_qpos()[0].cpu().numpy())
        points.append({k: (p[0].cpu().numpy(), r) for k, (p, r) in scene_points(base).items()})

    for length in range(1, max_steps + 1):
        look()
        action = agent.act(obs.float().to(device), deterministic=deterministic).cpu()
        seen.append(obs[0].float().cpu().numpy())
        taken.append(action[0].numpy())
        obs, reward, term, trunc, info = env.step(action)
        ret += float(np.asarray(reward).reshape(-1)[0])
        solved = bool(info["success"][0])
        success = success or solved
        if render:
            frames.append(base.render()[0].cpu().numpy())
        if (end_on_success and bool(term[0])) or bool(trunc[0]):
            break
    look()
    paths = {k: (np.stack([p[k][0] for p in points]), r) for k, (_, r) in points[0].items()}
    return Rollout(seed, success, length, frames, np.stack(tcp), np.stack(qpos), paths, np.stack(seen),
                   np.stack(taken), solved, ret)
