# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01 at 1 update per
# env step (32 updates after each round of 32 env steps) instead of 0.5: twice the updates. At the
# screen's 130k env steps that is 125000 updates (budget.updates).
defaults:
  - rlpd_walltime_low_alpha

algo:
  updates_per_round: 32
