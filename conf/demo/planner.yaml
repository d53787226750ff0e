# Motion-planned demos (sacr2.demos): pinocchio IK -> straight joint path or OMPL RRTConnect ->
# toppra timing, executed in the env's own action space and recorded in ManiSkill's format.
# The file is generated once and reused while its parameters match (the cache key).
# Paper sec. 5: RLBench's demos, planned with OMPL.
source: planner
path: null          # null: outputs/demos/<env>_<robot>_r<radius>_box<low,high>_T<steps>_n<count>_s<seed>.h5
count: 1000         # paper sec. 5: 200 at the start + ~800 added over 130k updates = ~1000 demos in all
initial: 200        # paper sec. 5: the buffer is "initially filled with 200 demonstrations"
ratio: 0.1          # paper sec. 5: "kept thereafter at a ratio of 10% demonstration data"
seed: 0             # draws the demos' episode seeds (targets) and seeds IK restarts / OMPL
keep_failures: false  # true: also record episodes that did not succeed
hold: false         # true: each demo holds its last pose past its success to the time limit, as every
                    # episode runs in ManiSkill's setting (needs task.end_on_success=false; docs/learners.md)
max_attempts: null  # null: 2 * count + 10 planning attempts at most
planner:
  ik_tol: 0.001         # m, TCP-to-ball-centre distance of the IK goal
  ik_iters: 100
  ik_damping: 0.01      # DLS lambda
  ik_restarts: 10       # random restarts after the one from the start pose
  ik_null_gain: 0.1     # null-space pull towards the start pose (keeps the goal close)
  check_resolution: 0.01  # rad between collision checks along a joint segment
  rrt_timeout: 1.0      # s per RRTConnect query (used only when the straight joint path collides)
  v_max: 0.6            # rad/s; the +-0.1 rad/step delta controller saturates near 0.7 rad/s
  a_max: 4.0            # rad/s^2
  dt: 0.05              # s, the env's control period (20 Hz)
  goal_depth: null      # m inside the ball's near surface for the IK goal; null: its centre (planner_fast: 0.03)
  goal_samples: 1       # aim points tried with goal_depth; the quickest IK goal is kept (planner_fast: 32)
