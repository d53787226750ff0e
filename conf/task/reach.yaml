# The reach task (tasks/reach.py), modelled on the paper's RLBench reach (paper, sec. 5).
id: ReachTarget-v1
robot: panda_stick          # 7-DoF Panda without gripper (ships in the mani-skill wheel); paper: 6-DoF arm
control_mode: pd_joint_delta_pos
max_episode_steps: 100      # paper sec. 5: "after 100 time-steps"
success_reward: 100.0       # paper sec. 5: "+100 if the robot reaches the ball and 0 otherwise"
target_radius: 0.05         # ball radius (m); smaller makes the task harder
# Box the ball is sampled in, table frame (robot base at x = -0.615); larger makes it harder.
target_low: [-0.1, -0.3, 0.1]
target_high: [0.3, 0.3, 0.5]
num_envs: 1
end_on_success: true        # the paper's setting: an episode ends at its first success (sec. 5). false: ManiSkill's
                            # (CPUGymWrapper(ignore_terminations=True)): every episode runs its time limit,
                            # reward at each solved step, nothing terminal (docs/learners.md)
sim_backend: physx_cpu
render_size: 256            # human-view camera for logged rollouts
