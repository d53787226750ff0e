# Motion-planned demos timed like the agent (SACR2 horizon study, docs/horizon.md): the planner of
# planner.yaml, aimed just inside the ball instead of at its centre and driven as fast as the
# action space allows. On the 1000 demos: mean 8.61 steps (median 8, N = 9), against the default's
# 12.61 (median 12, N = 13); SAC+Demo*'s last 100 episodes succeed in a mean of 8.74 (median 8).
defaults:
  - planner
  - _self_

planner:
  goal_depth: 0.03    # m inside the ball's near surface: success is entering the ball, not its centre
  goal_samples: 32    # aim points tried; the IK goal kept is the one the speed-limited arm reaches first
  v_max: 2.0          # rad/s = the action space's bound (0.1 rad per 0.05 s step): every action saturates
                      # and the drive runs at its own limit (measured 0.6-0.86 rad/s per joint)
  a_max: 100.0        # rad/s^2: no braking worth a step before the goal (the drive reaches full speed in 1 step)
