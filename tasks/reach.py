"""ReachTarget-v1: reach a ball with the tip of a 7-DoF Panda stick (the paper's RLBench reach, sec. 5).

The robot (``panda_stick``: a Panda arm with a stick instead of a gripper) stands on ManiSkill's
table scene at x = -0.615 and always starts from the ``rest`` keyframe, without noise. Each episode
a visual-only ball of radius ``target_radius`` is placed uniformly in the box
``[target_low, target_high]`` (table frame = world frame here: the table top is z = 0) and stays
fixed. Success: the TCP (``panda_hand_tcp``, the stick tip) lies inside the ball,
``||tcp - target|| <= target_radius``. BaseEnv.step sets ``terminated = info["success"]``, so an
episode ends on success; the TimeLimit wrapper of ``gym.make`` truncates it at 100 steps.

Reward (``reward_mode``): ``"sparse"`` (default, the paper's) gives ``success_reward`` on a success
step and 0 otherwise; ``"dense"`` / ``"normalized_dense"`` add a distance shaping for experiments.

State observation (``obs_mode="state"``, flat float32 vector of 24 values)::

    [0:7]    arm joint positions qpos (rad)
    [7:14]   arm joint velocities qvel (rad/s)
    [14:17]  TCP position (m, world)
    [17:21]  TCP orientation, quaternion wxyz
    [21:24]  target (ball centre) position (m, world)

Differences from the paper: the paper's arm has 6 DoF and a 22-dim state that includes the
gripper; here the Panda has 7 arm joints and no gripper (24 dims). Actions are 7 joint-position
deltas in [-0.1, 0.1] rad (``pd_joint_delta_pos``, 20 Hz control, 100 Hz simulation).

The target's position lives only in its actor pose (no hidden Python attribute), so
``get_state_dict`` / ``set_state_dict`` round-trip the whole task state, which reset-to-demo needs.
Reset options: ``options={"target_pos": tensor[b, 3]}`` places the target instead of sampling it.
"""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np
import sapien
import torch

from mani_skill.agents.robots.panda.panda_stick import PandaStick
from mani_skill.envs.sapien_env import BaseEnv
from mani_skill.sensors.camera import CameraConfig
from mani_skill.utils import sapien_utils
from mani_skill.utils.building import actors
from mani_skill.utils.registration import register_env
from mani_skill.utils.scene_builder.table import TableSceneBuilder
from mani_skill.utils.structs import Pose
from mani_skill.utils.structs.types import Array

ENV_ID = "ReachTarget-v1"
# World position of the robot base (unrotated): where _load_agent puts it and the planner plans from.
ROBOT_BASE_POS = (-0.615, 0.0, 0.0)

# Slices of the flat state observation (see the module docstring).
OBS_QPOS = slice(0, 7)
OBS_QVEL = slice(7, 14)
OBS_TCP_POS = slice(14, 17)
OBS_TCP_QUAT = slice(17, 21)
OBS_TCP_POSE = slice(14, 21)
OBS_TARGET = slice(21, 24)
OBS_DIM = 24


