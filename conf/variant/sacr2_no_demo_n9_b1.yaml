# @package _global_
# SACR2 without demos with N = 9 and b = 1 = R (1 - gamma): no bonus can outweigh the +100 (H3).
defaults:
  - sacr2_no_demo_n9

algo:
  rewards:
    bonus: 1.0
