# @package _global_
# Does the value floor transfer to a grasp? SAC+Demo* with the Monte Carlo value floor
# (algo.value_floor, docs/horizon.md "A value instead of a bonus", an extension not in the paper)
# on ManiSkill's PickCube-v1, at the pick study's budget, beside +experiment=pick's SAC+Demo*
# (the same variant, task and budget as conf/experiment/value_floor.yaml and pick.yaml compose).
# python -m sacr2 +experiment=pick_floor -m
defaults:
  - override /task: pick
  - override /budget: paper_x2

hydra:
  sweeper:
    params:
      variant: sac_demo_star_floor
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick_floor
    subdir: ${hydra:runtime.choices.variant}_s${seed}
