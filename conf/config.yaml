# python -m sacr2 composes one option of each group; see docs/configuration.md for the presets.
# algo comes after buffer so that a preset can switch replay mechanisms (e.g. PER) on; a variant
# (conf/variant/, one curve of a paper figure) comes last and may change anything.
defaults:
  - task: reach
  - buffer: one
  - demo: planner
  - algo: sacr2
  - variant: base
  - budget: paper           # after the variant, so budget=smoke also shrinks a variant's demo set
  - _self_

seed: 0
device: cpu                 # cpu | cuda
resume: null                # a run folder to continue (sacr2/train/checkpoint.py)
torch_threads: 1            # the update is op-dispatch bound: one thread is fastest on small nets
numerics: native            # native | portable: kernels pinned to x86-64 AVX2 (docs/numerics.md)
flush_denormal: true        # CPU: denormal floats become zero; without it updates slow ~4x as a run ages (docs/performance.md)

train:
  checkpoint_every: 10000   # updates between checkpoints (and one at the end)
  log_every: 250            # updates between scalar logs to Rerun
  success_window: 100       # paper fig. 2: curves smoothed over a rolling window of 100 episodes

eval:                       # evaluation during training, as ManiSkill reports it (sacr2/evaluation.py)
  every: 0                  # env steps between evaluations (eval.csv, eval/* scalars); 0 = off. ManiSkill's RLPD: 10000
  episodes: 50              # deterministic episodes per evaluation (ManiSkill's RLPD README: num_eval_envs x its eval steps)

logger:
  spawn: false              # true: stream to a live Rerun viewer as well as to run.rrd
  rollout_every: 500        # episodes between logged evaluation rollouts (camera + 3-D); 0 = never
  progress: auto            # auto: a progress bar on a terminal, else a log line (console and train.log); true: a bar; false: nothing
  progress_every_s: 60      # off a terminal: a line every 5% of the budget or this many seconds, whichever comes first

hydra:
  run:
    dir: outputs/${hydra.job.name}/${now:%Y-%m-%d_%H-%M-%S}_${algo.name}_s${seed}
  sweep:
    dir: multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${algo.name}_s${seed}
  job:
    name: train
    chdir: false
