# @package _global_
# SACR2* b = 5 with N = 9, planner_fast's N (mean demo length 8.61, rounded), on any demos: on the
# default demos (N = 13) it separates the horizon N (H2) from the demos' speed (H1), docs/horizon.md.
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 5.0
    horizon: 9
