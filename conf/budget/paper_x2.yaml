# @package _global_
# Twice the paper's budget (sec. 5: 130000 training iterations, two environment steps each), the
# rest of it the paper's. The pick task needs it: its SAC+Demo* (seed 0) is at a rolling 0.19 at the
# paper's end and reaches 90% at 431k env steps (docs/results/runs/pick_budget; docs/tasks.md, the grasp).
defaults:
  - paper
  - _self_

budget:
  updates: 260000           # online updates, after the warm-up's pre-training updates
