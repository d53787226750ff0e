# ManiSkill's own StackCube-v1 (mani_skill/envs/tasks/tabletop/stack_cube.py), used as registered:
# pick up the red cube A (4 cm, random yaw) and set it on the green cube B (4 cm, random yaw), both
# placed at random on the table, then let go. Success (StackCubeEnv.evaluate): A's centre within
# |(0.02, 0.02)| + 5 mm of B's in xy and one cube height (4 cm) +- 5 mm above it, A static
# (is_static(lin_thresh=1e-2, ang_thresh=0.5)), and A not grasped.
# Robot base: the Panda at (-0.615, 0, 0), unrotated (StackCubeEnv._load_agent; tasks/stack.py).
id: StackCube-v1
robot: panda                # Panda with its two-finger gripper (ManiSkill's default is panda_wristcam, the same arm with a camera)
control_mode: pd_joint_delta_pos   # 8-D: 7 arm joint deltas (+-0.1 rad, normalised to [-1, 1]) + gripper target
reward_mode: sparse         # ManiSkill's sparse mode is +1 on success; success_reward rescales it (sacr2.envs)
max_episode_steps: 50       # ManiSkill's registered horizon for StackCube-v1 (@register_env(..., max_episode_steps=50))
end_on_success: true        # paper: an episode ends at its first success (ManiSkill terminates on success too)
success_reward: 100.0       # paper sec. 5: "+100 if the robot reaches the ball and 0 otherwise", kept for this task
num_envs: 1
sim_backend: physx_cpu
render_size: 256            # human-view camera for logged rollouts (ManiSkill's default is 512)
# The motion-planned demos (demo=planner; tasks/stack_demo.py): A grasped top-down, matched to its
# yaw, carried over B, set on it and released.
grasp:
  pregrasp: 0.03      # m above the grasp pose where the approach ends (ManiSkill's solution: 5 cm, slower than 50 steps allow)
  height: 0.01        # m of the grasp's TCP above A's centre, so the fingertips keep off the padded table
  settle_steps: 2     # control periods at rest before closing and before opening (the drive lags the reference)
  close_steps: 3      # control periods at rest while the fingers close on A
  lift: 0.07          # m straight up with A: its bottom clears B's top plus clearance, so the carry is straight
  hover: 0.025        # m above the place pose where the carry ends and the straight placing starts
  drop: 0.002         # m between A's bottom and B's top when the fingers open (success allows 5 mm)
  release_steps: 2    # control periods at rest while the fingers open
  clearance: 0.02     # m the held cube keeps off B in the carry: the drive lags a fast carry by up to ~2 cm
  # Timing: the 50-step horizon leaves no time at the reach's 0.6 rad/s. The short straight moves at
  # the pick's 1 rad/s (conf/task/pick.yaml) and 20 rad/s^2 (a few cm: acceleration-limited); the
  # approach and the carry at travel_v_max, what the +-0.1 rad/step drive follows (faster, it
  # falls behind by up to 0.12 rad).
  v_max: 1.0          # rad/s
  a_max: 20.0         # rad/s^2
  travel_v_max: 0.8   # rad/s
