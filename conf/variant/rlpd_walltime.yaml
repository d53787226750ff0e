# @package _global_
# RLPD's "wall-time" config: ManiSkill's examples/baselines/rlpd/configs/base_rlpd_ms3.yml, which
# differs from the sample-efficient one (algo=rlpd) in three values only.
# ManiSkill's train_ms3.py builds the ensemble with ActorCritic.create's default num_qs=10 and
# never passes sac.num_qs=2 on, so that script trains 10 critics and draws the target's 2 from
# members 0 and 1 only; this variant is the config as written (2 critics, both in the target).
defaults:
  - override /algo: rlpd

algo:
  critics: 2                # sac.num_qs
  target_subset: 2          # sac.num_min_qs: both members, no draw
  env_steps_per_update: 32  # sac.steps_per_env 4 x env.num_envs 8 env steps a round ...
  updates_per_round: 16     # ... then 16 updates: 0.5 updates per env step

task:
  num_envs: 8               # env.num_envs (env_type gym:cpu: one process each on the CPU simulation)
