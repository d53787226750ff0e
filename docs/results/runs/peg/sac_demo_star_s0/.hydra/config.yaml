task:
  id: PegInsertionSide-v1
  robot: panda_wristcam
  control_mode: pd_joint_delta_pos
  reward_mode: sparse
  max_episode_steps: 100
  end_on_success: true
  success_reward: 100.0
  num_envs: 1
  sim_backend: physx_cpu
  render_size: 256
  insert:
    pregrasp: 0.05
    height: 0.005
    settle_steps: 2
    close_steps: 5
    lift: 0.05
    standoff: 0.01
    refine: 3
    tolerance: 0.001
    push: 0.01
    v_max: 0.8
    a_max: 10.0
    insert_v_max: 0.3
buffer:
  kind: one
  capacity: 1000000
  demo_fraction: null
  per:
    enabled: true
    alpha: 0.4
    beta0: 0.6
    eps: 0.001
    sacfd: false
    lambda3: 1.0
    eps_demo: 1.0
demo:
  source: planner
  path: null
  count: 1000
  initial: 200
  ratio: 0.1
  seed: 0
  keep_failures: false
  hold: false
  max_attempts: null
  planner:
    ik_tol: 0.001
    ik_iters: 100
    ik_damping: 0.01
    ik_restarts: 10
    ik_null_gain: 0.1
    check_resolution: 0.01
    rrt_timeout: 1.0
    v_max: 0.6
    a_max: 4.0
    dt: 0.05
    goal_depth: null
    goal_samples: 1
algo:
  name: sac_demo_star
  gamma: 0.99
  tau: 0.005
  lr_actor: 0.0003
  lr_critic: 0.0003
  lr_alpha: 0.0003
  actor_hidden:
  - 256
  - 256
  critic_hidden:
  - 256
  - 256
  init_alpha: 1.0
  target_entropy: null
  target_entropy_per_dim: -1.0
  batch_size: 64
  env_steps_per_update: 2
  updates_per_round: 1
  random_steps: 1000
  pretrain_updates: 3000
  l2: 1.0e-05
  nstep:
    enabled: true
    'n': 5
    weight: 1.0
    demos_only: false
  bc:
    enabled: true
    weight: 2.0
    q_filter: false
  rewards:
    scheme: env
    bonus: auto
    relabel: true
    horizon: auto
    horizon_no_demo: 13
  reset_to_demo: 0.0
  value_floor: false
  value_ceiling: null
  critics: 2
  layer_norm: false
  target_subset: null
  actor_q: min
  entropy_backup: true
  compile: auto
budget:
  updates: 128000
  warmup_scale: 1.0
seed: 0
device: cpu
resume: null
torch_threads: 1
numerics: native
flush_denormal: true
train:
  checkpoint_every: 10000
  log_every: 250
  success_window: 100
eval:
  every: 10000
  episodes: 50
logger:
  spawn: false
  rollout_every: 500
  progress: false
  progress_every_s: 60
