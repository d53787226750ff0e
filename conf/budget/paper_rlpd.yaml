# @package _global_
# The paper's env-step budget (sec. 5: 1000 random steps + 130000 updates x 2 env steps = 261k env
# steps) at RLPD's wall-time pace (variant=rlpd_walltime): 5000 random steps, then 128000 updates
# at 0.5 per env step.
defaults:
  - paper
  - _self_

budget:
  updates: 128000           # (261000 - 5000) env steps x 0.5 updates per env step
