task:
  id: StackCube-v1
  robot: panda
  control_mode: pd_joint_delta_pos
  reward_mode: sparse
  max_episode_steps: 50
  end_on_success: true
  success_reward: 1.0
  num_envs: 8
  sim_backend: physx_cpu
  render_size: 256
  grasp:
    pregrasp: 0.03
    height: 0.01
    settle_steps: 2
    close_steps: 3
    lift: 0.07
    hover: 0.025
    drop: 0.002
    release_steps: 2
    clearance: 0.02
    v_max: 1.0
    a_max: 20.0
    travel_v_max: 0.8
buffer:
  kind: two
  capacity: 1000000
  demo_fraction: 0.5
  per:
    enabled: false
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
  initial: 1000
  ratio: 0.0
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
  name: rlpd
  gamma: 0.9
  tau: 0.005
  lr_actor: 0.0003
  lr_critic: 0.0003
  lr_alpha: 0.0003
  actor_hidden:
  - 256
  - 256
  - 256
  critic_hidden:
  - 256
  - 256
  - 256
  init_alpha: 0.01
  target_entropy: null
  target_entropy_per_dim: -0.5
  batch_size: 256
  env_steps_per_update: 32
  updates_per_round: 16
  random_steps: 5000
  pretrain_updates: 0
  l2: 0.0
  nstep:
    enabled: false
    'n': 5
    weight: 1.0
    demos_only: false
  bc:
    enabled: false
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
  layer_norm: true
  target_subset: 2
  actor_q: mean
  entropy_backup: false
  compile: auto
budget:
  updates: 247500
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
