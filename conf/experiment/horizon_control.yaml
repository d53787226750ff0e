# @package _global_
# SACR2 horizon study (docs/horizon.md): SACR2* b = 5 on the default demos with planner_fast's
# N = 9 instead of their own 13. python -m sacr2 +experiment=horizon_control -m
hydra:
  sweeper:
    params:
      variant: sacr2_star_b5_n9
      seed: 0,1,2,3
  sweep:
    dir: multirun/horizon_control
    subdir: ${hydra:runtime.choices.variant}_s${seed}
