# @package _global_
# Which learner to use with demos, on the paper's reach: RLPD's wall-time config, the same with
# the value floor, and with its temperature starting at 0.01 (variant=rlpd_walltime_low_alpha;
# docs/learners.md), beside sota's SAC+Demo* and value_floor's SAC+Demo* with the floor, at the
# paper's env-step budget (1000 random + 130000 updates x 2 = 261k env steps): 5000 random steps,
# then 128000 updates at 0.5 per env step. python -m sacr2 +experiment=rlpd -m
defaults:
  - override /budget: paper_rlpd

hydra:
  sweeper:
    params:
      variant: rlpd_walltime,rlpd_walltime_floor,rlpd_walltime_low_alpha
      seed: 0,1,2,3
  sweep:
    dir: multirun/rlpd
    subdir: ${hydra:runtime.choices.variant}_s${seed}
