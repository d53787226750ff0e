# @package _global_
# The lead-learner screen (+experiment=screen), the other way round: SAC+Demo* with RLPD's critics,
# as its wall-time config builds them (conf/algo/rlpd.yaml): LayerNorm in each hidden layer and the
# target's min over 2 of E = 2 critics. With E = 2 that target is SAC's own clipped double Q, so the
# change is LayerNorm; the rest (networks, gamma, reward 100, PER, L2, L_n, L_BC, the entropy backup,
# the actor on the min) stays SAC+Demo*'s.
# At the screen's 130k env steps that is 64500 updates (budget.updates).
defaults:
  - sac_demo_star

algo:
  layer_norm: true
  target_subset: 2
