# @package _global_
# Why pre-training slows SAC+Demo here (docs/results.md, fig. 2): SAC+Demo with its Q targets
# capped at the largest return (variant sac_demo_ceiling), beside fig. 2's SAC+Demo with and
# without pre-training (experiment ablation). python -m sacr2 +experiment=pretrain_ceiling -m
hydra:
  sweeper:
    params:
      variant: sac_demo_ceiling
      seed: 0,1,2,3
  sweep:
    dir: multirun/pretrain_ceiling
    subdir: ${hydra:runtime.choices.variant}_s${seed}
