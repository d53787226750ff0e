# @package _global_
# The lead-learner screen (+experiment=screen): the best two changes combined, RLPD with its
# temperature from 0.01 plus pre-training on the demos (3000 updates, paper sec. 5) and the value
# floor (algo.value_floor, docs/horizon.md); each alone reached 90% sooner than the base on both seeds.
defaults:
  - rlpd_low_alpha_pretrain

algo:
  value_floor: true
