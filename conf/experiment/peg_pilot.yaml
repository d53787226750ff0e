# @package _global_
# The pilot on PegInsertionSide-v1 (docs/tasks.md): seed 0 of SAC+Demo* and of RLPD with its
# temperature from 0.01, with the task's 1000 planned demos and evaluation every 10k env steps over
# 50 episodes, to set the task's budget for the 4-seed study. 500k env steps for RLPD (5000 random steps + 247500
# updates at 0.5 per env step); SAC+Demo*'s 1000 random steps end it at 496k. A run takes about
# 2 h two at a time on a 2-core AMD EPYC Zen 5 (the pick's pace); one still rising at its end
# extends in place: python -m sacr2 resume=multirun/peg_pilot/VARIANT_s0 budget.updates=N.
# Its env steps cost about 2.5x the stack's (it rebuilds its scene at every reset; sacr2.bench:
# 233 against 582 env steps/s in the training loop), so a run takes about 0.4 h more.
# python -m sacr2 -m +experiment=peg_pilot
defaults:
  - override /task: peg

budget:
  updates: 247500           # (500000 - 5000) env steps x 0.5 updates per env step

eval:
  every: 10000
  episodes: 50

hydra:
  sweeper:
    params:
      variant: sac_demo_star,rlpd_walltime_low_alpha
      seed: 0
  sweep:
    dir: multirun/peg_pilot
    subdir: ${hydra:runtime.choices.variant}_s${seed}
