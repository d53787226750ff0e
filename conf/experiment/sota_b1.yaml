# @package _global_
# SACR2 horizon study (docs/horizon.md): SACR2* with b = 1 on the default demos, beside sota's
# records. Against sota_fast's b = 1 it separates the bonus size (H3) from the demos' speed (H1).
# python -m sacr2 +experiment=sota_b1 -m
hydra:
  sweeper:
    params:
      variant: sacr2_star_b1
      seed: 0,1,2,3
  sweep:
    dir: multirun/sota_b1
    subdir: ${hydra:runtime.choices.variant}_s${seed}
