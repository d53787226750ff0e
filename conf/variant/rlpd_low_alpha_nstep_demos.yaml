# @package _global_
# The lead-learner screen's probe of its L_n result (docs/learners.md): L_n (n = 5, lambda_n = 1) on
# the batch's demo half only. L_n's n-step returns are uncorrected for the policy that collected them;
# if the online half's returns (RLPD's early, mostly failing policy and its random steps) are what
# slows RLPD, this recovers the base's pace or better.
defaults:
  - rlpd_low_alpha_nstep

algo:
  nstep:
    demos_only: true
