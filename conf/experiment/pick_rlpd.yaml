# @package _global_
# Which learner to use with demos, on the grasp: RLPD's wall-time config (variant=rlpd_walltime,
# ManiSkill's own baseline), the same with this repository's value floor, and with its temperature
# starting at 0.01 (variant=rlpd_walltime_low_alpha; docs/learners.md), beside the pick
# study's SAC+Demo* (+experiment=pick) and SAC+Demo* with the value floor (+experiment=pick_floor).
# 261k env steps, as the reach's paper budget (1000 random + 130000 x 2): 5000 random steps, then
# 128000 updates at 0.5 per env step. ManiSkill's RLPD README: PickCube-v1 solved within 200k.
# python -m sacr2 +experiment=pick_rlpd -m
defaults:
  - override /task: pick
  - override /budget: paper_rlpd

hydra:
  sweeper:
    params:
      variant: rlpd_walltime,rlpd_walltime_floor,rlpd_walltime_low_alpha
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick_rlpd
    subdir: ${hydra:runtime.choices.variant}_s${seed}
