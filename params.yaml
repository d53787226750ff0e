# Parameters of the DVC pipeline (dvc.yaml); the training and demo parameters live in conf/.
# Each experiment's budget is its own (conf/experiment/; pick's is paper_x2); train_args may override it.
seeds: 0,1,2,3              # paper sec. 5: "each experiment is averaged over 4 runs"
demo_count: 1000            # conf/demo/planner.yaml's count (the cache key of the demo file)
launcher: local             # conf/hydra/launcher/: local (joblib) | slurm | submitit_local_cpu | ray_cluster
train_args: ""             # extra overrides for every training run, e.g. budget=smoke logger.rollout_every=0
# task -> its demo file's stem in outputs/demos/ (sacr2.demos.generate.default_demo_path, less _n<count>_s0)
tasks:
  reach: &reach ReachTarget-v1_panda_stick_r0.05_box-0.1,-0.3,0.1,0.3,0.3,0.5_T100
  pick: &pick PickCube-v1_panda_T50
# experiment (any of conf/experiment/) -> its task's demo set (a dep of its train stage); the paper's
# four, pick, and the which-learner study (docs/learners.md: value floor, RLPD) by default
experiments:
  no_demos: *reach
  sota: *reach
  ablation: *reach
  ablation_star: *reach
  pick: *pick
  value_floor: *reach
  pick_floor: *pick
  pick_rlpd: *pick
  rlpd: *reach
# figure -> what python -m sacr2.figures draws it from, as docs/results' committed figures are drawn
# from the records in docs/results/runs (docs/results.md): the paper figures by name (--figure,
# selected by config from every run, so fig. 2 takes its SAC+Demo* from sota's runs), no_demos as one
# panel of its runs (--name). Each writes docs/results/<figure>.png and its tables.
figures:
  no_demos: multirun/no_demos --name no_demos
  sota: multirun --figure sota
  ablation: multirun --figure ablation
  ablation_star: multirun --figure ablation_star
  pick: multirun --figure pick
  rlpd: multirun --figure rlpd
