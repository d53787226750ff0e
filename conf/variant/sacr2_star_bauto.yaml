# @package _global_
# SACR2* with the paper's rule b = R / (N - 1) (sec. 4), N the mean demo length.
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: auto
