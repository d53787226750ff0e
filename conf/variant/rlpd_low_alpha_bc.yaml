# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01, plus the
# paper's behaviour-cloning loss L_BC on demo samples (eq. 8-9; lambda_BC = 2, no Q-filter, paper sec. 6).
defaults:
  - rlpd_walltime_low_alpha

algo:
  bc:
    enabled: true
