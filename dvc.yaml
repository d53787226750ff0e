# The reproduction as a pipeline: demos -> training runs per experiment -> figures.
# `dvc repro` rebuilds what changed; parameters come from params.yaml and conf/. The commands run
# the project's .venv (make setup), so `.venv/bin/dvc repro` works without activating it.
vars:
  - params.yaml
stages:
  demos:
    # Each task's motion-planned demo set (params.yaml: tasks). The out is the default,
    # parameter-keyed path of conf/demo/planner.yaml (sacr2.demos.generate.default_demo_path), so a
    # training run with demo=planner finds this file and reuses it instead of planning again.
    foreach: ${tasks}
    do:
      cmd: .venv/bin/python -m sacr2.demos task=${key} demo=planner demo.count=${demo_count} progress=false
      deps:
        - sacr2/demos
        - sacr2/planning
        - sacr2/task_registry.py
        - sacr2/envs.py
        - tasks
        - conf/demos.yaml
      params:
        - demo_count
        - conf/demo/planner.yaml:
            - seed
            - keep_failures
            - max_attempts
            - planner
        - conf/task/${key}.yaml:
      outs:
        - outputs/demos/${item}_n${demo_count}_s0.h5:
            cache: false
        - outputs/demos/${item}_n${demo_count}_s0.json:
            cache: false
  train:
    # One study's sweep: every variant of conf/experiment/<key>.yaml over the seeds, at the budget
    # that experiment sets (the paper's, or pick's paper_x2); train_args may override it.
    foreach: ${experiments}
    do:
      cmd: >-
        .venv/bin/python -m sacr2 -m +experiment=${key} seed=${seeds}
        hydra/launcher=${launcher} hydra.sweep.dir=multirun/${key} logger.progress=false ${train_args}
      deps:
        - sacr2
        - tasks
        - conf
        - outputs/demos/${item}_n${demo_count}_s0.h5
      params:
        - seeds
        - train_args
      outs:
        - multirun/${key}:
            cache: false
  figures:
    # The README's figures from the pipeline's own runs (params.yaml: figures), at the paths and in
    # the panels of the committed ones. A paper figure picks its variants by config from every
    # experiment's runs, so each depends on all of multirun/ (train@* writes inside it).
    foreach: ${figures}
    do:
      cmd: .venv/bin/python -m sacr2.figures ${item} --out docs/results
      deps:
        - sacr2/figures
        - multirun
      outs:
        - docs/results/${key}.png:
            cache: false
        - docs/results/${key}_summary.md:
            cache: false
        - docs/results/${key}_summary.csv:
            cache: false
        - docs/results/${key}_aggregate.csv:
            cache: false
