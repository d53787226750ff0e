# @package _global_
# The paper's env-step budget (sec. 5: 1000 random steps + 130000 updates x 2 env steps = 261k env
# steps) at 1 update per env step after RLPD's 5000 random steps (variant=rlpd_low_alpha_utd1 and
# the learners built on it): 256000 updates.
defaults:
  - paper
  - _self_

budget:
  updates: 256000           # (261000 - 5000) env steps x 1 update per env step
