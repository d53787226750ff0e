# python -m sacr2.bench [key=value ...] (Hydra overrides; make bench ARGS="..."): throughput of the
# SAC update against stable-baselines3's and against the floor (the update's matrix products
# alone), of the environment raw and inside the training loop, and of the demo generator, with a
# budget=paper run extrapolated from them. A table on stdout; everything in a JSON file.
quick: false              # true: a run of under 3 minutes (the sizes of quick_sizes)
out: null                 # the JSON file; null: outputs/bench/<date>_<time>.json
threads: [1, all]         # torch intra-op threads for the update measurements; all = every core
# Sizes; null takes the value from full_sizes, or from quick_sizes with quick=true.
repeats: null             # interleaved rounds per measurement: figures are medians over rounds
updates: null             # updates per implementation per round
env_steps: null           # env steps per round, raw and in the loop
demos: null               # demos generated for the demo rate; 0 skips it
replay_fill: null         # transitions in each replay (and in stable-baselines3's buffer)
max_round_s: null         # a round of one implementation stops early after this long (a loaded machine)
replicas: null            # instances of each eager update runner sharing its rounds: two identical agents
                          # can differ by 10-25% in updates/s with where their memory landed
full_sizes: {repeats: 21, updates: 50, env_steps: 150, demos: 5, replay_fill: 100000, max_round_s: 3.0, replicas: 6}
quick_sizes: {repeats: 3, updates: 40, env_steps: 150, demos: 2, replay_fill: 10000, max_round_s: 1.0, replicas: 2}
sb3: true                 # compare with stable-baselines3's SAC (the `bench` extra of pyproject.toml)
compile: true             # also time SACConfig(compile=true) (its first update compiles: tens of seconds)
shape:                    # the update's sizes: the reach task's state and action, the paper's batch and nets
  obs_dim: 24
  act_dim: 7
  hidden: [256, 256]
  batch_size: 64
# One row per mechanism: overrides of the training config (conf/config.yaml, on top of algo=sac
# unless they choose an algo) whose agent and replay are timed, sampling and priority updates included.
mechanisms:
  replay: []                                                  # plain SAC through the project's replay
  nstep: [algo.nstep.enabled=true]                            # L_n (SACfD)
  bc: [algo.bc.enabled=true]                                  # L_BC (SACBC)
  per: [buffer.per.enabled=true]                              # prioritised replay
  per_sacfd: [buffer.per.enabled=true, buffer.per.sacfd=true] # SACfD's priority, with the actor term
  per_nstep: [buffer.per.enabled=true, algo.nstep.enabled=true] # both together (target: <= 25% over `replay`)
  two_buffers: [buffer=two]                                   # a demo and an agent buffer
  paper: [algo=sacr2]                                         # the default run: PER + L2
  sacr2_star: [algo=sacr2_star]                               # PER + L2 + L_n + L_BC
# Other tasks whose environment is timed as the reach's is (raw and in the loop), with a paper-budget
# run extrapolated from it: overrides of the training config for each.
env_tasks:
  pick: [task=pick, demo=none]
  stack: [task=stack, demo=none]
  peg: [task=peg, demo=none]         # its env rebuilds the scene at every reset (reconfiguration_freq=1)
# The run extrapolated (its update rate is the `paper` row's): the default config, budget=paper.
paper_run: [algo=sacr2, budget=paper]
paper_mechanism: paper
