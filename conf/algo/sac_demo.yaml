# @package _global_
# SAC+Demo, the paper's baseline (sec. 5): SAC with demonstrations in the buffer and all of the
# section-5 modifications.
defaults:
  - sac
  - override /demo: planner
  - _self_

algo:
  name: sac_demo
  pretrain_updates: 3000    # paper sec. 5: 3000 pre-training iterations before collecting data
  l2: 1.0e-5                # paper sec. 5 "L2 regularization on the weights"; value not given (docs/glossary.md, L2)

buffer:
  per:
    enabled: true           # paper sec. 5: sampled with prioritised experience replay
