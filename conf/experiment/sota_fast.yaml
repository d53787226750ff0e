# @package _global_
# SACR2 horizon study (docs/horizon.md): paper fig. 3 on demos timed like the agent
# (demo=planner_fast), with b = 1, 5, 10 and the paper's R / (N - 1), and b = 5 with a demo pool
# that lasts the run (H4). python -m sacr2 +experiment=sota_fast -m
defaults:
  - override /demo: planner_fast

hydra:
  sweeper:
    params:
      variant: sac_demo_star,sacr2_star_b1,sacr2_star_b5,sacr2_star_b10,sacr2_star_bauto,sacr2_star_b5_3400
      seed: 0,1,2,3
  sweep:
    dir: multirun/sota_fast
    subdir: ${hydra:runtime.choices.variant}_s${seed}
