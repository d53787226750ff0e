# @package _global_
# The paper's question on a second task (docs/pick.md): SAC, SAC+Demo, SAC+Demo*, SACR2
# and SACR2* on ManiSkill's PickCube-v1 with its motion-planned grasp demos (tasks/pick_demo.py).
# SACR2's b = 1 = R (1 - gamma), as the horizon study concludes (docs/horizon.md: any larger b makes
# postponing the terminal reward pay); N = auto, the pick demos' mean length.
# The budget is twice the paper's: SAC+Demo*'s seed 0 is at a rolling 0.19 at the paper's end and
# reaches 90% at 431k env steps (docs/results/runs/pick_budget). budget=smoke still shrinks it.
# python -m sacr2 +experiment=pick -m
defaults:
  - override /task: pick
  - override /budget: paper_x2

hydra:
  sweeper:
    params:
      variant: sac,sac_demo,sac_demo_star,sacr2_b1,sacr2_star_b1
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick
    subdir: ${hydra:runtime.choices.variant}_s${seed}
