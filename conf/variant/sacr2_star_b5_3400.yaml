# @package _global_
# SACR2* b = 5 with a demo pool that lasts the whole run (H4, docs/horizon.md): the mixer adds demos
# to hold the paper's 10% share (sec. 5), which needs 0.1/0.9 x 261,000 env steps / 8.61 steps per
# planner_fast demo = 3,370 demos; the default 1000 run out at ~77,500 env steps (and 2000, the
# issue's first figure, at ~155,000).
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 5.0

demo:
  count: 3400
