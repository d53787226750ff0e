# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01 and the paper's
# 1000 random steps (sec. 5) instead of RLPD's 5000 (sac.num_seed_steps). At the screen's 130k env
# steps that is 64500 updates (budget.updates), not 62500.
defaults:
  - rlpd_walltime_low_alpha

algo:
  random_steps: 1000
