# @package _global_
# The lead learner of the screen (docs/learners.md, "The lead-learner screen") on the paper's reach:
# RLPD with its temperature from 0.01 at 1 update per env step, with 3000 pre-training updates
# (variant=rlpd_low_alpha_utd1_pretrain), 4 seeds, at the paper's 261k env steps (budget
# paper_rlpd_utd1), with evaluation every 10k env steps over 50 episodes. Its reference on the reach
# is SAC+Demo* with the value floor, 22.8k env steps to 90% (+experiment=value_floor).
# python -m sacr2 -m +experiment=lead
defaults:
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
    dir: multirun/lead
    subdir: ${hydra:runtime.choices.variant}_s${seed}
