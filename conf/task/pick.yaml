# ManiSkill's own PickCube-v1 (mani_skill/envs/tasks/tabletop/pick_cube.py), used as registered:
# grasp a 4 cm cube placed at random on the table (random yaw) and carry it to a random goal point
# up to 30 cm above it; success is the cube within 2.5 cm of the goal with the arm at rest.
id: PickCube-v1
robot: panda                # Panda with its two-finger gripper
control_mode: pd_joint_delta_pos   # 8-D: 7 arm joint deltas (+-0.1 rad, normalised to [-1, 1]) + gripper target
reward_mode: sparse         # ManiSkill's sparse mode is +1 on success; success_reward rescales it (sacr2.envs)
max_episode_steps: 50       # ManiSkill's registered horizon for PickCube-v1
success_reward: 100.0       # paper sec. 5: "+100 if the robot reaches the ball and 0 otherwise", kept for this task
num_envs: 1
sim_backend: physx_cpu
render_size: 256            # human-view camera for logged rollouts (ManiSkill's default is 512)