@register_env(ENV_ID, max_episode_steps=100)
class ReachTargetEnv(BaseEnv):
    """Reach a visual ball with the Panda stick's tip; sparse reward by default."""

    SUPPORTED_ROBOTS = ["panda_stick"]
    # The first entry is the default reward mode: the paper's reward is fully sparse.
    SUPPORTED_REWARD_MODES = ("sparse", "dense", "normalized_dense", "none")
    agent: PandaStick

    def __init__(
        self,
        *args: Any,
        robot_uids: str = "panda_stick",
        target_radius: float = 0.05,
        target_low: Sequence[float] = (-0.1, -0.3, 0.1),
        target_high: Sequence[float] = (0.3, 0.3, 0.5),
        success_reward: float = 100.0,
        render_size: int = 256,
        **kwargs: Any,
    ) -> None:
        low = [float(v) for v in target_low]
        high = [float(v) for v in target_high]
        if len(low) != 3 or len(high) != 3 or any(lo > hi for lo, hi in zip(low, high)):
            raise ValueError(f"target box must be two 3-vectors with low <= high, got {low} and {high}")
        if target_radius <= 0:
            raise ValueError(f"target_radius must be positive, got {target_radius}")
        self.target_radius = float(target_radius)
        self.target_low = low
        self.target_high = high
        self.success_reward = float(success_reward)
        self.render_size = int(render_size)
        super().__init__(*args, robot_uids=robot_uids, **kwargs)

    @property
    def _default_sensor_configs(self) -> list[CameraConfig]:
        # State observations only: no sensor camera, so nothing is rendered in the training loop.
        return []

    @property
    def _default_human_render_camera_configs(self) -> CameraConfig:
        # From the front-left, high enough to see the robot base and the whole target box.
        pose = sapien_utils.look_at(eye=[0.75, 0.7, 0.7], target=[-0.2, 0.0, 0.2])
        return CameraConfig("render_camera", pose=pose, width=self.render_size, height=self.render_size,
                            fov=1.0, near=0.01, far=100)

    def _load_agent(self, options: dict) -> None:
        super()._load_agent(options, sapien.Pose(p=list(ROBOT_BASE_POS)))

    def _load_scene(self, options: dict) -> None:
        # robot_init_qpos_noise=0: the paper's robot always starts from the same pose.
        self.table_scene = TableSceneBuilder(env=self, robot_init_qpos_noise=0.0)
        self.table_scene.build()
        # Kinematic (not static) so its pose is part of get_state_dict; no collision shape so the
        # stick passes through it.
        self.target = actors.build_sphere(
            self.scene, radius=self.target_radius, color=np.array([220, 30, 30, 255]) / 255,
            name="target", body_type="kinematic", add_collision=False,
            initial_pose=sapien.Pose(p=[0.0, 0.0, 0.3]),
        )
        self._target_low = torch.tensor(self.target_low, dtype=torch.float32, device=self.device)
        self._target_high = torch.tensor(self.target_high, dtype=torch.float32, device=self.device)

    def _initialize_episode(self, env_idx: torch.Tensor, options: dict) -> None:
        with torch.device(self.device):
            b = len(env_idx)
            self.table_scene.initialize(env_idx)  # table pose + panda_stick rest keyframe (noise 0)
            if options.get("target_pos") is not None:
                # as_tensor keeps a given tensor's device: move it to the sim's (CPU or GPU).
                xyz = torch.as_tensor(options["target_pos"], dtype=torch.float32).to(self.device).reshape(-1, 3)
                if xyz.shape[0] != b:
                    raise ValueError(f"options['target_pos'] has {xyz.shape[0]} rows, {b} environments are reset")
            else:
                # torch.rand is seeded by BaseEnv.reset(seed=...) (fork_rng + manual_seed).
                xyz = self._target_low + torch.rand((b, 3)) * (self._target_high - self._target_low)
            self.target.set_pose(Pose.create_from_pq(p=xyz, q=[1, 0, 0, 0]))

    def tcp_to_target(self) -> torch.Tensor:
        """[num_envs] distance between the TCP and the ball centre."""
        return torch.linalg.norm(self.agent.tcp.pose.p - self.target.pose.p, dim=-1)

    def evaluate(self) -> dict[str, torch.Tensor]:
        dist = self.tcp_to_target()
        return {"success": dist <= self.target_radius, "tcp_to_target": dist}

    def _get_obs_extra(self, info: dict) -> dict[str, torch.Tensor]:
        # Key order fixes the flat layout: tcp_pose then target_pos (after agent qpos, qvel).
        return {"tcp_pose": self.agent.tcp.pose.raw_pose, "target_pos": self.target.pose.p}

    def compute_sparse_reward(self, obs: Any, action: Array, info: dict) -> torch.Tensor:
        return info["success"].to(torch.float32) * self.success_reward

    def compute_dense_reward(self, obs: Any, action: Array, info: dict) -> torch.Tensor:
        shaping = 1.0 - torch.tanh(5.0 * info["tcp_to_target"])
        return torch.where(info["success"], torch.full_like(shaping, 2.0), shaping)

    def compute_normalized_dense_reward(self, obs: Any, action: Array, info: dict) -> torch.Tensor:
        return self.compute_dense_reward(obs, action, info) / 2.0


def scene_points(base: ReachTargetEnv) -> dict[str, tuple[torch.Tensor, float]]:
    """{name: (positions [num_envs, 3], radius)} of the objects a logged rollout draws: the ball."""
    return {"target": (base.target.pose.p, base.target_radius)}
