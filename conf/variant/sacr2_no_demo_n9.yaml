# @package _global_
# SACR2 without demos (paper fig. 4) with N = 9, planner_fast's N, and b = R / (N - 1) = 12.5.
defaults:
  - sacr2_no_demo

algo:
  rewards:
    horizon_no_demo: 9
