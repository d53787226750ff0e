# @package _global_
# The pilot on PegInsertionSide-v1 (docs/tasks.md): seed 0 of SAC+Demo* and of RLPD with its
# temperature from 0.01, with the task's 1000 planned demos and evaluation every 10k env steps over
# 50 episodes, to set the task's budget for the 4-seed study. 261k env steps, the reach's and the
# grasp's study budget (5000 random steps + 128000 updates at 0.5 per env step), not the stack's
# 500k: here 10k env steps take about 2.7 min of SAC+Demo*'s run, a quarter of it the evaluation's
# 50 episodes of 100 steps (40-50 s; the env rebuilds its scene at every reset, sacr2.bench: 233
# against the stack's 582 env steps/s), so 500k would take about 2.3 h for SAC+Demo* and 3.3 h for
# RLPD, more than a machine is held; a run stopped on a fresh machine starts again whole. At 261k:
# about 1.2 h and 1.8 h two at a time on a 2-core AMD EPYC Zen 5. One still rising at its end
# extends in place: python -m sacr2 resume=multirun/peg_pilot/VARIANT_s0 budget.updates=N.
# python -m sacr2 -m +experiment=peg_pilot
defaults:
  - override /task: peg

budget:
  updates: 128000           # (261000 - 5000) env steps x 0.5 updates per env step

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
