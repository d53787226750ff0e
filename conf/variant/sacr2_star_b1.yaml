# @package _global_
# SACR2* with b = 1, the value the paper calls "practically unnoticeable" (sec. 6), the largest
# bonus that cannot make postponing the terminal +100 pay with gamma = 0.99: R (1 - gamma) = 1.
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 1.0
