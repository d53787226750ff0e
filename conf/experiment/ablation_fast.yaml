# @package _global_
# SACR2 horizon study (docs/horizon.md): the loss and SACR2 panels of paper fig. 2 on demos timed
# like the agent. SAC+Demo + L_n + L_BC is sota_fast's SAC+Demo*.
# python -m sacr2 +experiment=ablation_fast -m
defaults:
  - override /demo: planner_fast

hydra:
  sweeper:
    params:
      variant: sac_demo,sac_demo_nstep,sac_demo_bc,sacr2
      seed: 0,1,2,3
  sweep:
    dir: multirun/ablation_fast
    subdir: ${hydra:runtime.choices.variant}_s${seed}
