"""One deterministic episode of a trained agent, with what a Rerun recording of it needs: the
logged rollouts of training (``Trainer.log_rollout``) and ``python -m sacr2.evaluate`` both run it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Rollout:
    """One episode, and what a recording of it needs."""

    reset_seed: int
    success: bool
    length: int  # env steps
    frames: list[np.ndarray]  # camera images, one before the first step and one after each
    tcp: np.ndarray  # [length + 1, 3] TCP positions
    qpos: np.ndarray  # [length + 1, dof] joint positions
    target: np.ndarray  # [3] ball centre


def rollout(env, agent, seed: int, max_steps: int, device: str, render: bool) -> Rollout:
    """One deterministic episode from a seeded reset; frames only when ``render``."""
    base = env.unwrapped
    obs, _ = env.reset(seed=seed)
    frames = [base.render()[0].cpu().numpy()] if render else []
    tcp, qpos, success, length = [], [], False, 0
    for length in range(1, max_steps + 1):
        tcp.append(base.agent.tcp.pose.p[0].cpu().numpy())
        qpos.append(base.agent.robot.get_qpos()[0].cpu().numpy())
        action = agent.act(obs.float().to(device), deterministic=True).cpu()
        obs, _, term, trunc, info = env.step(action)
        if render:
            frames.append(base.render()[0].cpu().numpy())
        if bool(term[0]) or bool(trunc[0]):
            success = bool(info["success"][0])
            break
    tcp.append(base.agent.tcp.pose.p[0].cpu().numpy())
    qpos.append(base.agent.robot.get_qpos()[0].cpu().numpy())
    return Rollout(seed, success, length, frames, np.stack(tcp), np.stack(qpos), base.target.pose.p[0].cpu().numpy())
