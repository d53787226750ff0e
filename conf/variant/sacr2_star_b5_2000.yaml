# @package _global_
# SACR2* b = 5 with 2000 demos: the pool then lasts the whole run, so the replay's demo share stays
# at the paper's 10% (sec. 5) instead of falling once 1000 are used up (H4, docs/horizon.md).
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 5.0

demo:
  count: 2000
