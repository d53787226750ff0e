# @package _global_
# SACR2 with b = 1 = R (1 - gamma): the largest bonus that cannot make postponing the terminal +100
# pay with gamma = 0.99 (docs/horizon.md, "What the rewards say"); the paper's b = R/(N-1) is sacr2.
defaults:
  - override /algo: sacr2

algo:
  rewards:
    bonus: 1.0
