# @package _global_
# RLPD's wall-time config with this repository's value floor (algo.value_floor, docs/horizon.md):
# do the two ideas compose? An extension, not in RLPD or the paper.
defaults:
  - rlpd_walltime

algo:
  value_floor: true
