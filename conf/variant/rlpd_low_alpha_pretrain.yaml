# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01, plus the paper's
# pre-training on the demos: 3000 updates before any online collection (sec. 5).
defaults:
  - rlpd_walltime_low_alpha

algo:
  pretrain_updates: 3000
