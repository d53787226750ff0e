# @package _global_
# The lead-learner screen (+experiment=screen): the best two changes combined, RLPD with its
# temperature from 0.01 at 1 update per env step (rlpd_low_alpha_utd1) plus pre-training on the
# demos (3000 updates, paper sec. 5; rlpd_low_alpha_pretrain). At the screen's 130k env steps that is
# 125000 updates (budget.updates), as for rlpd_low_alpha_utd1.
defaults:
  - rlpd_low_alpha_utd1

algo:
  pretrain_updates: 3000
