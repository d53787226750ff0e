# @package _global_
# Which learner on StackCube-v1 (docs/tasks.md): RLPD with its temperature from 0.01 and the lead,
# 4 seeds each, at the reach's and the grasp's 261k env steps, which the stack's pilot set
# (docs/tasks.md, pilots): RLPD from 0.01 is at 90% by 121k there, and the lead's twice as many
# updates would take a run at 500k over a machine's hold. budget=env_steps gives each learner the
# updates of its own pace. RLPD's seed 0 is the pilot's: nothing in its run depends on the budget
# before the end (it has no PER), so its first 261k are this config's run; it needs seeds 1-3.
# SAC+Demo*'s seeds are the pilot's config (+experiment=stack_pilot variant=sac_demo_star seed=1,2,3,
# 496k, about 1 h a run): its PER's beta anneals over the budget, so its seeds share the pilot's,
# as the grasp's SAC+Demo* ran to 520k and is read at 261k.
# python -m sacr2 -m +experiment=stack variant=rlpd_walltime_low_alpha seed=1,2,3
# python -m sacr2 -m +experiment=stack variant=rlpd_low_alpha_utd1_pretrain
defaults:
  - override /task: stack
  - override /budget: env_steps

budget:
  env_steps: 261000         # the reach's and the grasp's study budget (budget=paper)

eval:
  every: 10000
  episodes: 50

hydra:
  sweeper:
    params:
      variant: rlpd_walltime_low_alpha,rlpd_low_alpha_utd1_pretrain
      seed: 0,1,2,3
  sweep:
    dir: multirun/stack
    subdir: ${hydra:runtime.choices.variant}_s${seed}
