# @package _global_
# RLPD on the grasp in ManiSkill's own setting (docs/learners.md, "ManiSkill's setting"): episodes
# run their 50 steps whatever happens (CPUGymWrapper(ignore_terminations=True) and rfcl's
# ContinuousTaskWrapper), the sparse reward is 1 at every solved step, and a deterministic
# evaluation runs every 10k env steps over 50 episodes (train_ms3.py's eval_freq; ManiSkill reports
# eval/success_once). 200k env steps, as ManiSkill's RLPD README runs it (train.steps=200_000):
# 5000 random steps, then 97500 updates at 0.5 per env step. Three variants: the wall-time config
# as train_ms3.py builds it (10 critics), as written (2 critics), and with alpha from 0.01.
# python -m sacr2 +experiment=pick_rlpd_ms -m
defaults:
  - override /task: pick

task:
  end_on_success: false

eval:
  every: 10000              # train_ms3.py: eval_freq
  episodes: 50

budget:
  updates: 97500            # (200000 - 5000) env steps x 0.5 updates per env step

hydra:
  sweeper:
    params:
      variant: rlpd_walltime_ms,rlpd_walltime,rlpd_walltime_low_alpha
      seed: 0,1,2,3
  sweep:
    dir: multirun/pick_rlpd_ms
    subdir: ${hydra:runtime.choices.variant}_s${seed}
