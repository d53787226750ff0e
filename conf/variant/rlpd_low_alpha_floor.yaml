# @package _global_
# The lead-learner screen (+experiment=screen): RLPD with its temperature from 0.01, plus the value
# floor (algo.value_floor, docs/horizon.md). Each helped RLPD alone; do they compose?
defaults:
  - rlpd_walltime_low_alpha

algo:
  value_floor: true
