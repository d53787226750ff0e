# @package _global_
# A budget in env steps, whatever the learner's pace: budget.updates follows from the learner's own
# warm-up and pace (sacr2.schedule.updates_for), so learners at 2, 1 or 32/16 env steps per update
# and with 1000 or 5000 random steps all stop at the same env step. 261000 is the paper's (sec. 5:
# 1000 random steps + 130000 updates x 2 env steps). Extend a run with
# python -m sacr2 resume=RUN_DIR budget.env_steps=N.
defaults:
  - paper
  - _self_

budget:
  env_steps: 261000
  updates: ${sacr2.updates_for:${budget.env_steps},${algo.random_steps},${budget.warmup_scale},${algo.env_steps_per_update},${algo.updates_per_round},${task.num_envs}}
