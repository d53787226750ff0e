# @package _global_
# The lead-learner screen's probe of its L_BC result (docs/learners.md): L_BC at RLPD's reward scale.
# lambda_BC = 2 (paper sec. 6) weighs the BC loss against Q values of a success reward of 100; RLPD's
# is 1 (conf/algo/rlpd.yaml, task.success_reward), so the same weight makes L_BC 100 times as strong
# against the actor's Q term. 2 / 100 = 0.02 restores the paper's balance.
defaults:
  - rlpd_low_alpha_bc

algo:
  bc:
    weight: 0.02
