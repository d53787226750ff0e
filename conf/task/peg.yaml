# ManiSkill's own PegInsertionSide-v1 (mani_skill/envs/tasks/tabletop/peg_insertion_side.py), used
# as registered: grasp the peg lying on the table (half length in [0.085, 0.125] m, half width in
# [0.015, 0.025] m, random position and yaw), and push its head into the side hole of a box (hole
# radius: the peg's half width + 3 mm; random position and yaw). Success
# (PegInsertionSideEnv.has_peg_inserted): the head, in the hole's frame, at most 1.5 cm short of
# the hole's centre along its axis and within its radius across it: inserted by half the box's depth.
# Robot base: the Panda at (-0.615, 0, 0), unrotated (PegInsertionSideEnv._load_agent and
# _initialize_episode; tasks/peg.py). The env rebuilds its scene at every reset of a single env
# (reconfiguration_freq=1): each episode draws new peg and box sizes.
id: PegInsertionSide-v1
robot: panda_wristcam       # the only robot PegInsertionSide-v1 supports (SUPPORTED_ROBOTS): the Panda with a wrist camera
control_mode: pd_joint_delta_pos   # 8-D: 7 arm joint deltas (+-0.1 rad, normalised to [-1, 1]) + gripper target
reward_mode: sparse         # ManiSkill's sparse mode is +1 on success; success_reward rescales it (sacr2.envs)
max_episode_steps: 100      # ManiSkill's registered horizon for PegInsertionSide-v1 (@register_env(..., max_episode_steps=100))
end_on_success: true        # paper: an episode ends at its first success (ManiSkill terminates on success too)
success_reward: 100.0       # paper sec. 5: "+100 if the robot reaches the ball and 0 otherwise", kept for this task
num_envs: 1
sim_backend: physx_cpu
render_size: 256            # human-view camera for logged rollouts (ManiSkill's default is 512)
# The motion-planned demos (demo=planner; tasks/peg_demo.py): a top-down grasp near the tail, the
# carry to the pre-insert pose, re-alignment on the peg's measured pose, the push.
insert:
  pregrasp: 0.05      # m above the grasp pose where the approach ends (ManiSkill's solution: 5 cm)
  height: 0.005       # m of the grasp's TCP above the peg's centre
  settle_steps: 2     # control periods at rest before closing and after each move (the drive lags the reference)
  close_steps: 5      # control periods at rest while the fingers close on the peg
  lift: 0.05          # m straight up with the peg before the carry
  standoff: 0.01      # m of the head in front of the hole at the pre-insert pose (ManiSkill's solution: 0.01)
  refine: 3           # re-alignments of the pre-insert pose on the measured peg, at most (ManiSkill's solution: 3)
  tolerance: 0.001    # m of measured misalignment (head and centre off the hole's axis) that needs no re-alignment
  push: 0.01          # m past the head-at-the-hole's-centre pose that the push aims (success is met on the way)
  v_max: 0.8          # rad/s: what the +-0.1 rad/step drive follows (faster, it falls behind the reference)
  a_max: 10.0         # rad/s^2
  insert_v_max: 0.3   # rad/s for the re-alignments and the push: the hole leaves 3 mm of clearance
