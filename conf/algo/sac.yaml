# @package _global_
# Plain SAC (Haarnoja et al. 2018): the base every preset composes on. Values the paper does not
# give are SAC's published defaults (Haarnoja et al. 2018b, table 1).
defaults:
  - override /demo: none

algo:
  name: sac
  gamma: 0.99               # Haarnoja et al. 2018b
  tau: 0.005                # Haarnoja et al. 2018b
  lr_actor: 3.0e-4          # Haarnoja et al. 2018b
  lr_critic: 3.0e-4
  lr_alpha: 3.0e-4
  actor_hidden: [256, 256]  # Haarnoja et al. 2018b
  critic_hidden: [256, 256] # Haarnoja et al. 2018b
  init_alpha: 1.0
  target_entropy: null      # null: target_entropy_per_dim * |A|
  target_entropy_per_dim: -1.0  # Haarnoja et al. 2018b: -|A|
  batch_size: 64            # paper sec. 5
  env_steps_per_update: 2   # paper sec. 5: replay ratio 32 with batch 64 = two env steps per update
  updates_per_round: 1      # updates after each env_steps_per_update env steps (update-to-data ratio 1/2)
  random_steps: 1000        # paper sec. 5: 1000 random interactions before training
  pretrain_updates: 0       # paper sec. 5 uses 3000 with demos (sac_demo)
  l2: 0.0                   # L2 on actor and critic weights (paper sec. 5, with demos)
  nstep:
    enabled: false          # L_n (SACfD), eq. 7
    n: 5                    # paper sec. 6
    weight: 1.0             # lambda_n, paper sec. 6
    demos_only: false       # L_n on the batch's demo samples only (the paper: on all of them); the
                            # screen's test of why L_n slows RLPD (docs/learners.md)
  bc:
    enabled: false          # L_BC (SACBC), eq. 8-9, on demo samples
    weight: 2.0             # lambda_BC, paper sec. 6
    q_filter: false         # paper sec. 6: off, it did significantly worse
  rewards:
    scheme: env             # env | sacr2 | sqil
    bonus: auto             # SACR2's b; auto = R / (N - 1) (paper sec. 4)
    relabel: true           # SACR2: relabel successful agent episodes (Algorithm 1)
    horizon: auto           # SACR2's N; auto = mean demo length, or horizon_no_demo without demos
    horizon_no_demo: 13     # N without demos: the planner's mean demo length here (12.6 over 1000 demos)
  reset_to_demo: 0.0        # fraction of episodes started from a demo state (SACBC); paper: 0.1
  value_floor: false        # Q targets >= the return observed after a success (MCAC, Wilcox et al.
                            # 2022; an extension, not in the paper: docs/horizon.md)
  value_ceiling: null       # Q targets <= this, the largest return the task pays; an intervention,
                            # not in the paper: docs/results.md, fig. 2 (variant sac_demo_ceiling)
  critics: 2                # E: SAC's clipped double Q (Fujimoto et al. 2018; Haarnoja et al. 2018b)
  layer_norm: false         # LayerNorm after each hidden layer of the critics (RLPD)
  target_subset: null       # M: the target's min over M random critics per update; null: all E (RLPD: 2)
  actor_q: min              # min | mean: the actor's objective over the critics (eq. 5: min; RLPD: mean)
  entropy_backup: true      # the -alpha log pi term in the target, eq. 3 (RLPD: false)
  compile: auto             # the update as one torch.compile graph (~40% faster on CPU; compiles first);
                            # auto: on for runs of >= 10000 updates with a C++ compiler (sacr2/agent/compile_choice.py)

buffer:
  per:
    enabled: false
    sacfd: false
