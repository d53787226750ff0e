# @package _global_
# RLPD's wall-time config as ManiSkill's examples/baselines/rlpd/train_ms3.py runs it: that script
# builds the ensemble with rfcl's ActorCritic.create default num_qs=10 and never passes the config's
# sac.num_qs=2 on, so it trains 10 critics with the target's min over 2 of them (sac.num_min_qs).
# variant=rlpd_walltime is the config as written (2 critics). 10 critics cost ~4x an update here.
defaults:
  - rlpd_walltime

algo:
  critics: 10               # rfcl ActorCritic.create(num_qs=10), what train_ms3.py builds
  target_subset: 2          # sac.num_min_qs
