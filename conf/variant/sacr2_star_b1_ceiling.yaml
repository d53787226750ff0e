# @package _global_
# SACR2* (b = 1) with its critic targets capped at the success reward, 100. An intervention, not in
# the paper: at b = R (1 - gamma) a success returns exactly R from each of its last N steps, so no
# return exceeds 100 and the cap cuts only overshoot. The pick study's test of whether SACR2*'s
# critics overshooting 100 (4 of its 8 runs there, one to 4565) is what keeps it behind SAC+Demo*
# (docs/pick.md); the same cap let SAC+Demo learn the grasp.
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 1.0
  value_ceiling: 100.0      # = task.success_reward (conf/task/reach.yaml, pick.yaml); a literal, as
                            # in sac_demo_ceiling
