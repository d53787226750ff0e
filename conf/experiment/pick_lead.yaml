# @package _global_
# The lead learner of the screen (docs/learners.md, "The lead-learner screen") on the grasp,
# PickCube-v1: variant=rlpd_low_alpha_utd1_pretrain, 4 seeds, 261k env steps (budget
# paper_rlpd_utd1), evaluation every 10k env steps over 50 episodes. The screen's own two seeds
# (130k env steps, +experiment=screen) extend to this budget with
# python -m sacr2 resume=multirun/screen/rlpd_low_alpha_utd1_pretrain_sS budget.updates=256000.
# python -m sacr2 -m +experiment=pick_lead
defaults:
  - override /task: pick
  - override /budget: paper_rlpd_utd1

eval:
  every: 10000
  episodes: 50

hydra:
  sweeper:
    params:
      variant: rlpd_low_alpha_utd1_pretrain
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick_lead
    subdir: ${hydra:runtime.choices.variant}_s${seed}
