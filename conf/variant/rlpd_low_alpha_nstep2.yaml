# @package _global_
# The lead-learner screen's probe of its L_n result (docs/learners.md): L_n with n = 2 instead of the
# paper's 5 (sec. 6), on every sample: a shorter uncorrected return, so less of the collecting
# policy's bias in each target.
defaults:
  - rlpd_low_alpha_nstep

algo:
  nstep:
    n: 2
