# @package _global_
# RLPD's wall-time config with its temperature starting at 0.01 instead of ManiSkill's 1.0
# (sac.initial_temperature). With a reward of 1 and 0.5 updates per env step, alpha takes ~13k
# updates to fall from 1.0 to where the values outweigh the entropy term, and the policy stays at
# its widest meanwhile (docs/learners.md, "Why RLPD starts late"). This repository's pick for the
# grasp (docs/learners.md); not ManiSkill's config.
defaults:
  - rlpd_walltime

algo:
  init_alpha: 0.01
