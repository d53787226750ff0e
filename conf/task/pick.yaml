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
end_on_success: true        # the paper's setting: an episode ends at its first success (sec. 5). false: ManiSkill's
                            # (CPUGymWrapper(ignore_terminations=True)): every episode runs its time limit,
                            # reward at each solved step, nothing terminal (docs/learners.md)
sim_backend: physx_cpu
render_size: 256            # human-view camera for logged rollouts (ManiSkill's default is 512)
# The motion-planned grasp demos (demo=planner; tasks/pick_demo.py): top-down, matched to the cube's yaw.
grasp:
  pregrasp: 0.05      # m above the grasp pose where the approach ends and the straight descent starts
  height: 0.01        # m of the grasp's TCP above the cube's centre, so the fingertips keep off the padded table
  settle_steps: 2     # control periods at rest at the grasp pose before closing (the drive lags the reference)
  close_steps: 5      # control periods at rest while the fingers close on the cube
  lift: 0.05          # m straight up with the cube before the carry to the goal
  clearance: 0.005    # m the held cube's lowest point keeps above the (1 cm padded) table
  # The pick's timing, in place of demo.planner's v_max / a_max: at the reach's 0.6 rad/s and 4 rad/s^2
  # a pick takes 37-62 steps, past the 50-step horizon; above ~1 rad/s the drive lags the reference
  # by more than the grasp's margins (the descent overshoots onto the table).
  v_max: 1.0          # rad/s
  a_max: 10.0         # rad/s^2
