# @package _global_
# SACR2 horizon study (docs/horizon.md): paper fig. 4 with N = 9, planner_fast's N, with the
# paper's b = R / (N - 1) and with b = 1. SAC's runs are no_demos' (it uses no demos).
# python -m sacr2 +experiment=no_demos_fast -m
hydra:
  sweeper:
    params:
      variant: sacr2_no_demo_n9,sacr2_no_demo_n9_b1
      seed: 0,1,2,3
  sweep:
    dir: multirun/no_demos_fast
    subdir: ${hydra:runtime.choices.variant}_s${seed}
