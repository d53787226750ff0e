# @package _global_
# SACR2* with b = 0.5, below R (1 - gamma) = 1: a relabelled success k steps before its end then
# returns 50 + 50 gamma^k, so each step still costs (half of what 100 gamma^k charges). The pick
# study's test of why b = 1 keeps the demos' slow pace there (docs/pick.md).
defaults:
  - override /algo: sacr2_star

algo:
  rewards:
    bonus: 0.5
