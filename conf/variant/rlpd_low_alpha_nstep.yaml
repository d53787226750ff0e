# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01, plus the
# paper's n-step loss L_n (eq. 7; n = 5, lambda_n = 1, paper sec. 6).
defaults:
  - rlpd_walltime_low_alpha

algo:
  nstep:
    enabled: true
