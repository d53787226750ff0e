# @package _global_
# RLPD (Ball et al., ICML 2023, "Efficient Online Reinforcement Learning with Offline Data") as
# ManiSkill ships it: examples/baselines/rlpd/configs/base_rlpd_ms3_sample_efficient.yml (the
# "sample-efficient" config, this preset) on StoneT2000/rfcl's SAC (rfcl/agents/sac/loss.py,
# sac.py, networks.py; rfcl/models/mlp.py). The "wall-time" config is variant=rlpd_walltime.
# Not the paper's: the learner most users reach for with demos, beside SAC+Demo* and the value floor.
# Differences from rfcl kept on purpose: the actor's log sigma is clamped to [-5, 2] (rfcl squashes
# it with tanh into the same range), layers start from torch's uniform init (rfcl: orthogonal),
# J(alpha) is on log alpha (rfcl: alpha (H - H_target), the same fixed point), and the critic loss
# sums over members (rfcl: mean; a factor E on the critic's learning signal, which Adam undoes).
defaults:
  - sac
  - override /demo: planner
  - override /buffer: two
  - _self_

algo:
  name: rlpd
  gamma: 0.9                # sac.discount
  tau: 0.005                # sac.tau
  lr_actor: 3.0e-4          # train.actor_lr
  lr_critic: 3.0e-4         # train.critic_lr
  lr_alpha: 3.0e-4          # rfcl ActorCritic.create: temperature_optim = optax.adam(3e-4)
  actor_hidden: [256, 256, 256]   # network.actor.arch_cfg.features (relu after each, output_activation)
  critic_hidden: [256, 256, 256]  # network.critic.arch_cfg.features
  layer_norm: true          # network.critic.arch_cfg.use_layer_norm: Dense -> LayerNorm -> relu
  critics: 10               # sac.num_qs
  target_subset: 2          # sac.num_min_qs: the target's min over 2 critics drawn without replacement
  actor_q: mean             # rfcl update_actor: q = qs.mean(axis=0)
  entropy_backup: false     # sac.backup_entropy
  init_alpha: 1.0           # sac.initial_temperature (learnable_temp: True)
  target_entropy: null
  target_entropy_per_dim: -0.5  # rfcl sac.py: target_entropy = -action_dim / 2
  batch_size: 256           # sac.batch_size
  random_steps: 5000        # sac.num_seed_steps (seed_with_policy: False: uniform random actions)
  env_steps_per_update: 1   # sac.steps_per_env x env.num_envs = 1 x 1 env steps a round ...
  updates_per_round: 16     # ... then sac.grad_updates_per_step updates: 16 per env step
  pretrain_updates: 0       # RLPD does not pre-train on the demos
  l2: 0.0                   # no weight decay (optax.adam)
  nstep:
    enabled: false
  bc:
    enabled: false

buffer:
  kind: two                 # symmetric sampling: rfcl sac.py samples batch_size/2 online and
  demo_fraction: 0.5        # batch_size/2 from the offline (demo) buffer for every update
  per:
    enabled: false          # uniform sampling in both buffers

demo:
  count: 1000               # train.num_demos
  initial: 1000             # the whole demo set is the offline buffer from the start
  ratio: 0.0                # and nothing is added later

task:
  success_reward: 1.0       # ManiSkill's sparse reward as RLPD trains on it (env.env_kwargs.reward_mode: sparse)
