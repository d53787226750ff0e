# @package _global_
# The lead-learner screen on the grasp (docs/learners.md, "The lead-learner screen"): RLPD with its
# temperature from 0.01 (variant=rlpd_walltime_low_alpha, the base) plus one change at a time, and
# SAC+Demo* with RLPD's critics the other way round; seeds 0 and 1, to 130k env steps.
# The base's own 130k are the first 62500 updates of docs/results/runs/pick_rlpd_init_alpha_full
# (RLPD has no schedule that depends on the budget), so it is not run again.
# 130k env steps = 5000 random + 62500 updates x 2 env steps. Four variants pace otherwise and need
# their own budget.updates: rlpd_low_alpha_random1000 and sac_demo_star_rlpd_critics 64500
# ((130000 - 1000) / 2), rlpd_low_alpha_utd1 and rlpd_low_alpha_utd1_pretrain 125000 ((130000 - 5000) x 1).
# python -m sacr2 -m +experiment=screen variant=rlpd_low_alpha_floor seed=0,1
defaults:
  - override /task: pick

budget:
  updates: 62500

hydra:
  sweeper:
    params:
      variant: rlpd_low_alpha_floor,rlpd_low_alpha_nstep,rlpd_low_alpha_bc,rlpd_low_alpha_pretrain
      seed: 0,1
  sweep:
    dir: multirun/screen
    subdir: ${hydra:runtime.choices.variant}_s${seed}
